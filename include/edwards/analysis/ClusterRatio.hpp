// The error of a ratio of sums, R = sum_t a_t / sum_t b_t, whose samples fall into independent clusters.
//
// Samples of one cluster may be correlated in any way (and clusters may hold different numbers of
// samples); clusters are independent. With A_u, B_u the sums of cluster u over U clusters, the delta
// method (the ratio estimator of cluster sampling) gives
//     Var(R) = U / (U - 1) * sum_u (A_u - R B_u)^2 / (sum_u B_u)^2,
// which carries the covariance of numerator and denominator (A_u - R B_u, not A_u and B_u apart), is
// deterministic, and needs no block length. Clusters with no weight (A_u = B_u = 0) count as units:
// they are samples of the cluster population too. Its relative error is about 1/sqrt(2 (U - 1)).
#pragma once
#include <cmath>
#include <span>

namespace edwards {

/// The one-sigma error of `ratio` (= sum A / sum B) from the cluster sums A_u and B_u (equal lengths,
/// U >= 2). NaN for fewer than 2 clusters, unequal lengths, a zero or non-finite sum of B, or a
/// non-finite ratio.
double cluster_ratio_error(std::span<const double> A, std::span<const double> B, double ratio);

}  // namespace edwards
