// The MBAR views of an exchange run: the bottom rungs' samples as MBAR input, <E>(T*) curves, flat weights.
#include "ExchangeMbar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/analysis/MbarBootstrap.hpp"

namespace edwards {

BottomSamples bottom_samples(const ExchangeResult& r) {
    const ExchangeLadder& l = r.params.ladder;
    BottomSamples b;
    for (std::size_t m = 0; m < l.columns(); ++m) {
        const RungSeries& s = r.series[l.rung(m, 0)];
        const bool has_replica = s.replica.size() == s.E.size();
        b.n_k.push_back(s.E.size());
        for (std::size_t t = 0; t < s.E.size(); ++t) {
            const std::int32_t v = r.visits[m][t];
            const bool rigid = v >= 0;
            b.E.push_back(s.E[t]);
            b.Ej.push_back(s.E_jammed[t]);
            b.code.push_back(v);
            b.replica.push_back(has_replica ? s.replica[t] : -1);
            b.Es.push_back(rigid ? r.states[std::size_t(v)].analysis.E : 0.0);
            b.lg_raw.push_back(rigid ? 0.0 : -std::numeric_limits<double>::infinity());
            b.lg_flat.push_back(rigid ? r.states[std::size_t(v)].analysis.ln_det_H
                                      : -std::numeric_limits<double>::infinity());
        }
    }
    return b;
}

Mbar bottom_mbar(const ExchangeResult& r, const BottomSamples& b) {
    const ExchangeLadder& l = r.params.ladder;
    const std::size_t K = l.columns(), N = b.E.size();
    Eigen::MatrixXd u(K, N);
    for (std::size_t k = 0; k < K; ++k) {
        const TemperaturePoint p = l.point(l.rung(k, 0));
        for (std::size_t n = 0; n < N; ++n) u(Eigen::Index(k), Eigen::Index(n)) = b.E[n] / p.T_star + b.Ej[n] / p.T_aux;
    }
    return Mbar(u, b.n_k);
}

std::vector<double> target_potential(const BottomSamples& b, double T_star, double r0) {
    std::vector<double> u(b.E.size());
    for (std::size_t n = 0; n < u.size(); ++n) u[n] = b.E[n] / T_star + b.Ej[n] / (r0 * T_star);
    return u;
}

std::size_t bottom_replicas(const BottomSamples& b) {
    std::int32_t top = -1;
    for (std::int32_t x : b.replica) {
        if (x < 0) return 0;
        top = std::max(top, x);
    }
    std::vector<std::uint8_t> seen(std::size_t(top + 1), 0);
    for (std::int32_t x : b.replica) seen[std::size_t(x)] = 1;
    std::size_t units = 0;
    for (auto x : seen) units += x;
    return units;
}

MbarBootstrapOptions bottom_bootstrap(const std::vector<ColumnEstimate>& cols, const BottomSamples& b,
                                      std::size_t min_replicas, std::size_t replicates, std::uint64_t seed) {
    MbarBootstrapOptions bo;
    bo.bootstrap.n_replicates = replicates;
    bo.bootstrap.seed = seed;
    if (bottom_replicas(b) >= std::max<std::size_t>(min_replicas, 2)) {
        // Replica ids compacted to 0..U-1 in order of first appearance.
        std::vector<std::ptrdiff_t> id;
        bo.clusters.reserve(b.replica.size());
        std::size_t next = 0;
        for (std::int32_t x : b.replica) {
            if (std::size_t(x) >= id.size()) id.resize(std::size_t(x) + 1, -1);
            if (id[std::size_t(x)] < 0) id[std::size_t(x)] = std::ptrdiff_t(next++);
            bo.clusters.push_back(std::size_t(id[std::size_t(x)]));
        }
        return bo;
    }
    bo.block_lengths.clear();
    for (const auto& c : cols) bo.block_lengths.push_back(c.block);
    return bo;
}

namespace {

/// ln g_s of every visited state (StateWeight), normalised over them, from one MBAR fit; E_state[s] is
/// state s's energy.
std::vector<double> state_log_weights(const Mbar& mbar, const BottomSamples& b, const std::vector<double>& grid,
                                      double r0, const std::vector<double>& E_state, std::size_t modes) {
    const std::size_t states = E_state.size();
    std::vector<double> best_p(states, 0.0), ln_g(states, NAN);
    for (double ts : grid) {
        const MbarReweighting w = mbar.reweight(target_potential(b, ts, r0), b.lg_flat);
        std::vector<double> p(states, 0.0);
        for (std::size_t n = 0; n < b.code.size(); ++n)
            if (b.code[n] >= 0) p[std::size_t(b.code[n])] += w.weights[n];
        for (std::size_t s = 0; s < states; ++s)
            if (p[s] > best_p[s]) {
                best_p[s] = p[s];
                ln_g[s] = std::log(p[s]) + E_state[s] / ts - w.free_energy - 0.5 * double(modes) * std::log(ts);
            }
    }
    double top = -std::numeric_limits<double>::infinity();
    for (double x : ln_g)
        if (std::isfinite(x)) top = std::max(top, x);
    double z = 0;
    for (double x : ln_g)
        if (std::isfinite(x)) z += std::exp(x - top);
    for (double& x : ln_g)
        if (std::isfinite(x)) x -= top + std::log(z);
    return ln_g;
}

/// The error of state s's ln g from a bootstrap whose components are the S states' ln g, then their g:
/// the log's spread, or sd(g) / g where at least `lost_fraction` of the solved replicates lost the state
/// (g = 0; a failed solve is NaN and counts as neither). state_weights says why.
double ln_g_error(const BootstrapVectorResult& res, std::size_t s, double lost_fraction) {
    const std::size_t S = res.estimate.size() / 2;
    std::size_t valid = 0, lost = 0;
    for (const std::vector<double>& x : res.replicates)
        if (x.size() == 2 * S && std::isfinite(x[S + s])) ++valid, lost += x[S + s] == 0.0;
    const bool switch_to_g = lost > 0 && double(lost) >= lost_fraction * double(valid);
    return switch_to_g && std::isfinite(res.estimate[s]) ? res.error[S + s] / std::exp(res.estimate[s]) : res.error[s];
}

}  // namespace

/// <E>(T*) raw and flat by MBAR over the bottom rungs (CurvePoint).
std::vector<CurvePoint> mbar_curve(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                   const ExchangeAnalysisParams& prm) {
    const ExchangeLadder& l = r.params.ladder;
    const std::size_t K = l.columns();
    if (K < 2 || prm.curve_points < 2) return {};
    const BottomSamples b = bottom_samples(r);
    const Mbar mbar = bottom_mbar(r, b);
    std::vector<CurvePoint> out(prm.curve_points);
    std::vector<std::vector<double>> u_t(prm.curve_points);
    std::vector<MbarExpectation> targets;
    const double lo = l.T_star.front(), hi = l.T_star.back(), r0 = l.ratio.front();
    for (std::size_t i = 0; i < prm.curve_points; ++i) {
        const double ts = lo * std::pow(hi / lo, double(i) / double(prm.curve_points - 1));
        out[i].T_star = ts;
        u_t[i] = target_potential(b, ts, r0);
        out[i].effective_samples = mbar.reweight(u_t[i], b.lg_raw).effective_samples;
    }
    for (std::size_t i = 0; i < prm.curve_points; ++i) targets.push_back({u_t[i], b.Es, b.lg_raw});
    for (std::size_t i = 0; i < prm.curve_points; ++i) targets.push_back({u_t[i], b.Es, b.lg_flat});
    const BootstrapVectorResult e =
        bootstrap_expectations(mbar, targets,
                               bottom_bootstrap(cols, b, prm.min_error_replicas, prm.curve_bootstrap, prm.seed));
    for (std::size_t i = 0; i < prm.curve_points; ++i) {
        out[i].E_raw = e.estimate[i];
        out[i].E_raw_err = e.error[i];
        out[i].E_flat = e.estimate[prm.curve_points + i];
        out[i].E_flat_err = e.error[prm.curve_points + i];
    }
    return out;
}

/// StateWeight of every visited state, errors by bottom_bootstrap. The bootstrap's statistic is each
/// state's ln g and its g (0 where a replicate drew none of the replicas that visited the state). The
/// error of ln g is the spread of its replicates while every replicate keeps the state; where some lose
/// it (a state held by a few replicas: each is undrawn with probability (1 - 1/U)^U ~ e^-1), the log of
/// those is -inf and leaving them out shrinks the spread (one holder: the drawn copies are 1, 2, 3, ...,
/// whose log spreads about 0.5 where the count's relative error is 1). Then the error is sd(g) / g over
/// every replicate, the delta method on the linear weight, the lost ones counted as 0, where at least
/// ExchangeAnalysisParams::lost_state_fraction of the replicates lose it. The 20 exchange_xe
/// reruns, re-analysed (README, "state weights"): the two states held by 1-2 replicas had errors 0.62 and
/// 0.63 of their scatter about the count with the log's spread, 1.11 and 0.95 with this; sd(g) / g for
/// every state would give the common ones 1.4-1.7, where the log's spread gives 0.95-1.16.
std::vector<StateWeight> state_weights(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                       const ExchangeAnalysisParams& prm) {
    const ExchangeLadder& l = r.params.ladder;
    if (l.columns() < 2 || r.states.empty()) return {};
    const BottomSamples b = bottom_samples(r);
    const Mbar mbar = bottom_mbar(r, b);
    std::vector<double> grid;
    const std::size_t points = std::max<std::size_t>(prm.curve_points, 2);
    for (std::size_t i = 0; i < points; ++i)
        grid.push_back(l.T_star.front() * std::pow(l.T_star.back() / l.T_star.front(), double(i) / double(points - 1)));
    const std::size_t modes = 3 * r.states[0].x.size() - 3, S = r.states.size();
    std::vector<double> E_state;
    for (const auto& st : r.states) E_state.push_back(st.analysis.E);
    const BootstrapVectorResult res = mbar_bootstrap(
        mbar,
        [&](const Mbar& m) {
            std::vector<double> v = state_log_weights(m, b, grid, l.ratio.front(), E_state, modes);
            for (std::size_t s = 0; s < S; ++s) v.push_back(std::isnan(v[s]) ? 0.0 : std::exp(v[s]));
            return v;
        },
        bottom_bootstrap(cols, b, prm.min_error_replicas, prm.curve_bootstrap, prm.seed + 1));
    std::vector<StateWeight> out;
    for (std::size_t s = 0; s < S; ++s)
        out.push_back({s, r.states[s].analysis.E, res.estimate[s], ln_g_error(res, s, prm.lost_state_fraction), NAN});
    return out;
}

}  // namespace edwards
