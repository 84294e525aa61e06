// X_E as a bracketed root: Brent on ln X against closed forms, the error budget, and out-of-range targets.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/match/CompactivityEstimate.hpp"

using namespace edwards;

namespace {
// Two levels 0 and D with equal weight: <E>(X) = D / (1 + e^{D/X}), increasing from 0 to D/2;
// its inverse is X = D / ln(D / E - 1).
const double D = 2.0e-3;
double two_level(double X) { return D / (1.0 + std::exp(D / X)); }
}  // namespace

TEST_CASE("bracketed_root inverts the two-level canonical average to round-off") {
    for (double E : {1e-6, 1e-4, 5e-4, 9.9e-4}) {
        const double exact = D / std::log(D / E - 1.0);
        const double X = bracketed_root(two_level, E, 1e-6, 1.0);
        CHECK(X == Approx(exact).epsilon(1e-10));  // Brent stops at 1e-12 in ln X
    }
}

TEST_CASE("bracketed_root gives NaN for a target outside the curve's range") {
    CHECK(std::isnan(bracketed_root(two_level, 1.1e-3, 1e-6, 1.0)));  // above D/2: never reached
    CHECK(std::isnan(bracketed_root(two_level, 0.0 - 1e-9, 1e-6, 1.0)));
    CHECK(std::isnan(bracketed_root(two_level, 5e-4, 1.0, 2.0)));     // root 1.82e-3 outside [1, 2]
}

TEST_CASE("finish_estimate: slope, error budget and outcome") {
    CompactivityEstimate e;
    e.E_target = 5e-4;
    e.E_target_err = 1e-6;
    e.X_min = 1e-6;
    e.X_max = 1.0;
    const double X = bracketed_root(two_level, e.E_target, e.X_min, e.X_max);
    finish_estimate(e, two_level, X, 3e-6);
    REQUIRE(e.found());
    // d<E>/dX = (D/X)^2 e^{D/X} / (1 + e^{D/X})^2; the central difference at +-0.1% is within 1e-6.
    const double u = D / X, slope = u * u * std::exp(u) / std::pow(1 + std::exp(u), 2);
    CHECK(e.slope == Approx(slope).epsilon(1e-5));
    CHECK(e.X_err_target == Approx(1e-6 / slope).epsilon(1e-5));
    CHECK(e.X_err == Approx(std::hypot(3e-6, 1e-6 / slope)).epsilon(1e-5));

    CompactivityEstimate above = e;
    above.E_target = 2e-3;
    finish_estimate(above, two_level, NAN, NAN);
    CHECK_FALSE(above.found());
    CHECK(above.outcome.find("above the range") != std::string::npos);
    CHECK(std::isnan(above.X_err));
}
