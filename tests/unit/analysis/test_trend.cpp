// Weighted trends: exact lines recovered, the slope's error against its closed form and against the
// spread of noisy fits (coverage), the log trend of an exponential, skipped points and degenerate input.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "edwards/analysis/Trend.hpp"

using namespace edwards;

TEST_CASE("weighted_trend recovers an exact line; its slope error is the closed form sigma / sqrt(Sxx)") {
    const std::vector<double> x{0.59, 0.61, 0.63, 0.65}, y{1.0 + 3 * 0.59, 1.0 + 3 * 0.61, 1.0 + 3 * 0.63, 1.0 + 3 * 0.65};
    const std::vector<double> err(4, 0.01);
    const Trend t = weighted_trend(x, y, err);
    CHECK(t.slope == Approx(3.0).epsilon(1e-12));
    CHECK(t.intercept == Approx(1.0).epsilon(1e-12));
    CHECK(t.chi2 == Approx(0.0).margin(1e-18));
    CHECK(t.dof == 2);
    double xm = 0, sxx = 0;
    for (double v : x) xm += v / 4;
    for (double v : x) sxx += (v - xm) * (v - xm);
    CHECK(t.slope_err == Approx(0.01 / std::sqrt(sxx)).epsilon(1e-10));
    CHECK(t.sign() == 1);
}

TEST_CASE("weighted_trend: 95% of noisy fits cover the true slope at 1.96 of their error, and a flat series has no sign") {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> g(0.0, 1.0);
    const std::vector<double> x{0.0, 1.0, 2.0, 3.0, 4.0};
    const std::vector<double> err{0.5, 1.0, 0.3, 2.0, 0.7};  // unequal: the weights matter
    const int trials = 4000;
    int covered = 0, signed_flat = 0, signed_flat_scaled = 0;
    for (int k = 0; k < trials; ++k) {
        std::vector<double> y(5), flat(5);
        for (int i = 0; i < 5; ++i) {
            y[i] = 2.0 - 0.8 * x[i] + err[i] * g(rng);
            flat[i] = 5.0 + err[i] * g(rng);
        }
        const Trend t = weighted_trend(x, y, err);
        covered += std::abs(t.slope + 0.8) <= 1.96 * t.slope_err;
        const Trend f = weighted_trend(x, flat, err);
        signed_flat += std::abs(f.z) > 2;
        signed_flat_scaled += f.sign() != 0;
    }
    // Binomial SD at p = 0.95 over 4000 trials: 0.0034; +- 4 SD.
    CHECK(covered / double(trials) == Approx(0.95).margin(0.014));
    // |z| > 2 for a Gaussian: 4.55%, SD 0.0033.
    CHECK(signed_flat / double(trials) == Approx(0.0455).margin(0.014));
    // The Birge-scaled test (sign()) is more cautious, never less: 2.8% measured here.
    CHECK(signed_flat_scaled <= signed_flat);
    CHECK(signed_flat_scaled > 0);
}

TEST_CASE("weighted_trend: a line that does not fit widens its slope's error by the Birge ratio") {
    // A zigzag about a weak rise: the formal z is large, the scaled one is not.
    const std::vector<double> x{0, 1, 2, 3, 4, 5}, y{0.0, 1.0, 0.2, 1.2, 0.4, 1.4}, err(6, 0.01);
    const Trend t = weighted_trend(x, y, err);
    CHECK(t.chi2 / t.dof > 100);
    CHECK(t.slope_err_scaled == Approx(t.slope_err * std::sqrt(t.chi2 / t.dof)));
    CHECK(t.z > 2);
    CHECK(t.z_scaled < 2);
    CHECK(t.sign() == 0);
    // A line that fits (chi2 / dof <= 1) keeps its formal error.
    const std::vector<double> good{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
    const Trend g = weighted_trend(x, good, err);
    CHECK(g.slope_err_scaled == g.slope_err);
    CHECK(g.sign() == 1);
}

TEST_CASE("log_trend fits ln y: an exponential's rate, errors err / y") {
    const std::vector<double> x{0.60, 0.61, 0.63}, y{std::exp(10 * 0.60), std::exp(10 * 0.61), std::exp(10 * 0.63)};
    std::vector<double> err;
    for (double v : y) err.push_back(0.05 * v);  // 5% each
    const Trend t = log_trend(x, y, err);
    CHECK(t.slope == Approx(10.0).epsilon(1e-10));
    CHECK(t.slope_err == Approx(weighted_trend(x, std::vector<double>{6.0, 6.1, 6.3}, std::vector<double>(3, 0.05)).slope_err)
                             .epsilon(1e-12));
    CHECK(t.dof == 1);
    CHECK(std::isfinite(t.p_value));
}

TEST_CASE("weighted_trend skips bad points and is NaN below two distinct x") {
    const std::vector<double> x{1, 2, 3, NAN}, y{1, 2, 3, 4}, err{0.1, -1, 0.1, 0.1};
    const Trend t = weighted_trend(x, y, err);  // (1, 1) and (3, 3) are left
    CHECK(t.slope == Approx(1.0));
    CHECK(t.dof == 0);
    CHECK(std::isnan(t.p_value));
    CHECK(std::isnan(weighted_trend(std::vector<double>{2, 2}, std::vector<double>{1, 3},
                                    std::vector<double>{0.1, 0.1}).slope));
    CHECK(std::isnan(log_trend(std::vector<double>{1, 2}, std::vector<double>{-1, 3}, std::vector<double>{0.1, 0.1}).slope));
    CHECK(weighted_trend(std::vector<double>{1}, std::vector<double>{1}, std::vector<double>{1}).sign() == 0);
}
