// The delta-method error of a ratio of sums over independent clusters of samples.
#include "edwards/analysis/ClusterRatio.hpp"

namespace edwards {

double cluster_ratio_error(std::span<const double> A, std::span<const double> B, double ratio) {
    const std::size_t U = A.size();
    if (U < 2 || B.size() != U || !std::isfinite(ratio)) return NAN;
    double sum_b = 0, ss = 0;
    for (std::size_t u = 0; u < U; ++u) {
        const double d = A[u] - ratio * B[u];
        ss += d * d;
        sum_b += B[u];
    }
    if (!(sum_b != 0) || !std::isfinite(sum_b) || !std::isfinite(ss)) return NAN;
    return std::sqrt(double(U) / double(U - 1) * ss) / std::abs(sum_b);
}

}  // namespace edwards
