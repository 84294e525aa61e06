// The JSON views of the response estimate (D, chi, T_eff, the fit window, the curves and distributions)
// and of the linear-response check, in the units the caller names.
#include <fmt/format.h>

#include <string>

#include "edwards/analysis/Response.hpp"

namespace edwards {

namespace {

void put(nlohmann::json& j, nlohmann::json& units, nlohmann::json& ci, const std::string& key,
         const BootstrapValue& e, const std::string& unit) {
    j[key] = e.value;
    j[key + "_err"] = e.error;
    units[key] = unit;
    units[key + "_err"] = unit;
    ci[key] = {e.ci_low, e.ci_high};
}

/// The fit window and how it was chosen, in the units of `u`.
nlohmann::json fit_window_json(const ResponseEstimate& r, const ResponseUnits& u) {
    const FitWindow& w = r.window;
    return {
        {"t_first", w.t_first},
        {"t_last", w.t_last},
        {"unit", u.time},
        {"lag_first", w.first_lag},
        {"lag_last", w.last_lag},
        {"lag_unit", "samples"},
        {"n_lags", w.n_points},
        {"automatic", w.automatic},
        {"linear", w.linear},
        {"start_from_msd_connected", w.automatic ? nlohmann::json(w.start_msd_lag * r.dt) : nlohmann::json()},
        {"start_from_mean",
         w.automatic && r.F != 0 ? nlohmann::json(w.start_mean_lag * r.dt) : nlohmann::json()},
        {"rule",
         "onset: first lag t whose chords over [t, 2t] and [2t, 4t] agree within "
         "max(z sigma, rel_tol |slope|); window from margin x onset (later of <dz^2>_c and "
         "<dz>, at most t_last/4) to t_last = max lag"},
        {"msd_intercept", r.msd_intercept},
        {"mean_intercept", r.mean_intercept},
        {"intercept_units", {{"msd_intercept", u.length + "^2"}, {"mean_intercept", u.length}}}};
}

/// The excess kurtosis and skewness per distribution lag.
nlohmann::json kurtosis_json(const ResponseEstimate& r, const ResponseUnits& u) {
    nlohmann::json kurt = nlohmann::json::array();
    for (const auto& d : r.distributions)
        kurt.push_back({{"t", d.t},
                        {"t_unit", u.time},
                        {"excess_kurtosis", d.excess_kurtosis},
                        {"excess_kurtosis_err", d.excess_kurtosis_err},
                        {"skewness", d.skewness},
                        {"skewness_err", d.skewness_err},
                        {"n_displacements", d.n_displacements},
                        {"n_windows", d.n_windows},
                        {"gaussian_value", 0.0},
                        {"unit", "dimensionless (excess kurtosis, skewness)"}});
    return kurt;
}

/// The histograms of the scaled displacements per distribution lag.
nlohmann::json distributions_json(const ResponseEstimate& r, const ResponseUnits& u) {
    nlohmann::json dists = nlohmann::json::array();
    for (const auto& d : r.distributions)
        dists.push_back({{"t", d.t},
                         {"t_unit", u.time},
                         {"mean", d.mean},
                         {"variance", d.variance},
                         {"units", {{"mean", u.length}, {"variance", u.length + "^2"}}},
                         {"variable", "u = (dz - mean) / sqrt(variance), dimensionless"},
                         {"bin_edges", d.bin_edges},
                         {"density", d.density},
                         {"gaussian", d.gaussian},
                         {"n_outside", d.n_outside}});
    return dists;
}

/// The lag curves with their errors.
nlohmann::json curves_json(const ResponseEstimate& r, const ResponseUnits& u) {
    const LagCurves& c = r.curves;
    return {{"t", c.t},
            {"mean", c.mean},
            {"mean_err", c.mean_err},
            {"msd_connected", c.msd_connected},
            {"msd_connected_err", c.msd_connected_err},
            {"msd", c.msd},
            {"msd_err", c.msd_err},
            {"n_displacements", c.n_displacements},
            {"n_tracers", c.n_tracers},
            {"units",
             {{"t", u.time},
              {"mean", u.length},
              {"mean_err", u.length},
              {"msd_connected", u.length + "^2"},
              {"msd_connected_err", u.length + "^2"},
              {"msd", u.length + "^2"},
              {"msd_err", u.length + "^2"}}}};
}

}  // namespace

nlohmann::json to_json(const ResponseEstimate& r, const ResponseUnits& u) {
    nlohmann::json j, units, ci;
    put(j, units, ci, "D", r.D, u.diffusion);
    put(j, units, ci, "chi", r.chi, u.mobility);
    put(j, units, ci, "T_eff", r.T_eff, u.energy);
    put(j, units, ci, "T_eff_parametric", r.T_eff_parametric, u.energy);
    put(j, units, ci, "drift_velocity", r.drift_velocity, u.velocity);
    j["F"] = r.F;
    units["F"] = u.force;
    j["n_tracers"] = r.n_tracers;
    j["n_samples"] = r.n_samples;
    j["dt"] = r.dt;
    units["dt"] = u.time;
    j["units"] = units;
    ci["note"] = "2.5% and 97.5% percentiles of the bootstrap replicates";
    j["ci95"] = ci;

    j["fit_window"] = fit_window_json(r, u);
    j["kurtosis"] = kurtosis_json(r, u);
    j["distributions"] = distributions_json(r, u);
    j["curves"] = curves_json(r, u);
    j["bootstrap"] = {
        {"units", r.time_blocks == 1 ? "tracers (or the set's unit groups)"
                                     : fmt::format("{} time blocks per tracer or unit group", r.time_blocks)},
        {"n_units", r.n_units},
        {"n_replicates", r.bootstrap.n_replicates},
        {"seed", r.bootstrap.seed},
        {"small_sample_correction", r.bootstrap.small_sample_correction}};
    j["method"] =
        "all time origins, log-spaced lags; D = slope/2 of <dz^2>-<dz>^2 vs t, chi F = slope of <dz> vs t, "
        "T_eff_parametric = slope/2 of <dz^2>_c vs <dz>/F, least-squares lines with intercept through the "
        "log-spaced lags of fit_window; errors: bootstrap over tracers (whole trajectories, so time-origin "
        "correlations stay "
        "inside a unit), spread x sqrt(n/(n-1))";
    return j;
}

nlohmann::json to_json(const LinearResponseCheck& c, const ResponseUnits& u) {
    auto cons = [](const Consistency& s, const std::string& unit) {
        return nlohmann::json{{"mean", s.mean}, {"error", s.error}, {"unit", unit},
                              {"chi2", s.chi2}, {"dof", s.dof},     {"p_value", s.p_value}};
    };
    return {{"F", c.F},
            {"chi", c.chi},
            {"chi_err", c.chi_err},
            {"D", c.D},
            {"D_err", c.D_err},
            {"T_eff", c.T_eff},
            {"T_eff_err", c.T_eff_err},
            {"units", {{"F", u.force}, {"chi", u.mobility}, {"D", u.diffusion}, {"T_eff", u.energy}}},
            {"chi_constant", cons(c.chi_constant, u.mobility)},
            {"D_constant", cons(c.D_constant, u.diffusion)},
            {"T_eff_constant", cons(c.T_eff_constant, u.energy)},
            {"chi_linear_fit",
             {{"chi0", c.chi0},
              {"chi0_err", c.chi0_err},
              {"slope", c.chi_slope},
              {"slope_err", c.chi_slope_err},
              {"units", {{"chi0", u.mobility}, {"slope", u.mobility + "/" + u.force}}}}},
            {"linear", c.linear}};
}

}  // namespace edwards
