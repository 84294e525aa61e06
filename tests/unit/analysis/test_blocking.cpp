// Flyvbjerg-Petersen blocking: the standard error and correlation time of AR(1) series are recovered.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"
#include "support/Ar1Series.hpp"

using edwards::test::ar1;
using edwards::test::ar1_var_mean;

TEST_CASE("blocking recovers the standard error of the mean of an AR(1) series") {
    // a = 0.9: tau_int = (1 + a) / (2 (1 - a)) = 9.5 samples, exponential time -1/ln a = 9.49.
    const double a = 0.9;
    const std::size_t n = 1 << 16;
    const double true_se = std::sqrt(ar1_var_mean(n, a));
    const int seeds = 20;
    double mean_ratio = 0, mean_tau = 0;
    std::vector<double> means;
    for (int s = 0; s < seeds; ++s) {
        const auto x = ar1(n, a, 100 + s, 5.0);
        const edwards::BlockingResult r = edwards::blocking_analysis(x);
        INFO("seed " << s << ": SE " << r.standard_error << " (true " << true_se << "), block "
                     << r.block_size);
        CHECK(r.converged);
        // One estimate: its own error is ~6% at 128 blocks; 4 of them as the bound.
        CHECK(std::abs(r.standard_error / true_se - 1) < 4 * r.standard_error_error / r.standard_error);
        // The naive error (level 0) is too small by sqrt(2 tau_int) = 4.4.
        CHECK(r.levels.front().standard_error < 0.3 * true_se);
        mean_ratio += r.standard_error / true_se / seeds;
        mean_tau += r.tau_int / seeds;
        means.push_back(r.mean);
    }
    // Averages over 20 seeds: statistical error ~1.4% (ratio), bias of the finite block <= 2%.
    CHECK(mean_ratio == Approx(1.0).margin(0.05));
    CHECK(mean_tau == Approx(9.5).epsilon(0.10));
    // The means scatter by the true standard error (spread of 20 values: +-16% at one sigma).
    double m = 0, s2 = 0;
    for (double v : means) m += v / seeds;
    for (double v : means) s2 += (v - m) * (v - m) / (seeds - 1);
    CHECK(std::sqrt(s2) == Approx(true_se).epsilon(0.45));
    CHECK(m == Approx(5.0).margin(4 * true_se / std::sqrt(seeds)));
}

TEST_CASE("blocking of white noise keeps the naive error and tau_int = 1/2") {
    edwards::Random rng(7);
    std::vector<double> x(50000);
    for (auto& v : x) v = 2.0 * rng.normal();
    const auto r = edwards::blocking_analysis(x);
    CHECK(r.standard_error == Approx(2.0 / std::sqrt(50000.0)).epsilon(0.12));
    CHECK(r.tau_int == Approx(0.5).margin(0.12));
    CHECK(r.n_effective == Approx(50000).epsilon(0.25));
    CHECK(r.converged);
    CHECK(std::sqrt(r.variance) == Approx(2.0).epsilon(0.02));
}

TEST_CASE("blocking flags a series shorter than its correlation time") {
    const auto x = ar1(2000, 0.999, 3);  // tau_int ~ 1000 samples
    const auto r = edwards::blocking_analysis(x);
    CHECK_FALSE(r.converged);
    CHECK(r.levels[r.level].n_blocks >= 4);
}

TEST_CASE("blocking refuses short and non-finite series") {
    std::vector<double> x(7, 1.0);
    CHECK_THROWS_AS(edwards::blocking_analysis(x), edwards::InputError);
    x.resize(100, 1.0);
    x[40] = NAN;
    CHECK_THROWS_WITH(edwards::blocking_analysis(x), Catch::Contains("sample 40"));
}

TEST_CASE("blocking to_json names the unit and the plateau") {
    const auto r = edwards::blocking_analysis(ar1(4096, 0.5, 1));
    const auto j = edwards::to_json(r, "J", 0.1, "s");
    CHECK(j["unit"] == "J");
    CHECK(j["block_size"].get<std::size_t>() == r.block_size);
    CHECK(j["tau_int_time"].get<double>() == Approx(r.tau_int * 0.1));
    CHECK(j["tau_int_time_unit"] == "s");
}
