// The |det' H|-weighted mean of end states: hand values, the overflow-free weights, the Kish count.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/sampler/FlatCorrection.hpp"

using namespace edwards;

TEST_CASE("flat_corrected_mean: weights |det' H|, delta-method error and Kish count by hand") {
    // E = 1, 2, 3 with |det' H| = 1, 2, 1: mean (1 + 4 + 3) / 4 = 2; Kish 16 / 6; error sqrt(1 + 0 + 1) / 4.
    const WeightedMean w = flat_corrected_mean({1.0, 2.0, 3.0}, {0.0, std::log(2.0), 0.0});
    CHECK(w.mean == Approx(2.0).epsilon(1e-14));
    CHECK(w.effective == Approx(16.0 / 6.0).epsilon(1e-14));
    CHECK(w.error == Approx(std::sqrt(2.0) / 4).epsilon(1e-14));
    // E = 1, 2 with |det' H| = 1, 3: mean (1 + 6) / 4 = 1.75, Kish 1.6 < 2: no error.
    const WeightedMean two = flat_corrected_mean({1.0, 2.0}, {0.0, std::log(3.0)});
    CHECK(two.mean == Approx(1.75).epsilon(1e-14));
    CHECK(std::isnan(two.error));
    // ln |det' H| of hundreds (200 grains: 600 modes) must not overflow: only differences matter.
    const WeightedMean big = flat_corrected_mean({1.0, 2.0}, {-800.0, -800.0 + std::log(3.0)});
    CHECK(big.mean == Approx(1.75).epsilon(1e-12));
    CHECK(std::isnan(flat_corrected_mean({1.0}, {5.0}).error));
    CHECK(std::isnan(flat_corrected_mean({1.0, 2.0}, {0.0, 50.0}).error));  // one state carries it
    CHECK(std::isnan(flat_corrected_mean({}, {}).mean));
}
