// The random-effects error of a mean over replicas (ReplicaError.hpp).
#include "edwards/analysis/ReplicaError.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "edwards/core/Error.hpp"

namespace edwards {

double replica_pool_threshold(std::size_t replicas, double within_dof) {
    if (replicas < 2) return INFINITY;
    const double df1 = static_cast<double>(replicas - 1);
    if (!(within_dof < INFINITY)) return gsl_cdf_chisq_Pinv(0.95, df1) / df1;
    return gsl_cdf_fdist_Pinv(0.95, df1, std::max(within_dof, 1.0));
}

ReplicaError replica_error(std::span<const double> values, double within, double within_dof) {
    ReplicaError r;
    r.within = within;
    r.within_dof = within_dof;
    r.error = within;
    r.replicas = values.size();
    const std::size_t R = values.size();
    if (R < 2 || !std::isfinite(within)) return r;
    double m = 0;
    for (double v : values) {
        if (!std::isfinite(v)) return r;
        m += v;
    }
    m /= static_cast<double>(R);
    double s2 = 0;
    for (double v : values) s2 += (v - m) * (v - m);
    s2 /= static_cast<double>(R - 1);
    const double B = s2 / static_cast<double>(R);  // the spread as a variance of the mean, R - 1 dof
    const double W = within * within;
    r.between = std::sqrt(B);
    r.threshold = replica_pool_threshold(R, within_dof);
    r.between_dominates = B > r.threshold * W;
    if (r.between_dominates) {
        r.error = r.between;
    } else if (!(within_dof < INFINITY)) {
        r.error = within;  // an exact within variance: the spread adds nothing
    } else {
        const double df1 = static_cast<double>(R - 1), nu = std::max(within_dof, 1.0);
        r.error = std::sqrt((nu * W + df1 * B) / (nu + df1));
    }
    return r;
}

BlockingResult replica_blocking(const std::vector<std::vector<double>>& series) {
    if (series.size() == 1) return blocking_analysis(series.front());
    std::vector<double> all, means;
    bool each_blockable = true;
    for (const auto& s : series) {
        if (s.empty()) continue;  // a replica without samples (no quench converged) has no mean
        all.insert(all.end(), s.begin(), s.end());
        double m = 0;
        for (double v : s) m += v;
        means.push_back(m / static_cast<double>(s.size()));
        each_blockable = each_blockable && s.size() >= 8;
    }
    BlockingResult pooled = blocking_analysis(all);
    if (means.size() < 2) return pooled;
    // The within error from each replica's own blocking: blocks of the joined series that straddle
    // two replicas, and the larger blocks the jump between their means makes the plateau rule pick,
    // carry the replicas' offsets into it (AR(1) pairs with offsets of 20x the within variance of
    // their mean: the joined series' error 4.6x the within variance), which would pass the F test below.
    double W2 = pooled.standard_error * pooled.standard_error;
    double nu = static_cast<double>(pooled.levels[pooled.level].n_blocks) - 1;
    if (each_blockable) {
        W2 = 0, nu = 0;
        const double n = static_cast<double>(all.size());
        for (const auto& s : series) {
            if (s.empty()) continue;
            const BlockingResult b = blocking_analysis(s);
            const double w = static_cast<double>(s.size()) / n;  // the pooled mean weighs by samples
            W2 += w * w * b.standard_error * b.standard_error;
            nu += static_cast<double>(b.levels[b.level].n_blocks) - 1;
        }
    }
    pooled.standard_error = replica_error(means, std::sqrt(W2), nu).error;
    return pooled;
}

namespace {

/// The tracers of every replica in one set (views of the replicas' series), one bootstrap unit per replica.
TrajectorySet pool(const std::vector<TrajectorySet>& replicas) {
    TrajectorySet all;
    if (replicas.empty()) throw InputError("estimate_replica_response: no replicas given");
    all.dt = replicas.front().dt;
    for (std::size_t r = 0; r < replicas.size(); ++r) {
        const TrajectorySet& s = replicas[r];
        if (s.dt != all.dt)
            throw InputError(fmt::format("estimate_replica_response: replica {} has dt = {}, replica 0 has {}", r,
                                         s.dt, all.dt));
        for (std::size_t i = 0; i < s.size(); ++i) {
            all.views.push_back(s.series(i));
            all.unit.push_back(r);
        }
    }
    const bool ranges = std::any_of(replicas.begin(), replicas.end(),
                                    [](const TrajectorySet& s) { return !s.begin.empty() || !s.end.empty(); });
    if (ranges)
        for (const TrajectorySet& s : replicas)
            for (std::size_t i = 0; i < s.size(); ++i) all.begin.push_back(s.first(i)), all.end.push_back(s.last(i));
    return all;
}

/// The error of `b` (a bootstrap over `units` units) combined with the spread of the replicas' values
/// (replica_error, within_dof = units - 1); the percentile interval scaled about the value alike.
void widen(BootstrapValue& b, const std::vector<double>& replica_values, std::size_t units) {
    const ReplicaError e = replica_error(replica_values, b.error, static_cast<double>(units) - 1);
    if (!std::isfinite(e.error) || !(b.error > 0) || e.error == b.error) return;
    const double f = e.error / b.error;
    b.ci_low = b.value - f * (b.value - b.ci_low);
    b.ci_high = b.value + f * (b.ci_high - b.value);
    b.error = e.error;
}

}  // namespace

ResponseEstimate estimate_replica_response(const std::vector<TrajectorySet>& replicas, double F,
                                           const ResponseOptions& options) {
    ResponseEstimate r = estimate_response(pool(replicas), F, options);
    if (replicas.size() < 2) return r;
    ResponseOptions o = options;
    o.max_lag = r.window.last_lag;  // the pooled lags and window
    o.fit_window = {r.window.first_lag, r.window.last_lag};
    o.bootstrap.n_replicates = 2;  // the values are wanted, not their errors
    std::vector<double> D, v, chi;
    for (const TrajectorySet& one : replicas) {
        if (one.size() < 2) return r;
        TrajectorySet s;  // `one` without its units, as views of its series
        s.dt = one.dt;
        for (std::size_t i = 0; i < one.size(); ++i) s.views.push_back(one.series(i));
        s.begin = one.begin;
        s.end = one.end;  // values only: any units do; each tracer its own keeps >= 2 of them
        const ResponseEstimate e = estimate_response(s, F, o);
        D.push_back(e.D.value);
        v.push_back(e.drift_velocity.value);
        chi.push_back(e.chi.value);
    }
    widen(r.D, D, r.n_units);
    widen(r.drift_velocity, v, r.n_units);
    if (F != 0) {
        // T_eff = D F / v by the delta method: a replica's own ratio D_r F / v_r has the heavy tail of
        // 1 / v_r (few tracers per replica), which the ratio of the pooled fits does not have.
        // T_eff_parametric is the same ratio (2 T = slope of <dz^2>_c against <dz> / F).
        std::vector<double> T, Tp;
        for (std::size_t k = 0; k < D.size(); ++k) {
            const double rel = D[k] / r.D.value - v[k] / r.drift_velocity.value;
            T.push_back(r.T_eff.value * rel);
            Tp.push_back(r.T_eff_parametric.value * rel);
        }
        widen(r.chi, chi, r.n_units);
        widen(r.T_eff, T, r.n_units);
        widen(r.T_eff_parametric, Tp, r.n_units);
    }
    return r;
}

}  // namespace edwards
