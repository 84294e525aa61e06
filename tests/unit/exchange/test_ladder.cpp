// The T_aux ladder: geometric rows, refusals, and the harmonic swap acceptance against a direct Monte Carlo.
#include <catch2/catch.hpp>
#include <cmath>

#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/exchange/ExchangeLadder.hpp"

using namespace edwards;

TEST_CASE("geometric_ladder: rows from bottom to top, rungs numbered column by column") {
    const ExchangeLadder l = geometric_ladder({1e-3, 2e-3}, 1e-4, 1.0, 5);
    REQUIRE(l.rows() == 5);
    REQUIRE(l.columns() == 2);
    CHECK(l.ratio.front() == Approx(1e-4).epsilon(1e-14));
    CHECK(l.ratio.back() == Approx(1.0).epsilon(1e-14));
    for (std::size_t k = 1; k < 5; ++k) CHECK(l.ratio[k] / l.ratio[k - 1] == Approx(10.0).epsilon(1e-12));
    CHECK(l.rung(1, 2) == 7);
    CHECK(l.column_of(7) == 1);
    CHECK(l.row_of(7) == 2);
    CHECK(l.point(7).T_star == 2e-3);
    CHECK(l.point(7).T_aux == Approx(2e-3 * 1e-2).epsilon(1e-12));
    CHECK_THROWS_AS(geometric_ladder({2e-3, 1e-3}, 1e-4, 1.0, 5), InputError);
    CHECK_THROWS_AS(geometric_ladder({1e-3}, 1.0, 1e-4, 5), InputError);
    CHECK_THROWS_AS(geometric_ladder({}, 1e-4, 1.0, 5), InputError);
}

TEST_CASE("harmonic_swap_acceptance agrees with a Monte Carlo of Gamma-distributed E_jammed") {
    // E_jammed / T_aux of n harmonic modes is Gamma(n/2, 1): the sum of n squared normals over 2.
    Random rng(3);
    const std::size_t modes = 15;
    for (double q : {1.2, 1.5, 2.0}) {
        const double T1 = 1.0, T2 = q;  // rung 1 colder
        double acc = 0;
        const int draws = 200000;
        for (int i = 0; i < draws; ++i) {
            double x1 = 0, x2 = 0;
            for (std::size_t k = 0; k < modes; ++k) {
                const double a = rng.normal(), b = rng.normal();
                x1 += 0.5 * a * a * T1;
                x2 += 0.5 * b * b * T2;
            }
            acc += std::min(1.0, std::exp((1 / T1 - 1 / T2) * (x1 - x2)));
        }
        acc /= draws;
        // The Gaussian limit of the exponent is accurate to a few per cent of the acceptance at 15 modes
        // (its skewness ~ 1/sqrt(modes): 0.1%, 0.7% and 2.8% here); the Monte Carlo error is < 1e-3.
        CHECK(harmonic_swap_acceptance(q, modes) == Approx(acc).epsilon(0.06));
    }
    const std::size_t rows = rows_for_acceptance(1e-5, 1.0, 0.4, modes);
    const double q = std::pow(1e5, 1.0 / double(rows - 1));
    CHECK(harmonic_swap_acceptance(q, modes) >= 0.4);
    CHECK(harmonic_swap_acceptance(std::pow(1e5, 1.0 / double(rows - 2)), modes) < 0.4);
    CHECK_THROWS_AS(rows_for_acceptance(1e-5, 1.0, 1.5, modes), InputError);
}

TEST_CASE("harmonic_swap_acceptance: in [0, 1], falling with q to its limit at q = 1e6; wide ladders get more rows") {
    // Its closed form multiplies a factor that overflows by one that underflows for q >~ 10: the product
    // was inf there, so rows_for_acceptance(1e-6, 1) returned 6 rows (q = 15.8, no swap accepted).
    for (std::size_t modes : {3, 15, 60}) {
        double last = 1.0;
        for (double q = 1.01; q < 1e6; q *= 1.1) {
            const double a = harmonic_swap_acceptance(q, modes);
            INFO("q " << q << " modes " << modes);
            REQUIRE(std::isfinite(a));
            REQUIRE(a >= 0.0);
            REQUIRE(a <= last * (1 + 1e-12));
            last = a;
        }
        // For q -> infinity the Gaussian exponent's mean/sd tends to -sqrt(modes/2) and the second term to
        // 0, so the closed form tends to Phi(-sqrt(modes/2)) (the Gaussian limit's floor; the Gamma result
        // falls to 0): 0.110, 0.0031 and 2e-8 at 3, 15 and 60 modes.
        CHECK(last == Approx(0.5 * std::erfc(std::sqrt(double(modes)) / 2)).epsilon(1e-3));
    }
    const std::size_t modes = 15;
    const std::size_t five = rows_for_acceptance(1e-5, 1.0, 0.4, modes), six = rows_for_acceptance(1e-6, 1.0, 0.4, modes);
    CHECK(six > five);
    CHECK(harmonic_swap_acceptance(std::pow(1e6, 1.0 / double(six - 1)), modes) >= 0.4);
    CHECK(harmonic_swap_acceptance(std::pow(1e6, 1.0 / double(six - 2)), modes) < 0.4);
    // Below the floor (N = 2: 3 modes, 0.110) any two rows would "reach" the target: refused.
    CHECK_THROWS_WITH(rows_for_acceptance(1e-5, 1.0, 0.1, 3), Catch::Contains("floor"));
    CHECK(rows_for_acceptance(1e-5, 1.0, 0.2, 3) > 2);
}
