// X_E at the scene's energies from the exchange sampler, beside the reference count's.
#include "edwards/exchange/ExchangeCompactivity.hpp"

#include <cmath>

#include <fmt/format.h>

#include "edwards/enumerate/CountInverse.hpp"
#include "edwards/io/Summary.hpp"

namespace edwards {

namespace {

constexpr std::size_t count_bootstrap = 200;  // as verify's count (VerifyScene::count_bootstrap)

}  // namespace

std::vector<EnergyTarget> energy_targets(const std::vector<double>& E_target) {
    std::vector<EnergyTarget> targets;
    for (std::size_t k = 0; k < E_target.size(); ++k) targets.push_back({fmt::format("E_target[{}]", k), E_target[k], 0});
    return targets;
}

std::vector<TargetCompactivity> compactivity_at(const ExchangeResult& r, const std::vector<CompactivityEstimate>& sampler,
                                                const std::vector<EnergyTarget>& targets,
                                                const EnumerationResult* reference) {
    const std::vector<double>& T_star = r.params.ladder.T_star;
    std::vector<CompactivityEstimate> exact;
    if (reference)
        exact = invert_count(*reference, targets, T_star.front(), T_star.back(), count_bootstrap, count_inverse_seed);
    std::vector<TargetCompactivity> out;
    for (const CompactivityEstimate& e : sampler) {
        TargetCompactivity t{e, std::nullopt, NAN};
        for (const CompactivityEstimate& x : exact)
            if (x.target == e.target && x.measure == e.measure) t.exact = x;
        if (t.exact && e.found() && t.exact->found())
            t.z = (e.X - t.exact->X) / std::hypot(e.X_err, t.exact->X_err);
        out.push_back(std::move(t));
    }
    return out;
}

nlohmann::json compactivity_json(const std::vector<TargetCompactivity>& c) {
    nlohmann::json out = nlohmann::json::array();
    for (const TargetCompactivity& t : c) {
        nlohmann::json j = estimate_fields_json(t.sampler);
        j["exact"] = t.exact ? estimate_fields_json(*t.exact) : nlohmann::json(nullptr);
        j["z"] = finite_or_null(t.z);
        out.push_back(std::move(j));
    }
    return out;
}

std::string compactivity_table(const std::vector<TargetCompactivity>& c) {
    if (c.empty()) return {};
    std::string s = fmt::format("X_E at the given energies (G d^3; the count beside it, z = difference / "
                                "combined error)\n  {:<12} {:<6} {:>11} {:>11} {:>9} {:>11} {:>9} {:>7}\n",
                                "target", "measure", "E", "X_E", "error", "count", "error", "z");
    for (const TargetCompactivity& t : c) {
        const CompactivityEstimate& e = t.sampler;
        if (!e.found()) {
            s += fmt::format("  {:<12} {:<6} {:>11.6g}  {}\n", e.target, e.measure, e.E_target, e.outcome);
            continue;
        }
        const bool x = t.exact && t.exact->found();
        s += fmt::format("  {:<12} {:<6} {:>11.6g} {:>11.4g} {:>9.2g} {:>11.4g} {:>9.2g} {:>+7.2f}\n", e.target,
                         e.measure, e.E_target, e.X, e.X_err, x ? t.exact->X : NAN, x ? t.exact->X_err : NAN, t.z);
    }
    return s;
}

}  // namespace edwards
