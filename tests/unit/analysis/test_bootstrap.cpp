// Bootstrap over units: the standard error of a mean, reproducibility, vector statistics, bad replicates.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

using edwards::Resample;

namespace {
std::vector<double> sample(std::size_t n, std::uint64_t seed) {
    edwards::Random rng(seed);
    std::vector<double> x(n);
    for (auto& v : x) v = 3.0 + rng.normal();
    return x;
}
double mean_of(const std::vector<double>& x, const Resample& r) {
    double s = 0;
    for (std::size_t i : r.indices) s += x[i];
    return s / static_cast<double>(r.indices.size());
}
}  // namespace

TEST_CASE("bootstrap error of a mean equals s / sqrt(n)") {
    const std::size_t n = 20;
    const auto x = sample(n, 11);
    double m = 0, s2 = 0;
    for (double v : x) m += v / n;
    for (double v : x) s2 += (v - m) * (v - m) / (n - 1);
    edwards::BootstrapOptions o;
    o.n_replicates = 4000;
    const auto r = edwards::bootstrap(
        n, [&](const Resample& rs) { return mean_of(x, rs); }, o);
    CHECK(r.estimate == Approx(m));
    // Monte Carlo error of a bootstrap standard error: 1/sqrt(2 B) = 1.1%; 4 of them.
    CHECK(r.error == Approx(std::sqrt(s2 / n)).epsilon(0.045));
    CHECK(r.n_valid == o.n_replicates);
    CHECK(r.ci_low < m);
    CHECK(r.ci_high > m);
    CHECK((r.ci_high - r.ci_low) / (2 * 1.96) == Approx(r.error).epsilon(0.1));
    o.small_sample_correction = false;
    const auto plain = edwards::bootstrap(
        n, [&](const Resample& rs) { return mean_of(x, rs); }, o);
    CHECK(plain.error == Approx(r.error * std::sqrt((n - 1.0) / n)));
}

TEST_CASE("bootstrap is reproducible for a seed and resamples are consistent") {
    const auto x = sample(15, 2);
    auto stat = [&](const Resample& rs) {
        std::size_t total = 0;
        for (std::size_t c : rs.counts) total += c;
        REQUIRE(total == rs.indices.size());
        std::vector<std::size_t> counts(rs.counts.size(), 0);
        for (std::size_t i : rs.indices) ++counts[i];
        REQUIRE(counts == rs.counts);
        return mean_of(x, rs);
    };
    edwards::BootstrapOptions o;
    o.n_replicates = 200;
    const auto a = edwards::bootstrap(15, stat, o);
    const auto b = edwards::bootstrap(15, stat, o);
    CHECK(a.replicates == b.replicates);  // bitwise on purpose
    o.seed += 1;
    const auto c = edwards::bootstrap(15, stat, o);
    CHECK(c.replicates != a.replicates);
}

TEST_CASE("bootstrap_vector matches the scalar bootstrap component by component") {
    const auto x = sample(12, 5);
    auto vec = [&](const Resample& rs) {
        const double m = mean_of(x, rs);
        return std::vector<double>{m, m * m};
    };
    const auto v = edwards::bootstrap_vector(12, vec);
    const auto s0 = edwards::bootstrap(12, [&](const Resample& rs) { return vec(rs)[0]; });
    const auto s1 = edwards::bootstrap(12, [&](const Resample& rs) { return vec(rs)[1]; });
    CHECK(v.estimate[0] == s0.estimate);
    CHECK(v.error[0] == s0.error);
    CHECK(v.error[1] == s1.error);
    CHECK(v.replicates.size() == edwards::BootstrapOptions{}.n_replicates);
}

TEST_CASE("summarize_replicates leaves non-finite replicates out") {
    edwards::BootstrapOptions o;
    std::vector<double> reps = {1, 2, 3, NAN, 4, 5};
    auto r = edwards::summarize_replicates(3.0, reps, 10, o);
    CHECK(r.n_valid == 5);
    CHECK(std::isfinite(r.error));
    reps = {1, NAN, NAN, INFINITY, 2};
    r = edwards::summarize_replicates(3.0, reps, 10, o);
    CHECK(std::isnan(r.error));  // fewer than half finite
    CHECK_THROWS_AS(edwards::Resampler(0, 1), edwards::InputError);
}

TEST_CASE("t_quantile_95 is Student's t for n - 1 degrees of freedom") {
    CHECK(edwards::t_quantile_95(20) == Approx(2.093).epsilon(1e-3));
    CHECK(edwards::t_quantile_95(2) == Approx(12.706).epsilon(1e-3));
    CHECK(edwards::t_quantile_95(100000) == Approx(1.96).epsilon(1e-3));
    CHECK(std::isnan(edwards::t_quantile_95(1)));
}
