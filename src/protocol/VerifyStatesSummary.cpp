// The verification on counted or sampled states (measure "count" or "exchange"): its conclusion (X_E against
// T_eff, with the caveats), summary.json and the table.
#include <cmath>

#include <fmt/format.h>

#include "edwards/protocol/VerifySummary.hpp"

namespace edwards {

namespace {

/// X / T_eff and its error; NaN for an estimate without X.
VerifySummary::Comparison ratio_to(const CompactivityEstimate& e, double T_eff, double T_eff_err) {
    return e.found() ? VerifySummary::compare(e.X, e.X_err, T_eff, T_eff_err) : VerifySummary::Comparison{};
}

nlohmann::json estimate_json(const CompactivityEstimate& e, double T_eff, double T_eff_err) {
    const VerifySummary::Comparison r = ratio_to(e, T_eff, T_eff_err);
    nlohmann::json j = estimate_fields_json(e);
    j["ratio"] = r.ratio;
    j["ratio_err"] = r.ratio_err;
    return j;
}

std::string estimate_line(const CompactivityEstimate& e, double T_eff, double T_eff_err) {
    const VerifySummary::Comparison r = ratio_to(e, T_eff, T_eff_err);
    if (!e.found()) return fmt::format("  {:<9} {:<6} {:>11} {:>9}  {:>9} {:>8}  {}\n", e.target, e.measure, "nan", "",
                                       "nan", "", e.outcome);
    return fmt::format("  {:<9} {:<6} {:>11.4g} {:>9.2g}  {:>9.4g} {:>8.2g}  (method {:.2g}, target {:.2g}){}\n",
                       e.target, e.measure, e.X, e.X_err, r.ratio, r.ratio_err, e.X_err_method, e.X_err_target,
                       e.failed_replicates ? fmt::format("; {} of {} replicates without a root", e.failed_replicates,
                                                         e.replicates)
                                           : std::string());
}

nlohmann::json fit_json(const VerifySummary::CanonicalFit& f) {
    return {{"measure", f.measure}, {"X_E", f.X}, {"chi2", f.test.chi2}, {"dof", f.test.dof},
            {"p_value", f.test.p_value}, {"bins", f.test.bins}, {"matched", f.test.matched},
            {"unmatched", f.test.unmatched}, {"observed", f.test.observed}, {"expected", f.test.expected}};
}

std::string fit_line(const VerifySummary::CanonicalFit& f) {
    return fmt::format("  {:<6} at X_E = {:.4g}: chi2 = {:.4g} for {} dof, p = {:.3g} ({} quenches in {} bins{})\n",
                       f.measure, f.X, f.test.chi2, f.test.dof, f.test.p_value, f.test.matched, f.test.bins,
                       f.test.unmatched ? fmt::format(", {} not a counted state", f.test.unmatched) : std::string());
}

/// compare() with the ratio in the verdict; an X_E without an error is stated as such.
VerifySummary::Comparison compare_estimate(const CompactivityEstimate& e, double T_eff, double T_eff_err) {
    if (!std::isfinite(e.X_err))
        return VerifySummary::none(fmt::format("X_E = {:.4g} G d^3 has no error ({} of {} bootstrap replicates "
                                               "without a root)",
                                               e.X, e.failed_replicates, e.replicates));
    VerifySummary::Comparison c = VerifySummary::compare(e.X, e.X_err, T_eff, T_eff_err);
    c.verdict += fmt::format(": X_E / T_eff = {:.3g} +- {:.2g}", c.ratio, c.ratio_err);
    return c;
}

}  // namespace

void VerifySummary::conclude_states(double T_eff, double T_eff_err) {
    const CompactivityEstimate* m = main_estimate();
    comparison = !diagnostics_pass ? none("the " + measure + "'s diagnostics fail: " + diagnostics)
                 : !m              ? none("no estimate for the target")
                 : !m->found()     ? none(m->outcome)
                                   : compare_estimate(*m, T_eff, T_eff_err);
    if (m && m->found() && m->failed_replicates * 20 > m->replicates)
        caveats.push_back(fmt::format("{} of {} bootstrap replicates had no root in range, so the error is understated",
                                      m->failed_replicates, m->replicates));
    if (std::isfinite(comparison.ratio))  // an X_E was given
        for (const std::string& c : caveats) comparison.verdict += "; " + c;
}

const CompactivityEstimate* VerifySummary::main_estimate() const {
    for (const auto& e : estimates)
        if (e.target == target && e.measure == "flat") return &e;
    return nullptr;
}

nlohmann::json VerifySummary::states_json() const {
    const ShearSummary::Run& sh = shear.first();
    const ResponseEstimate& r = sh.estimate;
    const auto& is = sh.inherent_structures;
    const nlohmann::json null = nullptr;
    const CompactivityEstimate* m = main_estimate();
    const bool given = diagnostics_pass && m && m->found();
    nlohmann::json est = nlohmann::json::array(), ref = nlohmann::json::array();
    for (const auto& e : estimates) est.push_back(estimate_json(e, r.T_eff.value, r.T_eff.error));
    for (const auto& e : reference_estimates) ref.push_back(estimate_json(e, r.T_eff.value, r.T_eff.error));
    nlohmann::json fits = nlohmann::json::array();
    for (const auto& f : canonical_fits) fits.push_back(fit_json(f));
    nlohmann::json out = {{"measure", measure}, {"target", target},
            {"T_eff", r.T_eff.value}, {"T_eff_err", r.T_eff.error}, {"T_eff_parametric", r.T_eff_parametric.value},
            {"T_eff_parametric_err", r.T_eff_parametric.error},
            {"X_E", given ? m->X : NAN}, {"X_E_err", given ? m->X_err : NAN},
            {"ratio", comparison.ratio}, {"ratio_err", comparison.ratio_err}, {"sigma_difference", comparison.sigma},
            {"verdict", comparison.verdict}, {"diagnostics_pass", diagnostics_pass}, {"diagnostics", diagnostics},
            {"E_target", energy_target.mean}, {"E_target_err", energy_target.error},
            {"E_target_std", energy_target.std}, {"quench_box", "cubic"},
            {"E_sheared", sh.energy.mean}, {"E_sheared_err", sh.energy.standard_error},
            {"E_sheared_std", std::sqrt(sh.energy.variance)},
            {"E_quenched", is ? nlohmann::json(is->energy.mean) : null},
            {"E_quenched_err", is ? nlohmann::json(is->energy.standard_error) : null},
            {"estimates", est}, {"reference_estimates", ref}, {"canonical_fits", fits}, {measure, states_results},
            {"wall_seconds", wall_seconds},
            {"units", {{"T_eff", "G d_L^3"}, {"X_E", "G d_L^3"}, {"E_target", "G d_L^3"}, {"ratio", "1"}}},
            {"stages", {{"shear", shear.to_json()}}},
            {"table", states_table()}};
    if (states_results.contains("target")) {  // an exchange run to a target: its outcome beside X_E
        const nlohmann::json& t = states_results.at("target");
        out["target_met"] = t.at("target_met");
        out["cost"] = t.at("cost");
    }
    return out;
}

std::string VerifySummary::states_table() const {
    const ResponseEstimate& e = shear.first().estimate;
    const CompactivityEstimate* m = main_estimate();
    const bool given = diagnostics_pass && m && m->found();
    const char* source = measure == "count" ? "the count" : "the exchange sampler";
    std::string t;
    t += shear_rows("quenched in the cubic box, once per strain unit");
    t += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (flat measure, <E>_flat(X_E) = E_target, from {})\n", "X_E",
                     given ? m->X : NAN, given ? m->X_err : NAN, source);
    t += fmt::format("{:<34} {:>12.4g} {:>12.2g}  -\n", "X_E / T_eff", comparison.ratio, comparison.ratio_err);
    t += fmt::format("verdict: {}\n", comparison.verdict);
    t += fmt::format("X_E by target and measure, from {} (flat: each state by its symmetry weight 48/|Aut|; raw: "
                     "that / |det' H|; basin: quench frequency):\n",
                     source);
    t += fmt::format("  {:<9} {:<6} {:>11} {:>9}  {:>9} {:>8}\n", "target", "measure", "X_E", "error", "X_E/T_eff",
                     "error");
    for (const auto& x : estimates) t += estimate_line(x, e.T_eff.value, e.T_eff.error);
    if (!reference_estimates.empty()) {
        t += "the same from the reference count (exact up to unfound states):\n";
        for (const auto& x : reference_estimates) t += estimate_line(x, e.T_eff.value, e.T_eff.error);
    }
    if (!canonical_fits.empty()) {
        t += "are the quenched sheared states canonical? their frequencies over the counted states against "
             "w_s e^{-E_s/X_E}:\n";
        for (const auto& f : canonical_fits) t += fit_line(f);
    }
    t += fmt::format("diagnostics: {}\n", diagnostics);
    t += fmt::format("{:.0f} s\n", wall_seconds);
    return t;
}

}  // namespace edwards
