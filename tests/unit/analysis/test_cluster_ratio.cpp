// The delta-method error of a ratio of sums over independent clusters, against hand-computed values.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "edwards/analysis/ClusterRatio.hpp"

using edwards::cluster_ratio_error;

TEST_CASE("cluster_ratio_error: the delta method over clusters, by hand") {
    // Clusters (A, B) = (1, 1), (4, 2), (3, 1): R = 8 / 4 = 2, residuals A - R B = -1, 0, 1,
    // error^2 = 3/2 * 2 / 16 = 3/16.
    const std::vector<double> A = {1, 4, 3}, B = {1, 2, 1};
    CHECK(cluster_ratio_error(A, B, 2.0) == Approx(std::sqrt(3.0 / 16.0)).epsilon(1e-14));
    // A constant ratio in every cluster has no error, whatever the cluster sizes.
    const std::vector<double> A2 = {2, 6, 1}, B2 = {1, 3, 0.5};
    CHECK(cluster_ratio_error(A2, B2, 2.0) == Approx(0.0).margin(1e-15));
    // Fewer than two clusters, unequal lengths, no weight: NaN.
    CHECK(std::isnan(cluster_ratio_error(std::vector<double>{1}, std::vector<double>{1}, 1.0)));
    CHECK(std::isnan(cluster_ratio_error(A, std::vector<double>{1, 2}, 2.0)));
    CHECK(std::isnan(cluster_ratio_error(A, std::vector<double>{0, 0, 0}, 2.0)));
}
