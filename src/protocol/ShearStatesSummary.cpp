// The shear_states protocol's result as JSON (summary.json) and as the printed table.
#include <fmt/format.h>

#include "edwards/core/Material.hpp"
#include "edwards/protocol/ShearStatesSummary.hpp"

namespace edwards {

namespace {

nlohmann::json trend_json(const Trend& t) {
    return {{"dlnT_dphi", t.slope}, {"dlnT_dphi_err", t.slope_err}, {"z", t.z},
            {"dlnT_dphi_err_scaled", t.slope_err_scaled}, {"z_scaled", t.z_scaled}, {"chi2", t.chi2}, {"dof", t.dof},
            {"p_value", t.p_value},
            {"direction", t.sign() > 0 ? "increases" : (t.sign() < 0 ? "decreases" : "no trend at 2 sigma")}};
}

std::string state_label(const ShearState& st) {
    return st.pressure_Pa > 0 ? fmt::format("P = {:g} MPa", st.pressure_Pa / 1e6) : fmt::format("phi = {:g}", st.phi);
}

}  // namespace

nlohmann::json ShearStatesSummary::to_json() const {
    nlohmann::json states_json = nlohmann::json::array(), verdicts = nlohmann::json::array();
    for (std::size_t k = 0; k < states.size(); ++k) {
        const ShearState& st = states[k];
        if (st.loaded) {
            nlohmann::json e = st.loaded->entry;
            if (!e.contains("from"))  // loaded from a combined summary: the run that measured it stays named
                e["from"] = {{"file", st.loaded->file}, {"engine", st.loaded->engine}};
            states_json.push_back(e);
            for (const nlohmann::json& v : st.loaded->verdicts) verdicts.push_back(v);
            continue;
        }
        const ShearSummary& s = *summaries[k];
        nlohmann::json results = s.to_json();
        const std::string state_table = results.at("table").get<std::string>();
        results.erase("table");
        nlohmann::json e = {{"name", st.name},
                            {"pressure_MPa", st.pressure_Pa > 0 ? nlohmann::json(st.pressure_Pa / 1e6) : nullptr},
                            {"phi", st.phi > 0 ? nlohmann::json(st.phi) : nullptr},
                            {"preparation_pressure_MPa", s.pressure * Units(s.material).stress / 1e6},
                            {"results", results},
                            {"table", state_table}};
        states_json.push_back(e);
        for (const ShearSummary::RateSweep& rs : s.rate_sweep)
            verdicts.push_back({{"state", st.name}, {"model", rs.model}, {"chi2", rs.test.chi2}, {"dof", rs.test.dof},
                                {"p_value", rs.test.p_value}, {"rate_independent", rs.test.p_value > 0.05}});
    }
    nlohmann::json trends_json = nlohmann::json::array();
    for (const PhiTrend& t : trends)
        trends_json.push_back({{"model", t.model}, {"inertial_number", t.inertial_number},
                               {"one_shear_rate", t.one_shear_rate}, {"phi_mean", t.phi},
                               {"T_eff", t.T_eff}, {"T_eff_err", t.T_eff_err}, {"T_k", t.T_k}, {"T_k_err", t.T_k_err},
                               {"T_eff_against_phi", trend_json(t.T_eff_trend)},
                               {"T_k_against_phi", trend_json(t.T_k_trend)}});
    return {{"states", states_json},
            {"rate_independence", verdicts},
            {"rate_independence_definition", "per state and model, the chi-square test that T_eff agrees over the "
                                             "rates run (shear protocol's rate_sweep); rate_independent: p > 0.05"},
            {"trends_against_phi", trends_json},
            {"trends_definition", "per model and inertial number (one shear rate for every state when the scene sets "
                                  "shear.rate_pressure_MPa: one_shear_rate), weighted least squares of ln T against the states' mean "
                                  "volume fraction (errors err / T), T_eff and the large species' T_k; direction "
                                  "at |z_scaled| > 2, z_scaled = slope / its error widened by sqrt(chi2 / dof) where "
                                  "that is above 1"},
            {"table", table()}};
}

std::string ShearStatesSummary::table() const {
    std::string out;
    for (std::size_t k = 0; k < states.size(); ++k) {
        const ShearState& st = states[k];
        if (st.loaded)
            out += fmt::format("state {} ({}; from {}, engine {}):\n{}", st.name, state_label(st), st.loaded->file,
                               st.loaded->engine.is_object() ? st.loaded->engine.value("git_hash", "?") : "?",
                               st.loaded->entry.value("table", std::string()));
        else
            out += fmt::format("state {} ({}):\n{}", st.name, state_label(st), summaries[k]->table());
    }
    for (const PhiTrend& t : trends)
        out += fmt::format("{} I = {:g}{}: d ln T_eff / d phi = {:.3g} +- {:.2g} ({}), d ln T_k / d phi = {:.3g} +- {:.2g} "
                           "({})\n",
                           t.model, t.inertial_number, t.one_shear_rate ? " (one shear rate)" : " (shear rates differ)",
                           t.T_eff_trend.slope, t.T_eff_trend.slope_err_scaled,
                           t.T_eff_trend.sign() > 0 ? "rises" : (t.T_eff_trend.sign() < 0 ? "falls" : "no trend"),
                           t.T_k_trend.slope, t.T_k_trend.slope_err_scaled,
                           t.T_k_trend.sign() > 0 ? "rises" : (t.T_k_trend.sign() < 0 ? "falls" : "no trend"));
    return out;
}

}  // namespace edwards
