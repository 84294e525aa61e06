// A shear_states state taken from an earlier run's summary.json (see ShearStatePiece.hpp).
#include "edwards/protocol/ShearStatePiece.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/Checkpoint.hpp"

namespace edwards {

namespace {

using Fail = std::function<InputError(const std::string&)>;

double number(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

/// A scene (resolved, flattened) as the state's results depend on it: without the execution-only keys,
/// the description, only_state, the other states and this state's `from`.
nlohmann::json comparable(const nlohmann::json& flat, const nlohmann::json& execution_only, const std::string& name) {
    nlohmann::json out = nlohmann::json::object();
    const std::string own = "/states/" + name + "/";
    for (auto it = flat.begin(); it != flat.end(); ++it) {
        const std::string& k = it.key();
        if (execution_only.contains(k) || k == "/description" || k == "/only_state" || k == own + "from") continue;
        if (k.rfind("/states/", 0) == 0 && k.rfind(own, 0) != 0) continue;
        out[k] = it.value();
    }
    return out.unflatten();
}

/// The run must have measured this state with this scene: its scene, without its own execution-only
/// keys and this one's, equal to this one's results fingerprint but for the other states.
void check_same_scene(const nlohmann::json& summary, const std::string& name, const Scene& scene, const Fail& fail) {
    nlohmann::json execution_only = nlohmann::json::object();  // JSON pointers of either run's keys
    auto mark = [&](std::string key) {
        std::replace(key.begin(), key.end(), '.', '/');
        execution_only["/" + key] = true;
    };
    for (const std::string& k : scene.execution_only_keys()) mark(k);
    for (const nlohmann::json& k : summary.value("execution_only_keys", nlohmann::json::array()))
        mark(k.get<std::string>());
    const nlohmann::json then = comparable(summary.at("scene").flatten(), execution_only, name);
    const nlohmann::json now = comparable(scene.results_fingerprint().flatten(), execution_only, name);
    if (then != now)
        throw fail(fmt::format("it was run with another scene (or other --set/--seed options) for this state: {}",
                               differing_keys(then, now)));
}

LoadedShearState loaded_state(const nlohmann::json& summary, const std::filesystem::path& file,
                              const std::string& name, const Scene& scene, const Fail& fail) {
    check_same_scene(summary, name, scene, fail);
    LoadedShearState out;
    out.file = file.string();
    out.engine = summary.value("engine", nlohmann::json(nullptr));
    const nlohmann::json& results = summary.at("results");
    std::string names;
    for (const nlohmann::json& e : results.at("states")) {
        names += (names.empty() ? "" : ", ") + e.value("name", std::string("?"));
        if (e.value("name", "") == name) out.entry = e;
    }
    if (out.entry.is_null()) throw fail(fmt::format("it holds no state '{}' (its states: {})", name, names));
    if (!out.entry.contains("table"))
        throw fail("its states carry no table (written by an engine before 2026-12-25): rerun the state");
    out.verdicts = nlohmann::json::array();
    for (const nlohmann::json& v : results.at("rate_independence"))
        if (v.value("state", "") == name) out.verdicts.push_back(v);
    for (const nlohmann::json& r : out.entry.at("results").at("runs")) {
        const nlohmann::json& large = r.at("species").at("large");
        out.points.push_back({r.at("model").get<std::string>(), r.at("inertial_number").get<double>(),
                              r.at("shear_rate").at("value").get<double>(), number(r.at("phi_mean")),
                              number(r.at("T_eff")), number(r.at("T_eff_err")),
                              number(large.value("T_k", nlohmann::json())),
                              number(large.value("T_k_err", nlohmann::json()))});
    }
    return out;
}

}  // namespace

std::vector<ShearTrendPoint> trend_points(const ShearSummary& s) {
    std::vector<ShearTrendPoint> p;
    for (const ShearSummary::Run& r : s.runs)
        p.push_back({r.model, r.inertial_number, r.shear_rate, r.phi_mean, r.estimate.T_eff.value,
                     r.estimate.T_eff.error, r.T_k_large(), r.T_k_large_err()});
    return p;
}

LoadedShearState load_shear_state(const std::filesystem::path& file, const std::string& name, const std::string& key,
                                  const Scene& scene) {
    const Fail fail = [&](const std::string& why) {
        return InputError(fmt::format("scene file '{}': key '{}' = '{}': {}", scene.source(), key, file.string(), why));
    };
    std::ifstream in(file);
    if (!in)
        throw fail("cannot read the file (an earlier run's summary.json; a relative path is from the working "
                   "directory)");
    nlohmann::json summary;
    try {
        summary = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw fail(std::string("not JSON: ") + e.what());
    }
    if (!summary.is_object() || summary.value("protocol", "") != "shear_states" || !summary.contains("scene") ||
        !summary.contains("results"))
        throw fail("not the summary.json of a shear_states run");
    try {
        return loaded_state(summary, file, name, scene, fail);
    } catch (const nlohmann::json::exception& e) {
        throw fail(std::string("not a shear_states summary this engine can read: ") + e.what());
    }
}

}  // namespace edwards
