// The verification's result as JSON (summary.json), as run.h5 series and as the printed table.
#include "edwards/protocol/VerifySummary.hpp"

#include <fmt/format.h>

#include <cmath>

#include "edwards/io/H5Output.hpp"

namespace edwards {

VerifySummary::Comparison VerifySummary::compare(double X, double X_err, double T_eff, double T_eff_err) {
    VerifySummary::Comparison c;
    c.ratio = X / T_eff;
    c.ratio_err = c.ratio * std::hypot(X_err / X, T_eff_err / T_eff);
    c.sigma = std::abs(X - T_eff) / std::hypot(X_err, T_eff_err);
    c.verdict = c.sigma <= 2 ? fmt::format("X_E and T_eff agree within 2 sigma ({:.2f} sigma)", c.sigma)
                             : fmt::format("X_E and T_eff differ by {:.1f} sigma", c.sigma);
    return c;
}

VerifySummary::Comparison VerifySummary::none(const std::string& why) {
    VerifySummary::Comparison c;
    c.verdict = "no X_E: " + why;
    return c;
}

void VerifySummary::write_h5(H5Output& h5) const {
    std::vector<double> hT, hE, hEe;
    for (const auto& h : search.history) {
        hT.push_back(h.T_star);
        hE.push_back(h.mean);
        hEe.push_back(h.error);
    }
    h5.write_series("verify/search", "T_star", hT, "G d_L^3");
    h5.write_series("verify/search", "E_mean", hE, "G d_L^3");
    h5.write_series("verify/search", "E_err", hEe, "G d_L^3");
}

std::string VerifySummary::shear_rows(const std::string& quench) const {
    const ShearSummary::Run& sh = shear.first();
    const ResponseEstimate& e = sh.estimate;
    const bool quenched = quenched_target();
    std::string t;
    t += fmt::format("{:<34} {:>12} {:>12}  {}\n", "quantity", "value", "error", "unit / meaning");
    t += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (D/chi, sheared, vorticity direction)\n", "T_eff",
                     e.T_eff.value, e.T_eff.error);
    t += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (slope of <dz^2> vs <dz>/F over 2)\n", "T_eff parametric",
                     e.T_eff_parametric.value, e.T_eff_parametric.error);
    t += fmt::format("{:<34} {:>12.6g} {:>12.2g}  G d^3 (sheared mean elastic energy; std {:.3g})\n",
                     quenched ? "<E> sheared" : "<E> sheared (E_target)", sh.energy.mean, sh.energy.standard_error,
                     std::sqrt(sh.energy.variance));
    if (const auto& is = sh.inherent_structures)
        t += fmt::format("{:<34} {:>12.6g} {:>12.2g}  G d^3 (sheared states {}; std {:.3g}, {} quenches)\n",
                         quenched ? "<E> quenched (E_target)" : "<E> quenched", is->energy.mean,
                         is->energy.standard_error, quench, std::sqrt(is->energy.variance), static_cast<int>(is->count));
    return t;
}

std::string VerifySummary::table() const {
    if (measure != "anneal") return states_table();
    const bool quenched = quenched_target();
    const InverseSearchResult& s = search;
    std::string table;
    table += shear_rows("quenched to force balance");
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (T* whose annealed end energy is <E>; {})\n", "X_E",
                         s.converged ? s.T_star : NAN, s.converged ? s.T_star_err : NAN, s.outcome);
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  -\n", "X_E / T_eff", comparison.ratio, comparison.ratio_err);
    table += fmt::format("{:<34} {:>12.4g} {:>12.2g}  G d^3 (end energy annealing to T* = T_eff)\n", "path 1 end energy",
                         path1.mean, path1.error);
    table += fmt::format("{:<34} {:>12.1f} {:>12}  % of the {} distribution below it (z = {:.2f}, normal approx.)\n",
                         "path 1 percentile", path1.percentile, "", quenched ? "quenched sheared" : "sheared", path1.z);
    table += fmt::format("verdict: {}\n", comparison.verdict);
    table += fmt::format("{} search evaluations, {} annealing steps, {:.0f} s\n", s.evaluations, annealing_steps,
                         wall_seconds);
    return table;
}

nlohmann::json VerifySummary::to_json() const {
    if (measure != "anneal") return states_json();
    const ShearSummary::Run& sh = shear.first();
    const ResponseEstimate& e = sh.estimate;
    const auto& is = sh.inherent_structures;
    const InverseSearchResult& s = search;
    const nlohmann::json null = nullptr;
    return {{"T_eff", e.T_eff.value}, {"T_eff_err", e.T_eff.error}, {"T_eff_parametric", e.T_eff_parametric.value},
            {"T_eff_parametric_err", e.T_eff_parametric.error},
            {"X_E", s.converged ? s.T_star : NAN}, {"X_E_err", s.converged ? s.T_star_err : NAN},
            {"ratio", comparison.ratio}, {"ratio_err", comparison.ratio_err}, {"sigma_difference", comparison.sigma},
            {"E_target", energy_target.mean}, {"E_target_err", energy_target.error},
            {"E_target_std", energy_target.std},
            {"target", target},
            {"anneal_phi", anneal_phi > 0 ? nlohmann::json(anneal_phi) : null},
            {"anneal_packing", anneal_packing},
            {"E_sheared", sh.energy.mean}, {"E_sheared_err", sh.energy.standard_error},
            {"E_sheared_std", std::sqrt(sh.energy.variance)},
            {"E_quenched", is ? nlohmann::json(is->energy.mean) : null},
            {"E_quenched_err", is ? nlohmann::json(is->energy.standard_error) : null},
            {"path1_E", path1.mean}, {"path1_E_err", path1.error}, {"path1_z", path1.z},
            {"path1_percentile", path1.percentile},
            {"search_outcome", s.outcome}, {"dE_dTstar", s.slope}, {"evaluations", s.evaluations},
            {"annealing_steps", annealing_steps}, {"wall_seconds", wall_seconds}, {"verdict", comparison.verdict},
            {"units", {{"T_eff", "G d_L^3"}, {"X_E", "G d_L^3"}, {"E_target", "G d_L^3"}, {"path1_E", "G d_L^3"},
                       {"path1_percentile", "%"}, {"ratio", "1"}}},
            {"search_history", search_history},
            {"stages", {{"shear", shear.to_json()}}},
            {"table", table()}};
}

}  // namespace edwards
