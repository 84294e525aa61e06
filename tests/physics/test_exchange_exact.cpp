// The exchange sampler against an exact count (protocols/exchange_quick.toml): raw <E> against the count
// weighted by e^{-E/T*} / |det' H|, the |det' H|-corrected <E> against the flat count.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;
using namespace edwards;

namespace {

// exchange.E_target for the run below: the count's flat and raw <E> at the curve's middle point, T* =
// 1.1832e-3 (results.curve[4], printed to 17 digits from a run of the scene). The flat one lies below the
// raw curve's range and the raw one above the flat curve's, so each target is found on one measure only.
constexpr double E_flat_mid = 0.018901199405668614, E_raw_mid = 0.019360756834368265;

/// results.compactivity's entry for target k on `measure`.
const nlohmann::json& compactivity(const nlohmann::json& r, std::size_t k, const std::string& measure) {
    for (const auto& c : r.at("compactivity"))
        if (c.at("target") == fmt::format("E_target[{}]", k) && c.at("measure") == measure) return c;
    FAIL("no compactivity entry for target " << k << " on " << measure);
    return r;
}

/// X_E of given energies: the count's root lies between the curve points whose exact <E> bracket the
/// energy (and at the middle point itself while the count reproduces it to round-off); an energy outside
/// a measure's range is reported as such; the sampler's root, where found, is within 3 sigma of the count's.
void check_compactivity(const nlohmann::json& r) {
    const nlohmann::json& curve = r.at("curve");
    const double T_mid = curve.at(4).at("T_star");
    for (const auto& [k, measure, other, E] : {std::tuple{0, "flat", "raw", E_flat_mid}, {1, "raw", "flat", E_raw_mid}}) {
        const nlohmann::json& c = compactivity(r, k, measure);
        INFO("target " << k << " on " << measure);
        REQUIRE(c.at("exact").at("outcome") == "found");
        const double X = c.at("exact").at("X_E");
        const std::string key = fmt::format("E_{}_exact", measure);
        CHECK(curve.at(3).at(key).get<double>() <= E);
        CHECK(curve.at(5).at(key).get<double>() >= E);
        CHECK(X >= curve.at(3).at("T_star").get<double>());
        CHECK(X <= curve.at(5).at("T_star").get<double>());
        if (curve.at(4).at(key).get<double>() == E) CHECK(X == Approx(T_mid).epsilon(1e-8));
        // (No z where some bootstrap replicates have no root in the range: the error is then not defined.)
        if (c.at("outcome") == "found" && !c.at("z").is_null()) CHECK(std::abs(c.at("z").get<double>()) <= 3);
        const nlohmann::json& o = compactivity(r, k, other);
        CHECK(o.at("exact").at("outcome").get<std::string>().rfind(k == 0 ? "target below" : "target above", 0) == 0);
        CHECK(o.at("X_E").is_null());
    }
}

}  // namespace

TEST_CASE("exchange_quick.toml: raw and corrected <E>(T*) agree with the count, and the two measures differ") {
    test::ScratchDir dir("exchange_quick");
    const fs::path out = dir.path / "run";
    // With the prediction check as a target, which the first look finds met (z = +1.4 and +1.3 against
    // 2.24): the run is the scene's, with the target's outcome. (An X_E target at these energies could not
    // be met: E_raw_mid is outside the flat measure's range, and a root that is not found never meets one.)
    const std::string cmd = fmt::format("{} run {}/protocols/exchange_quick.toml --out {} --quiet --set "
                                        "'exchange.E_target=[{:.17g}, {:.17g}]' --set exchange.target_prediction=true "
                                        "> {} 2>&1",
                                        EDWARDS_CLI, EDWARDS_SOURCE_DIR, out.string(), E_flat_mid, E_raw_mid,
                                        (dir.path / "log").string());
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    const nlohmann::json r = nlohmann::json::parse(in).at("results");
    INFO(r.at("table").get<std::string>());
    // Every replica crossed the ladder at least once (else the run gives no equilibrium number).
    REQUIRE(r.at("diagnostics").at("min_round_trips").get<long>() >= 1);
    REQUIRE(r.at("exact_test").size() == 2);
    for (const auto& e : r.at("exact_test")) {
        // 3 sigma here (the sampler's own sigma, over its replicas): with 4 compared numbers a correct
        // sampler fails a 2 sigma test 17% of the time, a 3 sigma one 1%; exchange_exact.toml reports the
        // issue's 2 sigma criterion on its longer run.
        const double raw = e.at("E_raw"), raw_err = e.at("E_raw_err"), raw_exact = e.at("E_raw_exact");
        const double flat = e.at("E_flat"), flat_err = e.at("E_flat_err"), flat_exact = e.at("E_flat_exact");
        CHECK(std::abs(raw - raw_exact) <= 3 * raw_err);
        CHECK(std::abs(flat - flat_exact) <= 3 * flat_err);
        // The errors are small enough for the test to discriminate between the two measures.
        CHECK(std::abs(raw_exact - flat_exact) > 3 * std::max(raw_err, flat_err));
        CHECK(e.at("unknown_state_samples").get<long>() == 0);  // every rigid state visited is in the count
        CHECK(e.at("chi2_p").get<double>() > 0.01);
    }
    // The MBAR curve between the columns (9 points) follows the exact curves too.
    REQUIRE(r.at("curve").size() == 9);
    for (const auto& p : r.at("curve")) {
        CHECK(std::abs(p.at("E_raw").get<double>() - p.at("E_raw_exact").get<double>()) <=
              3 * p.at("E_raw_err").get<double>());
        CHECK(std::abs(p.at("E_flat").get<double>() - p.at("E_flat_exact").get<double>()) <=
              3 * p.at("E_flat_err").get<double>());
    }
    // E_jammed at the bottom rung equipartitions over the 3N - 3 = 15 modes (7.5); 5% covers its error.
    // The flat weight 48/|Aut| of each visited state, recovered from the sampler by MBAR and the |det' H|
    // correction (ln g normalised over the visited states), against the count.
    std::size_t weighed = 0;
    for (const auto& st : r.at("states")) {
        if (st.at("ln_flat_weight").is_null() || st.at("ln_flat_weight_exact").is_null()) continue;
        ++weighed;
        CHECK(std::abs(st.at("ln_flat_weight").get<double>() - st.at("ln_flat_weight_exact").get<double>()) <=
              3 * st.at("ln_flat_weight_err").get<double>());
    }
    CHECK(weighed >= 4);
    // phi = 0.80 was chosen so that no state has rattlers (their cage volume would enter the T_aux -> 0
    // weight instead of a Gaussian) and no overlap-free region exists: neither may be visited.
    // Start memory: every replica reached the top row (it made a round trip), and what was left out plus
    // what was kept is every bottom sample, 30000 rounds / 4; a few per cent at most in this scene.
    const auto first_top = r.at("diagnostics").at("first_top_round");
    REQUIRE(first_top.size() == 56);
    for (const auto& f : first_top) CHECK(f.get<long>() >= 0);
    for (const auto& c : r.at("columns")) {
        CHECK(c.at("samples").get<long>() + c.at("start_memory_samples").get<long>() == 7500);
        CHECK(c.at("start_memory_samples").get<long>() < 750);
    }
    for (const auto& c : r.at("columns")) {
        CHECK(c.at("E_jammed_over_T_aux_bottom").get<double>() == Approx(7.5).epsilon(0.05));
        CHECK(c.at("rigid_with_rattlers").get<long>() == 0);
        CHECK(c.at("unjammed").get<long>() == 0);
    }
    check_compactivity(r);
    const auto& target = r.at("target");
    CHECK(target.at("target_met") == true);
    CHECK(target.at("stopped_by") == "target");
    CHECK(target.at("blocks") == 0);
    CHECK(target.at("production_rounds") == 30000);
    CHECK(target.at("prediction_ok") == true);
    CHECK(target.at("target_rel_error_X_E").is_null());
    CHECK(target.at("cost").at("steps") == 31000L * 10 * 56);
    CHECK(fs::exists(out / "states.xyz"));
    CHECK(fs::exists(out / "run.h5"));
}
