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
// The sample variance s^2 of the m_r estimates sigma_b^2 + mean(e_r^2) without bias, but with R - 1
// degrees of freedom; the within error W (blocking or bootstrap) has nu. Which variance of M to report
// is decided by an F test, the "sometimes pool" estimator of random-effects ANOVA (Bancroft 1944; Paull
// 1950): with B = s^2 / R,
//     B > c W^2:  error^2 = B                                  (the replicas differ: their spread)
//     else:       error^2 = (nu W^2 + (R - 1) B) / (nu + R - 1) (no evidence that they differ: both
//                                                                estimate one variance, pooled by dof)
// c = F^{-1}_{R-1, nu}(0.95). The rule before, max(B, W^2), is biased up where the replicas do not
// differ: with R = 2, B / W^2 ~ chi^2_1 and E[max(chi^2_1, 1)] = 1.48, so errors 1.2x too large (AR(1)
// pairs without offsets: 1.20, now 1.08; shear_200 at a fixed phi = 0.647, 40 reruns: T_eff 1.24 ->
// 1.00, D 1.16 -> 1.02; test_replica_error.cpp, README "Error bars, calibrated against reruns"). The
// test keeps the spread wherever it is clearly larger, so where the replicas' volumes differ the error
// stays the spread (AR(1) pairs with offsets of 2.3x and 20x the within variance: 0.97 and 1.00 of the
// truth; the rule before 1.04 and 1.00). With R = 1 it is the within error. With few
// replicas s^2 is itself uncertain (R - 1 degrees of freedom): a 95% interval is +- t_quantile_95(R)
// errors (t_{R-1, 0.975}; 12.7 for R = 2, 3.18 for R = 4), as in the Hartung-Knapp interval of a
// random-effects meta-analysis; with 1.96 instead, 4 replicas whose spread dominates cover only ~87%
// (test_replica_error.cpp).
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
    double within_dof = INFINITY;  ///< its degrees of freedom (infinite: exact)
    double threshold = NAN;  ///< c of the F test: the spread is taken where B > c within^2
    bool between_dominates = false;  ///< the F test found the replicas to differ: the error is the spread
    std::size_t replicas = 0;
};

/// The F test's c for R replicas and a within error of `within_dof` degrees of freedom:
/// F^{-1}_{R-1, nu}(0.95) (infinite nu: chi^2_{R-1}(0.95) / (R - 1), 3.84 for R = 2). Infinite for R < 2.
double replica_pool_threshold(std::size_t replicas, double within_dof);

/// The error of the mean of `replica_values` (R of them) given a within-replica error of `within_dof`
/// degrees of freedom (the file comment): s / sqrt(R) where the F test finds the replicas to differ,
/// else the dof-weighted pool of within^2 and s^2 / R (exactly `within` for infinite within_dof).
/// With R < 2, or a non-finite replica value, the within error; a non-finite within error is returned as is.
ReplicaError replica_error(std::span<const double> replica_values, double within, double within_dof = INFINITY);

/// Blocking of a series measured in several replicas: blocking_analysis of their concatenation (mean,
/// levels, tau_int), its standard_error replaced by replica_error of the replica means, with the within
/// error from each replica's own blocking (sum over r of (n_r / n)^2 SE_r^2, dof the sum of n_blocks_r - 1
/// at each replica's plateau level; the concatenation's, if a replica has fewer than 8 samples). The
/// joined series would carry the replicas' offsets into the within error (test_replica_error.cpp).
/// With one replica, exactly blocking_analysis of it. Empty replicas are skipped.
/// Throws InputError as blocking_analysis for a concatenation shorter than 8 samples.
BlockingResult replica_blocking(const std::vector<std::vector<double>>& series);

/// The response of tracers measured in several independent replicas (one TrajectorySet each, with the
/// same dt), pooled: estimate_response of all their tracers with one bootstrap unit per replica (cut
/// into options.time_blocks), then, with two or more replicas, each replica's D, v and chi fitted over
/// the pooled estimate's lags and window, and each error combined with the spread of those values as an
/// error of their mean by replica_error with the bootstrap error as the within error (n_units - 1
/// degrees of freedom; the percentile interval scaled about the value by the same factor). Units of the
/// pooled bootstrap are time blocks of whole replicas, so it carries only 1/n_units of their offsets
/// (unlike the joined blocking series). T_eff and T_eff_parametric (ratios D F / v) take the spread of their
/// delta-method replica values T (D_r / D - v_r / v): a replica's own ratio has the heavy tail of
/// 1 / v_r (measured on 4 replicas of 10 walks: its spread made the error 1.56x too large). The values are the pooled fits'.
/// One replica: estimate_response(replicas[0] as one unit, F, options). A replica with fewer than 2
/// tracers gives no value of its own (then no widening). Throws as estimate_response.
ResponseEstimate estimate_replica_response(const std::vector<TrajectorySet>& replicas, double F,
                                           const ResponseOptions& options = {});

}  // namespace edwards
