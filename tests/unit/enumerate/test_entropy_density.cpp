// S(E) per particle on fixed bins, and the alignment of two S(E) up to a constant.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/enumerate/EntropyDensity.hpp"

using namespace edwards;

TEST_CASE("binned_entropy: Sigma, S = ln(Sigma / de) and s = S / N on given edges") {
    // Five states of N = 4 at E = 1, 1.5, 2, 3, 4 with weights 1, 0.5, 1, 1, 2 on edges 1, 2, 3, 4.
    const BinnedEntropy b = binned_entropy({1.0, 1.5, 2.0, 3.0, 4.0}, {1.0, 0.5, 1.0, 1.0, 2.0}, {1.0, 2.0, 3.0, 4.0}, 4);
    REQUIRE(b.S.size() == 3);
    CHECK(b.sigma[0] == Approx(1.5));  // [1, 2): E = 1, 1.5
    CHECK(b.sigma[1] == Approx(1.0));  // [2, 3): E = 2
    CHECK(b.sigma[2] == Approx(3.0));  // [3, 4]: E = 3, and 4 on the closed last edge
    CHECK(b.states[2] == 2);
    // de = 1 / 4 in e = E / N: S = ln(4 Sigma).
    CHECK(b.S[0] == Approx(std::log(6.0)));
    CHECK(b.s[2] == Approx(std::log(12.0) / 4));
    CHECK(b.e_center[1] == Approx(2.5 / 4));
}

TEST_CASE("align_entropy: a constant shift is recovered exactly, empty bins are skipped") {
    const std::vector<double> edges{0.0, 1.0, 2.0, 3.0};
    const BinnedEntropy a = binned_entropy({0.5, 1.5, 1.6}, {1.0, 1.0, 1.0}, edges, 2);
    // b = 7 x a's weights (S shifted by ln 7) plus a state in the bin a lacks.
    const BinnedEntropy b = binned_entropy({0.5, 1.5, 1.6, 2.5}, {7.0, 7.0, 7.0, 1.0}, edges, 2);
    const EntropyAlignment al = align_entropy(a, b);
    CHECK(al.bins == 2);
    CHECK(al.offset == Approx(std::log(7.0)).epsilon(1e-12));
    CHECK(al.rms == Approx(0).margin(1e-12));
    CHECK(std::isnan(al.residual[2]));
}
