// The enumeration's summary: richness, canonical averages and S(E) computed once; JSON and table views of them.
#include "edwards/enumerate/EnumerateSummary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "edwards/io/Summary.hpp"

namespace edwards {

EnumerateSummary summarise_enumeration(EnumerationResult result, const EnsembleParams& prm) {
    EnumerateSummary s;
    s.result = std::move(result);
    const EnumerationResult& r = s.result;
    std::vector<std::size_t> counts;
    std::vector<double> E, w;
    for (const auto& st : r.states) {
        counts.push_back(st.count);
        E.push_back(st.analysis.E);
        w.push_back(1.0 / st.automorphisms);
        s.weighted_states += 1.0 / st.automorphisms;
    }
    s.richness = estimate_richness(counts, r.outcome.size());
    if (!E.empty()) {
        const auto [lo, hi] = std::minmax_element(E.begin(), E.end());
        s.E_spread = *hi - *lo;
        const double scale = s.E_spread > 0 ? s.E_spread : std::max(std::abs(*lo), 1e-300);
        std::vector<double> X;
        const std::size_t nX = std::max<std::size_t>(prm.X_points, 2);
        const double a = std::log(prm.X_min_over_spread), b = std::log(prm.X_max_over_spread);
        for (std::size_t k = 0; k < nX; ++k) X.push_back(scale * std::exp(a + (b - a) * double(k) / double(nX - 1)));
        s.canonical = canonical_table(r, X, prm.n_bootstrap, prm.seed);
        s.entropy = entropy_curve(E, w, prm.entropy);
    }
    return s;
}

namespace {

/// Every state found: its invariants, frequency among the quenches and the deduplication's spread.
nlohmann::json states_json(const EnumerationResult& r) {
    const double K = double(r.outcome.size());
    nlohmann::json states = nlohmann::json::array();
    for (std::size_t k = 0; k < r.states.size(); ++k) {
        const EnumeratedState& s = r.states[k];
        const StateAnalysis& a = s.analysis;
        const double f = double(s.count) / K;
        const std::vector<double> nz = a.nonzero_eigenvalues();
        states.push_back({{"index", k},
                          {"E", a.E},
                          {"P", a.P},
                          {"Z_backbone", a.Z_backbone},
                          {"rattlers", a.rattlers},
                          {"ln_det_H", a.ln_det_H},
                          {"backbone_modes", a.nonzero},
                          {"lambda_min", nz.empty() ? nlohmann::json(nullptr) : nlohmann::json(nz.front())},
                          {"lambda_max", a.lambda_max},
                          {"frequency", f},
                          {"frequency_err", std::sqrt(f * (1 - f) / K)},
                          {"count", s.count},
                          {"automorphisms", s.automorphisms},
                          {"flat_weight", s.flat_weight()},
                          {"kind", a.has_rattlers() ? "rigid_with_rattlers" : "rigid"},
                          {"first_quench", s.first_quench},
                          {"residual", s.max_residual},
                          {"max_dE_rel", s.max_dE_rel},
                          {"max_dlambda_rel", s.max_dlambda_rel}});
    }
    return states;
}

nlohmann::json canonical_json(const std::vector<CanonicalPoint>& canonical) {
    nlohmann::json canon = nlohmann::json::array();
    for (const CanonicalPoint& p : canonical)
        canon.push_back({{"X", p.X},
                         {"E_flat", finite_or_null(p.E_flat)},
                         {"E_flat_err", finite_or_null(p.E_flat_err)},
                         {"E_basin", finite_or_null(p.E_basin)},
                         {"E_basin_err", finite_or_null(p.E_basin_err)},
                         {"E_detH", finite_or_null(p.E_detH)},
                         {"E_detH_err", finite_or_null(p.E_detH_err)}});
    return canon;
}

/// The discovery curve at about 200 log-spaced quench counts (every count is in run.h5).
nlohmann::json discovery_json(const EnumerationResult& r) {
    const std::vector<std::size_t> curve = r.discovery_curve();
    nlohmann::json disc = nlohmann::json::array();
    std::size_t last = 0;
    for (int k = 0; k <= 200 && !curve.empty(); ++k) {
        const auto q = static_cast<std::size_t>(
            std::llround(std::pow(double(curve.size()), double(k) / 200.0)));
        if (q == last || q < 1) continue;
        last = q;
        disc.push_back({q, curve[q - 1]});
    }
    return disc;
}

/// The quenches' convergence and the deduplication's resolution: spreads within states against the
/// smallest energy gap between them.
nlohmann::json convergence_json(const EnumerationResult& r) {
    double max_dE = 0, max_dl = 0, min_gap = INFINITY;
    std::vector<double> E;
    for (const auto& s : r.states) {
        max_dE = std::max(max_dE, s.max_dE_rel);
        max_dl = std::max(max_dl, s.max_dlambda_rel);
        E.push_back(s.analysis.E);
    }
    std::sort(E.begin(), E.end());
    for (std::size_t k = 0; k + 1 < E.size(); ++k) min_gap = std::min(min_gap, (E[k + 1] - E[k]) / E[k]);
    const EnumerationConfig& c = r.config;
    return {{"force_tol", c.quench.force_tol},
            {"max_residual", r.max_residual},
            {"max_dE_rel_within_states", max_dE},
            {"max_dlambda_rel_within_states", max_dl},
            {"min_dE_rel_between_states", finite_or_null(min_gap)},
            {"energy_tol", c.energy_tol},
            {"spectrum_tol", c.spectrum_tol},
            {"zero_tol", c.zero_tol},
            {"mean_fire_iterations", r.mean_fire_iterations},
            {"mean_newton_iterations", r.mean_newton_iterations}};
}

nlohmann::json entropy_json(const EntropyCurve& entropy) {
    nlohmann::json sparse = nlohmann::json::array();
    for (std::size_t b : entropy.sparse_bins) sparse.push_back({entropy.edges[b], entropy.edges[b + 1]});
    return {{"bin_edges", entropy.edges},
            {"states_per_bin", entropy.states},
            {"Sigma", entropy.sigma},
            {"S", finite_or_null(entropy.S)},
            {"sparse_bins", sparse},
            {"fitted", entropy.fitted},
            {"fit_degree", entropy.degree},
            {"fit_E_range", {entropy.fit_E_lo, entropy.fit_E_hi}},
            {"E", entropy.E_grid},
            {"X_E", finite_or_null(entropy.X_E)},
            {"X_E_lo", finite_or_null(entropy.X_E_lo)},
            {"X_E_hi", finite_or_null(entropy.X_E_hi)}};
}

}  // namespace

bool EnumerateSummary::target_met() const { return richness.coverage >= result.config.target_coverage; }

RunCost EnumerateSummary::cost() const {
    const EnumerationResult& r = result;
    RunCost cost;
    cost.steps = std::lround((r.mean_fire_iterations + r.mean_newton_iterations) * double(r.outcome.size()));
    cost.atom_steps = cost.steps * static_cast<long>(r.config.n);
    cost.wall_seconds = r.seconds;
    return cost;
}

nlohmann::json EnumerateSummary::target_json() const {
    const EnumerationResult& r = result;
    const EnumerationConfig& c = r.config;
    const bool met = target_met();
    return {{"target_coverage", c.target_coverage},
            {"coverage", richness.coverage},
            {"target_met", met},
            {"stopped_by", met ? "target" : "max_quenches"},
            {"blocks", r.extension_blocks},
            {"quenches", r.outcome.size()},
            {"max_quenches", std::max(c.quenches, c.max_quenches)},
            {"cost", cost_json(cost())},
            {"cost_definition", "steps: FIRE and Newton iterations of every quench; atom_steps: steps x N; "
                                "wall_seconds: the quenches and their deduplication"}};
}

nlohmann::json EnumerateSummary::json() const {
    nlohmann::json j = json_without_target();
    if (result.config.target_coverage > 0) {
        j["target"] = target_json();
        j["target_met"] = j["target"]["target_met"];  // beside coverage
        j["cost"] = j["target"]["cost"];
    }
    return j;
}

nlohmann::json EnumerateSummary::json_without_target() const {
    const EnumerationResult& r = result;
    return {
        {"n", r.config.n},
        {"phi", r.config.phi},
        {"box_length", r.L},
        {"quenches", r.outcome.size()},
        {"n_states", r.states.size()},
        {"weighted_states", weighted_states},
        {"outcomes",
         {{"rigid", r.rigid},
          {"rigid_with_rattlers", r.rigid_with_rattlers},
          {"saddle", r.saddle},
          {"floppy", r.floppy},
          {"unjammed", r.unjammed},
          {"not_converged", r.not_converged}}},
        {"coverage", richness.coverage},
        {"singletons", richness.singletons},
        {"doubletons", richness.doubletons},
        {"chao1", richness.chao1},
        {"chao1_ci", {richness.chao1_lo, richness.chao1_hi}},
        {"last_new_state_quench", r.last_discovery()},
        {"no_new_state_in_last_half", 2 * r.last_discovery() <= r.outcome.size()},
        {"discovery_curve", discovery_json(r)},
        {"convergence", convergence_json(r)},
        {"states", states_json(r)},
        {"E_spread", E_spread},
        {"canonical", canonical_json(canonical)},
        {"entropy", entropy_json(entropy)},
        {"quench_seconds", r.seconds},
        {"quenches_per_second", r.seconds > 0 ? double(r.outcome.size()) / r.seconds : 0.0},
        {"units",
         {{"E", "G d_L^3"}, {"X", "G d_L^3"}, {"P", "G"}, {"lambda", "G d_L"},
          {"ln_det_H", "ln of the product of the non-zero backbone eigenvalues, each in G d_L"},
          {"box_length", "d_L"}}},
    };
}

std::string EnumerateSummary::table() const {
    const EnumerationResult& r = result;
    const EnumerationConfig& c = r.config;
    const double K = double(r.outcome.size());
    std::string t = fmt::format(
        "enumerate: N = {}, phi = {}, L = {:.6f} d_L, {} quenches in {:.1f} s ({:.0f} /s)\n"
        "  outcomes: rigid {} (with rattlers {}), saddle {}, floppy {}, unjammed {}, not converged {}\n"
        "  distinct rigid states {} (weighted sum 1/|Aut| = {:.4g}); coverage 1 - n1/K = {:.6f} (n1 = {}, n2 = {}); "
        "Chao1 = {:.2f} [{:.2f}, {:.2f}]\n"
        "  last new state at quench {} of {}{}; max residual {:.2e} (tolerance {:.0e})\n",
        c.n, c.phi, r.L, r.outcome.size(), r.seconds, r.seconds > 0 ? K / r.seconds : 0.0, r.rigid,
        r.rigid_with_rattlers, r.saddle, r.floppy, r.unjammed, r.not_converged, r.states.size(), weighted_states,
        richness.coverage, richness.singletons, richness.doubletons, richness.chao1, richness.chao1_lo,
        richness.chao1_hi, r.last_discovery(), r.outcome.size(),
        2 * r.last_discovery() <= r.outcome.size() ? " (none in the last half)" : "", r.max_residual,
        c.quench.force_tol);
    if (c.target_coverage > 0) {
        const bool met = target_met();
        t += fmt::format("  target coverage {}: {} (reached {:.6f}) after {} block(s) of {} quenches, {} quenches (budget "
                         "{}), stopped by {}; cost {} steps, {:.1f} s\n",
                         c.target_coverage, met ? "met" : "NOT met", richness.coverage, r.extension_blocks,
                         std::max<std::size_t>(1, c.quenches / 4), r.outcome.size(), std::max(c.quenches, c.max_quenches),
                         met ? "target" : "max_quenches", cost().steps, r.seconds);
    }
    std::vector<std::size_t> idx(r.states.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return r.states[a].analysis.E < r.states[b].analysis.E; });
    t += fmt::format("  {:>5} {:>16} {:>11} {:>7} {:>5} {:>10} {:>10} {:>6} {:>5}\n", "state", "E [G d^3]", "P [G]", "Z",
                     "ratt", "ln|det'H|", "frequency", "count", "|Aut|");
    const std::size_t shown = std::min<std::size_t>(idx.size(), 60);
    for (std::size_t k = 0; k < shown; ++k) {
        const EnumeratedState& s = r.states[idx[k]];
        const StateAnalysis& a = s.analysis;
        t += fmt::format("  {:>5} {:>16.10e} {:>11.4e} {:>7.3f} {:>5} {:>10.3f} {:>10.4e} {:>6} {:>5}\n", idx[k], a.E, a.P,
                         a.Z_backbone, a.rattlers, a.ln_det_H, double(s.count) / K, s.count, s.automorphisms);
    }
    if (shown < idx.size()) t += fmt::format("  ... {} more states in summary.json\n", idx.size() - shown);
    t += fmt::format("  {:>11} {:>24} {:>24} {:>24}\n", "X [G d^3]", "<E>_flat", "<E>_basin", "<E>_1/det'H");
    for (std::size_t k = 0; k < canonical.size(); k += std::max<std::size_t>(1, canonical.size() / 8)) {
        const CanonicalPoint& p = canonical[k];
        t += fmt::format("  {:>11.4e} {:>13.7e}+-{:<9.2e} {:>13.7e}+-{:<9.2e} {:>13.7e}+-{:<9.2e}\n", p.X, p.E_flat,
                         p.E_flat_err, p.E_basin, p.E_basin_err, p.E_detH, p.E_detH_err);
    }
    return t;
}

}  // namespace edwards
