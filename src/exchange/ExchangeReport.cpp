// JSON, table and HDF5 views of an exchange run and its analysis.
#include "edwards/exchange/ExchangeReport.hpp"

#include <fmt/format.h>

#include <cmath>

#include "edwards/io/H5Output.hpp"
#include "edwards/io/Summary.hpp"

namespace edwards {

namespace {

/// <E_jammed> / T_aux on each bottom row of column m (the harmonic value is (3N - 3) / 2 when every
/// visited balanced state is rattler-free and non-degenerate).
double equipartition(const ExchangeResult& r, std::size_t rung) {
    const auto& s = r.series[rung].E_jammed;
    if (s.empty()) return NAN;
    double sum = 0;
    for (double x : s) sum += x;
    return sum / double(s.size()) / r.params.ladder.point(rung).T_aux;
}

/// The top row's basins the column's bottom never weighed (ColumnEstimate::top_unseen).
nlohmann::json unseen_json(const ColumnEstimate& c) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& b : c.top_unseen)
        a.push_back({{"E", b.E},
                     {"ln_det_H", b.ln_det_H},
                     {"predicted_share", finite_or_null(b.predicted_share)},
                     {"predicted_shift", finite_or_null(b.predicted_shift)}});
    return a;
}

nlohmann::json column_json(const ColumnEstimate& c, const ExchangeResult& r, std::size_t m) {
    const std::size_t bottom = r.params.ladder.rung(m, 0);
    return {{"T_star", c.T_star},
            {"samples", c.samples},
            {"start_memory_samples", m < r.start_memory_samples.size() ? r.start_memory_samples[m] : 0},
            {"rigid", c.rigid},
            {"saddle", c.saddle},
            {"floppy", c.floppy},
            {"unjammed", c.unjammed},
            {"unbalanced", c.unbalanced},
            {"rigid_with_rattlers", c.rattlers},
            {"rigid_fraction", c.samples ? double(c.rigid) / double(c.samples) : 0.0},
            {"distinct_states", c.distinct_states},
            {"E_raw", finite_or_null(c.E_raw)},
            {"E_raw_err", finite_or_null(c.E_raw_err)},
            {"E_flat", finite_or_null(c.E_flat)},
            {"E_flat_err", finite_or_null(c.E_flat_err)},
            {"tau_int_samples", finite_or_null(c.tau_int)},
            {"n_effective", finite_or_null(c.n_effective)},
            {"bootstrap_block", c.block},
            {"error_replicas", c.error_replicas},
            {"top_quenched_samples", c.top_samples},
            {"top_distinct_basins", c.top_basins},
            {"top_basin_change_fraction", finite_or_null(c.top_change_fraction)},
            {"top_unseen", unseen_json(c)},
            {"top_unseen_shift", c.top_unseen_shift},
            {"E_raw_predicted", finite_or_null(c.E_raw_predicted)},
            {"predicted_basins", c.predicted_basins},
            {"E_raw_predicted_z", finite_or_null(c.E_raw_predicted_z)},
            {"E_raw_predicted_ok", c.prediction_ok},
            {"E_flat_predicted", finite_or_null(c.E_flat_predicted)},
            {"E_flat_predicted_z", finite_or_null(c.E_flat_predicted_z)},
            {"E_flat_predicted_ok", c.flat_prediction_ok},
            {"E_jammed_over_T_aux_bottom", finite_or_null(equipartition(r, bottom))},
            {"E_jammed_over_T_aux_harmonic", 0.5 * double(3 * (r.states.empty() ? 0 : r.states[0].x.size()) - 3)}};
}

/// Every neighbouring pair's acceptance, with the two rungs' set-points.
nlohmann::json pairs_json(const ExchangeResult& r) {
    const ExchangeLadder& l = r.params.ladder;
    nlohmann::json pairs = nlohmann::json::array();
    for (const auto& p : r.pairs)
        pairs.push_back({{"rung_a", p.rung_a},
                         {"rung_b", p.rung_b},
                         {"along", p.along_T_aux ? "T_aux" : "T_star"},
                         {"T_star_a", l.point(p.rung_a).T_star},
                         {"T_aux_a", l.point(p.rung_a).T_aux},
                         {"T_star_b", l.point(p.rung_b).T_star},
                         {"T_aux_b", l.point(p.rung_b).T_aux},
                         {"attempts", p.attempts},
                         {"acceptance", p.acceptance()}});
    return pairs;
}

/// Per column: its estimates, and (with a count) its exact-test entry.
std::pair<nlohmann::json, nlohmann::json> columns_json(const ExchangeResult& r, const ExchangeAnalysis& a) {
    nlohmann::json columns = nlohmann::json::array(), exact = nlohmann::json::array();
    for (std::size_t m = 0; m < a.columns.size(); ++m) {
        const ColumnEstimate& c = a.columns[m];
        columns.push_back(column_json(c, r, m));
        if (a.has_reference)
            exact.push_back({{"T_star", c.T_star},
                             {"E_raw", finite_or_null(c.E_raw)},
                             {"E_raw_err", finite_or_null(c.E_raw_err)},
                             {"E_raw_exact", finite_or_null(c.E_raw_exact)},
                             {"E_flat", finite_or_null(c.E_flat)},
                             {"E_flat_err", finite_or_null(c.E_flat_err)},
                             {"E_flat_exact", finite_or_null(c.E_flat_exact)},
                             {"raw_ok", c.raw_ok},
                             {"flat_ok", c.flat_ok},
                             {"chi2", finite_or_null(c.chi2)},
                             {"chi2_dof", c.chi2_dof},
                             {"chi2_p", finite_or_null(c.chi2_p)},
                             {"frequencies_ok", c.frequencies_ok},
                             {"unknown_state_samples", c.unknown},
                             {"visits", c.reference_visits},
                             {"p_raw", c.reference_p_raw}});
    }
    return {columns, exact};
}

nlohmann::json curve_json(const ExchangeAnalysis& a) {
    nlohmann::json curve = nlohmann::json::array();
    for (const auto& p : a.curve)
        curve.push_back({{"T_star", p.T_star},
                         {"E_raw", finite_or_null(p.E_raw)},
                         {"E_raw_err", finite_or_null(p.E_raw_err)},
                         {"E_flat", finite_or_null(p.E_flat)},
                         {"E_flat_err", finite_or_null(p.E_flat_err)},
                         {"effective_samples", finite_or_null(p.effective_samples)},
                         {"E_raw_exact", finite_or_null(p.E_raw_exact)},
                         {"E_flat_exact", finite_or_null(p.E_flat_exact)}});
    return curve;
}

/// The visited rigid states with their flat weights.
nlohmann::json states_json(const ExchangeResult& r, const ExchangeAnalysis& a) {
    nlohmann::json states = nlohmann::json::array();
    for (std::size_t k = 0; k < r.states.size(); ++k) {
        const auto& s = r.states[k];
        const StateWeight* w = k < a.state_weights.size() ? &a.state_weights[k] : nullptr;
        states.push_back({{"index", k},
                          {"ln_flat_weight", finite_or_null(w ? w->ln_g : NAN)},
                          {"ln_flat_weight_err", finite_or_null(w ? w->ln_g_err : NAN)},
                          {"ln_flat_weight_exact", finite_or_null(w ? w->ln_g_exact : NAN)},
                          {"E", s.analysis.E},
                          {"P", s.analysis.P},
                          {"ln_det_H", s.analysis.ln_det_H},
                          {"automorphisms", s.automorphisms},
                          {"visits", s.count}});
    }
    return states;
}

}  // namespace

nlohmann::json exchange_json(const ExchangeResult& r, const ExchangeAnalysis& a, const EnumerationResult* reference) {
    const ExchangeLadder& l = r.params.ladder;
    const nlohmann::json pairs = pairs_json(r), curve = curve_json(a), states = states_json(r, a);
    const auto [columns, exact] = columns_json(r, a);
    nlohmann::json j = {
        {"n", r.states.empty() ? 0 : r.states[0].x.size()},
        {"box_length", r.L},
        {"ladder",
         {{"T_star", l.T_star}, {"T_aux_over_T_star", l.ratio}, {"rows", l.rows()}, {"columns", l.columns()},
          {"dt", r.dt}}},
        {"rounds", r.rounds_done},
        {"rounds_resumed", r.rounds_resumed},
        {"steps_per_round", r.params.steps_per_round},
        {"diagnostics",
         {{"pairs", pairs},
          {"round_trips", r.round_trips},
          {"first_top_round", r.first_top_round},
          {"min_round_trips", a.min_round_trips},
          {"mean_round_trips", a.mean_round_trips},
          {"equilibrated", a.equilibrated},
          {"exchange_overhead", finite_or_null(a.exchange_overhead)},
          {"assign_fraction", finite_or_null(a.assign_fraction)},
          {"atom_steps_per_second_per_rung", finite_or_null(a.atom_steps_per_second_per_rung)},
          {"seconds_to_5_round_trips", finite_or_null(a.seconds_to_5_round_trips)},
          {"md_seconds", r.md_seconds},
          {"exchange_seconds", r.exchange_seconds},
          {"assign_seconds", r.assign_seconds},
          {"wall_seconds", r.wall_seconds}}},
        {"columns", columns},
        {"curve", curve},
        {"curve_error_replicas", a.curve_error_replicas},
        {"states", states},
        {"verdict", a.verdict},
        {"prediction_thresholds", {{"alpha", finite_or_null(a.prediction_alpha)},
                                   {"sigma", finite_or_null(a.prediction_sigma)}}},
        {"units", {{"E", "G d_L^3"}, {"T", "G d_L^3"}, {"dt", "t0"}, {"ln_det_H", "ln of the product of the non-zero "
                                                                                  "backbone eigenvalues, each in G d_L"}}},
    };
    if (reference) {
        j["exact_test"] = exact;
        j["exact_passed"] = a.exact_passed;
        j["exact_thresholds"] = {{"alpha", finite_or_null(a.exact_alpha)},
                                 {"sigma", finite_or_null(a.exact_sigma)},
                                 {"chi2_p_min", finite_or_null(a.exact_p_min)}};
        j["exact_distinguishable"] = a.exact_distinguishable;
        j["reference_states"] = reference->states.size();
        j["reference_quenches"] = reference->outcome.size();
    }
    return j;
}

std::string exchange_table(const ExchangeResult& r, const ExchangeAnalysis& a) {
    const ExchangeLadder& l = r.params.ladder;
    double acc_min = 1, acc_max = 0;
    for (const auto& p : r.pairs) acc_min = std::min(acc_min, p.acceptance()), acc_max = std::max(acc_max, p.acceptance());
    std::string t = fmt::format(
        "exchange: N = {}, L = {:.6f} d_L, {} T* x {} T_aux rows (T_aux/T* {:.3g} .. {:.3g}), {} rounds of {} steps "
        "in {:.1f} s\n"
        "  swap acceptance {:.3f} .. {:.3f}; round trips per replica min {} mean {:.1f}; exchange overhead {:.2f}% of "
        "MD; assignment {:.1f}% of wall; {:.3g} atom-steps/s per rung\n",
        r.states.empty() ? 0 : r.states[0].x.size(), r.L, l.columns(), l.rows(), l.ratio.front(), l.ratio.back(),
        r.rounds_done, r.params.steps_per_round, r.wall_seconds, acc_min, acc_max, a.min_round_trips,
        a.mean_round_trips, 100 * a.exchange_overhead, 100 * a.assign_fraction, a.atom_steps_per_second_per_rung);
    std::size_t dropped = 0, kept = 0;
    for (std::size_t x : r.start_memory_samples) dropped += x;
    for (const auto& c : a.columns) kept += c.samples;
    if (dropped > 0)
        t += fmt::format("  start memory: {} of {} bottom samples left out (their replica had not yet been to the top "
                         "row)\n",
                         dropped, dropped + kept);
    t += "      T*     samples  rigid  saddle unbal.  states  tau_int        <E>_raw                 <E>_flat";
    t += a.has_reference ? "            exact raw    exact flat   chi2 p\n" : "\n";
    for (const auto& c : a.columns) {
        t += fmt::format("  {:.4e} {:7d} {:6d} {:7d} {:6d} {:7d} {:8.1f}  {:.6e}+-{:.1e}  {:.6e}+-{:.1e}", c.T_star,
                         c.samples, c.rigid, c.saddle, c.unbalanced, c.distinct_states, c.tau_int, c.E_raw, c.E_raw_err,
                         c.E_flat, c.E_flat_err);
        if (a.has_reference)
            t += fmt::format("  {:.6e}{} {:.6e}{} {:.3f}{}", c.E_raw_exact, c.raw_ok ? ' ' : '!', c.E_flat_exact,
                             c.flat_ok ? ' ' : '!', c.chi2_p, c.frequencies_ok ? ' ' : '!');
        t += "\n";
    }
    if (!a.curve.empty()) {
        t += "  MBAR over the bottom rungs:      T*        <E>_raw                 <E>_flat\n";
        for (const auto& p : a.curve)
            t += fmt::format("                               {:.4e}  {:.6e}+-{:.1e}  {:.6e}+-{:.1e}\n", p.T_star, p.E_raw,
                             p.E_raw_err, p.E_flat, p.E_flat_err);
    }
    if (!a.state_weights.empty()) {
        t += "  flat weight of each visited state (MBAR; ln g, the visited states' weights summing to 1):\n";
        for (const auto& w : a.state_weights)
            t += fmt::format("    E {:.6e}  ln g {:8.3f} +- {:.3f}{}\n", w.E, w.ln_g, w.ln_g_err,
                             std::isfinite(w.ln_g_exact) ? fmt::format("   count {:8.3f}", w.ln_g_exact) : "");
    }
    t += "  top rung (quenched every few samples): ";
    for (const auto& c : a.columns)
        t += fmt::format("T* {:.3g}: {} basins{}, changes {:.3f};  ", c.T_star, c.top_basins,
                         c.top_unseen.empty() ? "" : fmt::format(" ({} never at its bottom)", c.top_unseen.size()),
                         c.top_change_fraction);
    t += "\n  <E>_raw predicted by the basins each column found (flat measure's weights): ";
    for (const auto& c : a.columns)
        t += fmt::format("T* {:.3g}: {:.6e} ({} basins, {:+.1f} errors);  ", c.T_star, c.E_raw_predicted,
                         c.predicted_basins, c.E_raw_predicted_z);
    t += "\n  <E>_flat predicted by the same basins: ";
    for (const auto& c : a.columns)
        t += fmt::format("T* {:.3g}: {:.6e} ({:+.1f} errors);  ", c.T_star, c.E_flat_predicted, c.E_flat_predicted_z);
    t += "\n  " + a.verdict + "\n";
    return t;
}

void write_exchange_h5(H5Output& h5, const ExchangeResult& r) {
    for (std::size_t k = 0; k < r.series.size(); ++k) {
        const std::string g = fmt::format("exchange/rung_{}", k);
        h5.write_series(g, "E", r.series[k].E, "G d_L^3");
        h5.write_series(g, "E_jammed", r.series[k].E_jammed, "G d_L^3");
        h5.write_series(g, "replica", std::vector<double>(r.series[k].replica.begin(), r.series[k].replica.end()), "1");
    }
    for (std::size_t m = 0; m < r.visits.size(); ++m)
        h5.write_series(fmt::format("exchange/column_{}", m), "visit",
                        std::vector<double>(r.visits[m].begin(), r.visits[m].end()), "1");
    if (!r.first_top_round.empty())
        h5.write_series("exchange", "first_top_round",
                        std::vector<double>(r.first_top_round.begin(), r.first_top_round.end()), "1");
}

}  // namespace edwards
