// The random-effects error of a mean over replicas (ReplicaError.hpp).
#include "edwards/analysis/ReplicaError.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

namespace edwards {

ReplicaError replica_error(std::span<const double> values, double within) {
    ReplicaError r;
    r.within = within;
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
    r.between = std::sqrt(s2 / static_cast<double>(R));
    r.between_dominates = r.between > within;
    r.error = std::max(r.between, within);
    return r;
}

BlockingResult replica_blocking(const std::vector<std::vector<double>>& series) {
    if (series.size() == 1) return blocking_analysis(series.front());
    std::vector<double> all, means;
    for (const auto& s : series) {
        if (s.empty()) continue;  // a replica without samples (no quench converged) has no mean
        all.insert(all.end(), s.begin(), s.end());
        double m = 0;
        for (double v : s) m += v;
        means.push_back(m / static_cast<double>(s.size()));
    }
    BlockingResult pooled = blocking_analysis(all);
    pooled.standard_error = replica_error(means, pooled.standard_error).error;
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

/// The error of `b` widened to the spread of the replicas' values when that is larger.
void widen(BootstrapValue& b, const std::vector<double>& replica_values) {
    const ReplicaError e = replica_error(replica_values, b.error);
    if (!e.between_dominates) return;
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
    widen(r.D, D);
    widen(r.drift_velocity, v);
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
        widen(r.chi, chi);
        widen(r.T_eff, T);
        widen(r.T_eff_parametric, Tp);
    }
    return r;
}

}  // namespace edwards
