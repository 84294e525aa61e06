// Bottom-rung averages (raw and flat), their errors over the replicas, chi-squared of the state frequencies, verdict.
#include "edwards/exchange/ExchangeAnalysis.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/analysis/ClusterRatio.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/StateCatalogue.hpp"
#include "ExchangeMbar.hpp"
#include "ExchangeTopRow.hpp"

namespace edwards {

namespace {

double tau_of(const std::vector<double>& x) {
    if (x.size() < 8) return NAN;
    double lo = x[0], hi = x[0];
    for (double v : x) lo = std::min(lo, v), hi = std::max(hi, v);
    if (lo == hi) return 0.5;
    return blocking_analysis(x).tau_int;
}

/// Raw and flat <E> of samples (a_t rigid, E_t, lw_t = ln|det' H| of the state) over the sample range.
struct Sums {
    double n = 0, e = 0, w = 0, we = 0;
};

/// Per-sample inputs of one column, rigid samples only carry weight.
struct ColumnSeries {
    std::vector<std::uint8_t> rigid;
    std::vector<std::uint8_t> states_seen;  ///< per run state: visited by this column's bottom
    std::vector<double> E, ln_det;
    std::vector<std::int32_t> replica;  ///< the replica on the bottom rung at each sample
};

std::pair<double, double> ratio_estimates(const ColumnSeries& c, const std::vector<std::size_t>& take,
                                          double ln_det_ref) {
    Sums s;
    for (std::size_t t : take) {
        if (!c.rigid[t]) continue;
        const double w = std::exp(c.ln_det[t] - ln_det_ref);
        s.n += 1;
        s.e += c.E[t];
        s.w += w;
        s.we += w * c.E[t];
    }
    return {s.n > 0 ? s.e / s.n : NAN, s.w > 0 ? s.we / s.w : NAN};
}

/// The errors of the raw and flat averages with each replica's bottom samples as one cluster
/// (cluster_ratio_error; ExchangeAnalysisParams::min_error_replicas says why). False, and nothing set,
/// where fewer than `min_replicas` replicas visited the bottom.
bool replica_errors(const ColumnSeries& c, double ln_det_ref, double E_raw, double E_flat, std::size_t min_replicas,
                    ColumnEstimate& out) {
    std::int32_t top = -1;
    for (std::int32_t r : c.replica) top = std::max(top, r);
    if (top < 0 || c.replica.size() != c.rigid.size()) return false;
    const std::size_t slots = std::size_t(top) + 1;
    std::vector<std::uint8_t> seen(slots, 0);
    std::vector<double> a_raw(slots, 0.0), b_raw(slots, 0.0), a_flat(slots, 0.0), b_flat(slots, 0.0);
    for (std::size_t t = 0; t < c.rigid.size(); ++t) {
        if (c.replica[t] < 0) return false;
        const auto u = std::size_t(c.replica[t]);
        seen[u] = 1;
        if (!c.rigid[t]) continue;
        const double w = std::exp(c.ln_det[t] - ln_det_ref);
        a_raw[u] += c.E[t];
        b_raw[u] += 1;
        a_flat[u] += w * c.E[t];
        b_flat[u] += w;
    }
    std::size_t units = 0;
    for (std::size_t u = 0; u < slots; ++u)
        if (seen[u]) {
            a_raw[units] = a_raw[u], b_raw[units] = b_raw[u], a_flat[units] = a_flat[u], b_flat[units] = b_flat[u];
            ++units;
        }
    if (units < std::max<std::size_t>(min_replicas, 2)) return false;
    a_raw.resize(units), b_raw.resize(units), a_flat.resize(units), b_flat.resize(units);
    out.E_raw_err = cluster_ratio_error(a_raw, b_raw, E_raw);
    out.E_flat_err = cluster_ratio_error(a_flat, b_flat, E_flat);
    out.error_replicas = units;
    return true;
}

void averages(const ColumnSeries& c, const ExchangeAnalysisParams& prm, const std::vector<double>& bottom_E,
              double mean_round_trips, ColumnEstimate& out) {
    const std::size_t n = c.rigid.size();
    double ref = -std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < n; ++t)
        if (c.rigid[t]) ref = std::max(ref, c.ln_det[t]);
    std::vector<std::size_t> all(n);
    for (std::size_t t = 0; t < n; ++t) all[t] = t;
    std::tie(out.E_raw, out.E_flat) = ratio_estimates(c, all, ref);
    // Correlation: of the bottom-rung E, of the rigid indicator and of the rigid states' E.
    std::vector<double> ind(n), er(n);
    for (std::size_t t = 0; t < n; ++t) ind[t] = c.rigid[t], er[t] = c.rigid[t] ? c.E[t] : 0.0;
    out.tau_int = tau_of(bottom_E);
    out.n_effective = std::isfinite(out.tau_int) ? double(bottom_E.size()) / (2 * out.tau_int) : NAN;
    double tau = out.tau_int;
    for (double t : {tau_of(ind), tau_of(er)})
        if (std::isfinite(t)) tau = std::isfinite(tau) ? std::max(tau, t) : t;
    // A basin reaches the bottom from the top and leaves it again about once per round trip, so the
    // state occupied at the bottom stays correlated for about the samples of one round trip, even where
    // the blocking estimate of E's tau_int (dominated by the fast in-basin fluctuations) is short.
    const double per_trip = mean_round_trips > 0 ? double(n) / mean_round_trips : double(n);
    const double want = std::max(std::isfinite(tau) ? prm.block_tau_factor * tau : 1.0, per_trip);
    out.block = std::max<std::size_t>(1, std::min<std::size_t>(n / 8, std::size_t(std::ceil(want))));
    if (out.rigid < 2 || n < 16) return;
    if (replica_errors(c, ref, out.E_raw, out.E_flat, prm.min_error_replicas, out)) return;
    const std::size_t blocks = n / out.block;
    Random rng(prm.seed);
    std::vector<double> raw, flat;
    std::vector<std::size_t> take;
    for (std::size_t b = 0; b < prm.n_bootstrap; ++b) {
        take.clear();
        for (std::size_t k = 0; k < blocks; ++k) {
            const auto first = static_cast<std::size_t>(rng.uniform() * double(blocks)) * out.block;
            for (std::size_t t = first; t < first + out.block; ++t) take.push_back(t);
        }
        const auto [er_b, ef_b] = ratio_estimates(c, take, ref);
        raw.push_back(er_b);
        flat.push_back(ef_b);
    }
    BootstrapOptions bo;
    out.E_raw_err = summarize_replicates(out.E_raw, raw, blocks, bo).error;
    out.E_flat_err = summarize_replicates(out.E_flat, flat, blocks, bo).error;
}

/// Chi-squared of the visit counts against the predicted probabilities, counts divided by the
/// statistical inefficiency g = 2 tau (correlated samples), bins with expected < 5 pooled.
void frequency_test(ColumnEstimate& c, double g, double p_min) {
    double n = 0;
    for (auto v : c.reference_visits) n += double(v);
    n += double(c.unknown);
    if (n == 0) return;
    const double ne = n / std::max(g, 1.0);
    double chi2 = 0, pool_o = double(c.unknown) / std::max(g, 1.0), pool_e = 0;
    int bins = 0;
    for (std::size_t s = 0; s < c.reference_visits.size(); ++s) {
        const double o = double(c.reference_visits[s]) / std::max(g, 1.0), e = ne * c.reference_p_raw[s];
        if (e < 5) {
            pool_o += o;
            pool_e += e;
            continue;
        }
        chi2 += (o - e) * (o - e) / e;
        ++bins;
    }
    if (pool_e >= 5 || (pool_e > 0 && bins > 0)) {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / std::max(pool_e, 1e-300);
        ++bins;
    } else if (pool_o > 0 && pool_e == 0) {
        chi2 = std::numeric_limits<double>::infinity();  // visits where the reference has no state
        ++bins;
    }
    c.chi2_dof = std::max(bins - 1, 1);
    c.chi2 = chi2;
    c.chi2_p = std::isfinite(chi2) ? gsl_cdf_chisq_Q(chi2, c.chi2_dof) : 0.0;
    c.frequencies_ok = c.chi2_p > p_min;
}

/// The statistical inefficiency g = 2 tau_int of the visit counts: the largest over the states holding
/// at least 5% of the rigid visits of their occupation indicator (blocking_analysis), at least 1.
double visit_inefficiency(const std::vector<std::int32_t>& visits, std::size_t states) {
    std::vector<std::size_t> count(states, 0);
    std::size_t rigid = 0;
    for (auto v : visits)
        if (v >= 0) ++count[std::size_t(v)], ++rigid;
    double g = 1;
    for (std::size_t s = 0; s < states; ++s) {
        if (double(count[s]) < 0.05 * double(rigid)) continue;
        std::vector<double> ind;
        for (auto v : visits) ind.push_back(v == std::int32_t(s) ? 1.0 : 0.0);
        const double tau = tau_of(ind);
        if (std::isfinite(tau)) g = std::max(g, 2 * tau);
    }
    return g;
}

/// The reference count as the analysis uses it: each run state's reference index, energies, log weights.
struct Reference {
    const EnumerationResult* count = nullptr;
    std::vector<std::ptrdiff_t> to_ref;  ///< per run state: the matching reference state, or -1
    std::vector<double> E, lw_raw, lw_flat;

    Reference(const ExchangeResult& r, const EnumerationResult* ref) : count(ref), to_ref(r.states.size(), -1) {
        if (!ref) return;
        StateCatalogue cat(r.params.energy_tol, r.params.spectrum_tol);
        for (const auto& s : ref->states) cat.add(s.analysis);
        for (std::size_t k = 0; k < r.states.size(); ++k) to_ref[k] = cat.find(r.states[k].analysis);
        for (const auto& s : ref->states) E.push_back(s.analysis.E);
        lw_raw = det_h_log_weights(*ref);
        lw_flat = flat_log_weights(*ref);
    }
};

/// Column m's bottom visits counted by kind, and the series the averages need.
ColumnSeries count_visits(const ExchangeResult& r, std::size_t m, const Reference& ref, ColumnEstimate& c) {
    const auto& v = r.visits[m];
    c.samples = v.size();
    ColumnSeries cs;
    const RungSeries& bottom = r.series[r.params.ladder.rung(m, 0)];
    if (bottom.replica.size() == v.size()) cs.replica = bottom.replica;
    std::vector<std::uint8_t> seen(r.states.size(), 0);
    if (ref.count) c.reference_visits.assign(ref.count->states.size(), 0);
    for (std::int32_t code : v) {
        const bool rigid = code >= 0;
        cs.rigid.push_back(rigid);
        cs.E.push_back(rigid ? r.states[std::size_t(code)].analysis.E : 0.0);
        cs.ln_det.push_back(rigid ? r.states[std::size_t(code)].analysis.ln_det_H : 0.0);
        switch (code) {
            case visit_saddle: ++c.saddle; break;
            case visit_floppy: ++c.floppy; break;
            case visit_unjammed: ++c.unjammed; break;
            case visit_unbalanced: ++c.unbalanced; break;
            case visit_rattlers: ++c.rattlers; break;
            default:
                ++c.rigid;
                seen[std::size_t(code)] = 1;
                if (ref.count) {
                    const auto k = ref.to_ref[std::size_t(code)];
                    if (k >= 0)
                        ++c.reference_visits[std::size_t(k)];
                    else
                        ++c.unknown;
                }
        }
    }
    for (auto s : seen) c.distinct_states += s;
    cs.states_seen = std::move(seen);
    return cs;
}

/// The exact values of column c and the tests against them.
void compare_with_count(const ExchangeResult& r, std::size_t m, const Reference& ref, const ExchangeAnalysis& a,
                        ColumnEstimate& c) {
    c.E_raw_exact = canonical_average(ref.E, ref.lw_raw, c.T_star);
    c.E_flat_exact = canonical_average(ref.E, ref.lw_flat, c.T_star);
    c.reference_p_raw = canonical_probabilities(ref.E, ref.lw_raw, c.T_star);
    c.raw_ok = std::abs(c.E_raw - c.E_raw_exact) <= a.exact_sigma * c.E_raw_err;
    c.flat_ok = std::abs(c.E_flat - c.E_flat_exact) <= a.exact_sigma * c.E_flat_err;
    frequency_test(c, visit_inefficiency(r.visits[m], r.states.size()), a.exact_p_min);
}

/// The round-trip statistics: fewest and mean per replica, and the two verdicts made of them.
void round_trip_statistics(const ExchangeResult& r, const ExchangeAnalysisParams& prm, ExchangeAnalysis& a) {
    a.min_round_trips = r.round_trips.empty() ? 0 : *std::min_element(r.round_trips.begin(), r.round_trips.end());
    double sum = 0;
    for (auto t : r.round_trips) sum += double(t);
    a.mean_round_trips = r.round_trips.empty() ? 0 : sum / double(r.round_trips.size());
    a.any_round_trip = a.min_round_trips >= 1;
    a.equilibrated = a.min_round_trips >= prm.min_round_trips;
}

/// Costs and the verdict (after round_trip_statistics); without a round trip every equilibrium number is
/// withdrawn.
void diagnose(const ExchangeResult& r, const ExchangeAnalysisParams& prm, ExchangeAnalysis& a) {
    a.exchange_overhead = r.md_seconds > 0 ? r.exchange_seconds / r.md_seconds : NAN;
    a.assign_fraction = r.wall_seconds > 0 ? r.assign_seconds / r.wall_seconds : NAN;
    a.atom_steps_per_second_per_rung =
        r.md_seconds > 0 ? r.atom_steps / r.md_seconds / double(std::max<std::size_t>(1, r.params.ladder.rungs())) : NAN;
    a.seconds_to_5_round_trips = a.min_round_trips > 0 ? r.wall_seconds * 5.0 / double(a.min_round_trips) : NAN;
    if (!a.any_round_trip) {
        for (auto& c : a.columns) {
            c.E_raw = c.E_raw_err = c.E_flat = c.E_flat_err = c.E_raw_predicted_z = c.E_flat_predicted_z = NAN;
            c.prediction_ok = c.flat_prediction_ok = true;
        }
        a.curve.clear();
        a.state_weights.clear();
        a.verdict = fmt::format("not equilibrated: a replica made no round trip bottom -> top -> bottom in {} rounds; "
                                "no equilibrium number is given",
                                r.rounds_done);
        return;
    }
    a.exact_passed = a.has_reference;
    for (const auto& c : a.columns) a.exact_passed = a.exact_passed && c.raw_ok && c.flat_ok && c.frequencies_ok;
    a.verdict = a.equilibrated ? fmt::format("equilibrated: every replica made >= {} round trips (min {}, mean {:.1f})",
                                             prm.min_round_trips, a.min_round_trips, a.mean_round_trips)
                               : fmt::format("short: the fewest round trips of a replica is {} (< {}): the errors are "
                                             "not calibrated (0.6-1.5x the scatter over reruns of such a run)",
                                             a.min_round_trips, prm.min_round_trips);
    for (const auto& c : a.columns)
        if (!c.top_unseen.empty() && std::abs(c.top_unseen_shift) >= prm.unseen_shift_sigmas * c.E_raw_err)
            a.verdict += fmt::format("; T* {:.3g}: its top row found {} basin(s) its bottom never weighed, worth a "
                                     "shift of {:+.2e} ({:+.1f} errors) of <E>_raw at the flat measure's weights: "
                                     "its errors do not cover them (more round trips)",
                                     c.T_star, c.top_unseen.size(), c.top_unseen_shift,
                                     c.top_unseen_shift / c.E_raw_err);
    for (const auto& c : a.columns)
        if (!c.prediction_ok)
            a.verdict += fmt::format("; T* {:.3g}: <E>_raw is {:+.1f} errors from the {:.6e} its {} basins predict at "
                                     "the flat measure's weights (threshold {:.2f}: {:g}% family-wise): a state "
                                     "its bottom visited too rarely, or a raw measure that is not the flat one "
                                     "over 1/|det' H|",
                                     c.T_star, c.E_raw_predicted_z, c.E_raw_predicted,
                                     c.predicted_basins, a.prediction_sigma, 100 * a.prediction_alpha);
    for (const auto& c : a.columns)
        if (!c.flat_prediction_ok)
            a.verdict += fmt::format("; T* {:.3g}: <E>_flat is {:+.1f} errors from the {:.6e} its {} basins predict "
                                     "at the flat measure's weights (threshold {:.2f}): a stiff state its bottom "
                                     "visited too rarely (more rounds)",
                                     c.T_star, c.E_flat_predicted_z, c.E_flat_predicted, c.predicted_basins,
                                     a.prediction_sigma);
    if (a.has_reference)
        a.verdict += fmt::format("; exact test {} ({} comparisons with the count, each within {:.2f} sigma or "
                                 "above p = {:.2g}: {:g}% family-wise)",
                                 a.exact_passed ? "passed" : "FAILED (see the columns)", 3 * a.columns.size(),
                                 a.exact_sigma, a.exact_p_min, 100 * a.exact_alpha);
}

}  // namespace

ExchangeAnalysis analyse_exchange(const ExchangeResult& r, const EnumerationResult* reference,
                                  const ExchangeAnalysisParams& prm) {
    ExchangeAnalysis a;
    const ExchangeLadder& ladder = r.params.ladder;
    a.has_reference = reference != nullptr;
    if (reference) {  // Bonferroni over the 3 comparisons of every column
        a.exact_alpha = prm.exact_alpha;
        a.exact_p_min = prm.exact_alpha / (3.0 * double(std::max<std::size_t>(ladder.columns(), 1)));
        a.exact_sigma = gsl_cdf_ugaussian_Qinv(0.5 * a.exact_p_min);
    }
    a.prediction_alpha = prm.prediction_alpha;  // Bonferroni over the columns
    a.prediction_sigma =
        gsl_cdf_ugaussian_Qinv(0.5 * prm.prediction_alpha / double(std::max<std::size_t>(ladder.columns(), 1)));
    round_trip_statistics(r, prm, a);
    const Reference ref(r, reference);
    StateCatalogue bottom(r.params.energy_tol, r.params.spectrum_tol);  // the run's states, for the top's
    for (const auto& s : r.states) bottom.add(s.analysis);
    for (std::size_t m = 0; m < ladder.columns(); ++m) {
        ColumnEstimate c;
        c.T_star = ladder.T_star[m];
        const ColumnSeries cs = count_visits(r, m, ref, c);
        averages(cs, prm, r.series[ladder.rung(m, 0)].E, a.mean_round_trips, c);
        const std::vector<std::uint8_t> top_seen = top_mobility(r, m, c);
        basin_prediction(r, bottom, cs.states_seen, top_seen, c);
        c.E_raw_predicted_z = (c.E_raw - c.E_raw_predicted) / c.E_raw_err;
        c.prediction_ok = !(std::abs(c.E_raw_predicted_z) > a.prediction_sigma);
        c.E_flat_predicted_z = (c.E_flat - c.E_flat_predicted) / c.E_flat_err;
        c.flat_prediction_ok = !(std::abs(c.E_flat_predicted_z) > a.prediction_sigma);
        if (reference) {
            compare_with_count(r, m, ref, a, c);
            if (std::abs(c.E_raw_exact - c.E_flat_exact) > 3 * std::max(c.E_raw_err, c.E_flat_err))
                a.exact_distinguishable = true;
        }
        a.columns.push_back(std::move(c));
    }
    // The MBAR views need a rigid sample somewhere, and mean nothing before every replica's first round
    // trip (diagnose withdraws them then): a short run, with its start memory removed, may have neither.
    std::size_t rigid = 0;
    for (const auto& c : a.columns) rigid += c.rigid;
    if (rigid > 0 && a.any_round_trip) {
        a.curve = mbar_curve(r, a.columns, prm);
        if (ladder.columns() >= 2) {
            const std::size_t units = bottom_replicas(bottom_samples(r));
            a.curve_error_replicas = units >= std::max<std::size_t>(prm.min_error_replicas, 2) ? units : 0;
        }
        a.state_weights = state_weights(r, a.columns, prm);
    }
    if (reference && !a.state_weights.empty()) {  // ln(48/|Aut|), normalised over the visited states
        double top = -std::numeric_limits<double>::infinity(), z = 0;
        for (auto& w : a.state_weights)
            if (ref.to_ref[w.state] >= 0) w.ln_g_exact = ref.lw_flat[std::size_t(ref.to_ref[w.state])];
        for (const auto& w : a.state_weights)
            if (std::isfinite(w.ln_g_exact) && std::isfinite(w.ln_g)) top = std::max(top, w.ln_g_exact);
        for (const auto& w : a.state_weights)
            if (std::isfinite(w.ln_g_exact) && std::isfinite(w.ln_g)) z += std::exp(w.ln_g_exact - top);
        for (auto& w : a.state_weights) w.ln_g_exact -= top + std::log(z);
    }
    if (reference)
        for (auto& p : a.curve) {
            p.E_raw_exact = canonical_average(ref.E, ref.lw_raw, p.T_star);
            p.E_flat_exact = canonical_average(ref.E, ref.lw_flat, p.T_star);
        }
    diagnose(r, prm, a);
    return a;
}

}  // namespace edwards
