// The error of a mean over independent replicas whose own means differ by more than their errors.
//
// A quantity measured in R independent replicas (packings) and pooled: each replica r gives a mean m_r
// with a within-replica error e_r (blocking over its time series, or a bootstrap over its time blocks).
// If the replicas differ systematically (at N = 200 each keeps the volume its pressure-controlled
// pre-shear reached, and <E> varies with that volume by several within-replica errors), the pooled
// mean M = (1/R) sum m_r has the random-effects variance
//     Var(M) = sigma_b^2 / R + (1/R^2) sum e_r^2,
// sigma_b^2 the variance of the replicas' true means. Errors from blocks or units pooled over the
// replicas see sigma_b only through the few replicas' differences folded into many units, so they
// underestimate Var(M) (measured: <E> of shear_200 at strain 4, 40 reruns: reported/actual 0.55).
// The sample variance s^2 of the m_r estimates sigma_b^2 + mean(e_r^2) without bias, so
//     error^2 = max(s^2 / R, within^2),  within^2 = (1/R^2) sum e_r^2 (or a pooled within error:
//     the blocking or bootstrap error of all replicas together, as the shear protocol uses),
// i.e. the larger of the between-replica spread and the within-replica error, each as the variance
// of the pooled mean. With R = 1 it is the within error. With few replicas s^2 is itself uncertain
// (R - 1 degrees of freedom): a 95% interval is +- t_quantile_95(R) errors (t_{R-1, 0.975}; 12.7 for
// R = 2, 3.18 for R = 4), as in the Hartung-Knapp interval of a random-effects meta-analysis; with
// 1.96 instead, 4 replicas whose spread dominates cover only ~87% (test_replica_error.cpp).
#pragma once
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/Displacement.hpp"
#include "edwards/analysis/Response.hpp"

namespace edwards {

struct ReplicaError {
    double error = NAN;    ///< one-sigma error of the pooled mean
    double between = NAN;  ///< s / sqrt(R): the replicas' spread as an error of their mean (NaN for R < 2)
    double within = NAN;   ///< the within-replica error given
    bool between_dominates = false;  ///< the error is the between-replica spread
    std::size_t replicas = 0;
};

/// error = sqrt(max(s^2 / R, within^2)), s^2 the sample variance of `replica_values` (R >= 2; with
/// R < 2, or a non-finite replica value, the within error). A non-finite within error is returned as is.
ReplicaError replica_error(std::span<const double> replica_values, double within);

/// Blocking of a series measured in several replicas: blocking_analysis of their concatenation, its
/// standard_error widened to replica_error of the replica means where their spread is larger (the
/// blocking error of the concatenation is the within error: measured on AR(1) replicas without
/// offsets its rms is 0.99 of the truth, test_replica_error.cpp). Where it is not larger, or with one
/// replica, the result is exactly blocking_analysis of the concatenation. Empty replicas are skipped.
/// Throws InputError as blocking_analysis for a concatenation shorter than 8 samples.
BlockingResult replica_blocking(const std::vector<std::vector<double>>& series);

/// The response of tracers measured in several independent replicas (one TrajectorySet each, with the
/// same dt), pooled: estimate_response of all their tracers with one bootstrap unit per replica (cut
/// into options.time_blocks), then, with two or more replicas, each replica's D, v and chi fitted over
/// the pooled estimate's lags and window, and each error widened to the spread of those values as an
/// error of their mean where that is larger (replica_error; the percentile interval scaled about the
/// value by the same factor). T_eff and T_eff_parametric (ratios D F / v) take the spread of their
/// delta-method replica values T (D_r / D - v_r / v): a replica's own ratio has the heavy tail of
/// 1 / v_r (measured on 4 replicas of 10 walks: its spread made the error 1.56x too large). The values are the pooled fits'.
/// One replica: estimate_response(replicas[0] as one unit, F, options). A replica with fewer than 2
/// tracers gives no value of its own (then no widening). Throws as estimate_response.
ResponseEstimate estimate_replica_response(const std::vector<TrajectorySet>& replicas, double F,
                                           const ResponseOptions& options = {});

}  // namespace edwards
