// MBAR bootstraps: block errors of an AR(1) mean, the block and cluster resamplers, determinism for a seed.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "edwards/analysis/MbarBootstrap.hpp"
#include "edwards/core/Error.hpp"
#include "HarmonicStates.hpp"
#include "support/Ar1Series.hpp"

using edwards::Mbar;
using edwards::test::ar1;
using edwards::test::Harmonic;

TEST_CASE("MBAR block bootstrap reproduces the standard error of an AR(1) mean") {
    // rho = 0.9: tau_int = (1 + rho) / (2 (1 - rho)) = 9.5 samples; var(mean) = (1 + rho)/(1 - rho) / N.
    const double rho = 0.9;
    const std::size_t N = 50000;
    const auto x = ar1(N, rho, 13);
    Eigen::MatrixXd u(1, N);
    for (std::size_t i = 0; i < N; ++i) u(0, static_cast<Eigen::Index>(i)) = 0.5 * x[i] * x[i];
    const Mbar mbar(u, {N});
    const std::vector<double> u0(u.data(), u.data() + N);
    const std::vector<edwards::MbarExpectation> targets{{u0, x, {}}};
    const double analytic = std::sqrt((1 + rho) / (1 - rho) / static_cast<double>(N));

    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 400;
    o.block_lengths = {190};  // 20 tau_int
    const auto blocked = edwards::bootstrap_expectations(mbar, targets, o);
    // Expected: bias of a block variance -2 rho / ((1 - rho^2) L) = -5% (-2.5% on the error); spread
    // of the error sqrt(2 L / (3 N)) / 2 = 2.5% from the data and 1/sqrt(2 * 400) = 3.5% from the
    // replicates: 4 sigma of the combination plus the bias is 20%.
    CHECK(blocked.error[0] == Approx(analytic).epsilon(0.2));
    CHECK(std::abs(blocked.estimate[0]) < 4 * analytic);

    o.block_lengths = {1};
    o.bootstrap.n_replicates = 100;
    const auto naive = edwards::bootstrap_expectations(mbar, targets, o);
    // Independent resampling sees only var/N: sqrt((1 - rho)/(1 + rho)) = 0.23 of the true error.
    CHECK(naive.error[0] < 0.4 * analytic);
    // ... and that it does see: sqrt(1 / N), to the replicates' 1/sqrt(200) = 7% (4 of them: 28%;
    // the data's own variance estimate is good to 2%).
    CHECK(naive.error[0] == Approx(std::sqrt(1.0 / N)).epsilon(0.3));
}

TEST_CASE("MBAR block resampler keeps N_k, wraps blocks, and the bootstrap is deterministic for a seed") {
    const std::vector<std::size_t> n{10, 0, 7};
    const std::vector<std::size_t> lengths{4, 1, 7};
    edwards::MbarBlockResampler resampler(n, lengths, 42);
    CHECK(resampler.n_blocks() == 3 + 1);
    for (int b = 0; b < 50; ++b) {
        const auto& c = resampler.next();
        REQUIRE(c.size() == 17);
        CHECK(std::accumulate(c.begin(), c.begin() + 10, std::size_t{0}) == 10);
        // One circular block as long as the series: every sample of state 2 exactly once.
        for (std::size_t i = 10; i < 17; ++i) CHECK(c[i] == 1);
    }
    const std::vector<std::size_t> bad{1, 2};
    CHECK_THROWS_AS(edwards::MbarBlockResampler(n, bad, 1), edwards::InputError);

    const Harmonic h({1.0, 2.0}, {300, 300}, 8);
    const Mbar mbar(h.matrix(), {300, 300});
    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 20;
    o.block_lengths = {10, 5};
    const auto stat = [](const Mbar& m) { return m.free_energies(); };
    const auto a = edwards::mbar_bootstrap(mbar, stat, o);
    const auto b = edwards::mbar_bootstrap(mbar, stat, o);
    CHECK(a.replicates == b.replicates);
    CHECK(a.n_units == 30 + 60);
    o.bootstrap.seed += 1;
    const auto c = edwards::mbar_bootstrap(mbar, stat, o);
    CHECK(c.replicates != a.replicates);
}

TEST_CASE("MBAR cluster resampler: a cluster's samples share its count in every state, U draws per replicate") {
    // 3 clusters over two states of 4 samples each: cluster 0 in both states, 1 and 2 in one each.
    const std::vector<std::size_t> cluster{0, 0, 1, 1, 2, 0, 2, 0};
    edwards::MbarClusterResampler resampler(cluster, 42);
    CHECK(resampler.n_clusters() == 3);
    bool varied = false;
    for (int b = 0; b < 50; ++b) {
        const auto& c = resampler.next();
        REQUIRE(c.size() == 8);
        CHECK(c[0] == c[1]);
        CHECK(c[0] == c[5]);
        CHECK(c[0] == c[7]);
        CHECK(c[2] == c[3]);
        CHECK(c[4] == c[6]);
        CHECK(c[0] + c[2] + c[4] == 3);  // three clusters drawn
        varied = varied || c[0] != 1;
    }
    CHECK(varied);
    CHECK_THROWS_AS(edwards::MbarClusterResampler({}, 1), edwards::InputError);
    CHECK_THROWS_AS(edwards::MbarClusterResampler({0, 0, 0}, 1), edwards::InputError);     // one cluster
    CHECK_THROWS_WITH(edwards::MbarClusterResampler({0, 2, 2}, 1), Catch::Contains("cluster 1"));

    // Through mbar_bootstrap: deterministic for a seed, one unit per cluster, a wrong length refused.
    const Harmonic h({1.0, 2.0}, {300, 300}, 8);
    const Mbar mbar(h.matrix(), {300, 300});
    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 20;
    for (std::size_t n = 0; n < 600; ++n) o.clusters.push_back(n % 30);
    const auto stat = [](const Mbar& m) { return m.free_energies(); };
    const auto a = edwards::mbar_bootstrap(mbar, stat, o);
    const auto b = edwards::mbar_bootstrap(mbar, stat, o);
    CHECK(a.replicates == b.replicates);
    CHECK(a.n_units == 30);
    CHECK(std::isfinite(a.error[1]));
    o.clusters.pop_back();
    CHECK_THROWS_AS(edwards::mbar_bootstrap(mbar, stat, o), edwards::InputError);
}
