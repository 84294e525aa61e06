// MBAR: exact harmonic free energies, unsampled targets, K = 1, invariances, extreme scales, bad input.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "edwards/analysis/MbarBootstrap.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"
#include "HarmonicStates.hpp"

using edwards::Mbar;
using edwards::test::Harmonic;

TEST_CASE("MBAR free energies of harmonic states agree with (1/2) ln(k_k / k_0)") {
    const std::vector<double> springs{1.0, 2.0, 4.0, 8.0};
    const std::vector<std::size_t> n{500, 300, 700, 400};  // unequal: the ln N_k in ld_n matter
    const Harmonic h(springs, n, 7);
    const Mbar mbar(h.matrix(), n);
    REQUIRE(mbar.free_energies()[0] == 0.0);
    REQUIRE(mbar.iterations() < 20);  // 3 self-consistent steps, then a few Newton steps

    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 400;
    const auto boot = edwards::mbar_bootstrap(
        mbar, [](const Mbar& m) { return m.free_energies(); }, o);
    for (std::size_t k = 1; k < springs.size(); ++k) {
        // 4 sigma: a chance failure of any of the three is below 2e-4.
        CHECK(std::abs(mbar.free_energies()[k] - h.exact_f(k)) < 4 * boot.error[k]);
        CHECK(boot.estimate[k] == mbar.free_energies()[k]);
    }

    // The bootstrap error against the spread over 100 independent data sets: that spread is
    // uncertain by 1/sqrt(2 * 99) = 7%, the bootstrap error by 1/sqrt(2 * 400) = 3.5% (plus a few
    // per cent from the data): 4 sigma of the combination is 35%.
    std::vector<double> sum(4, 0.0), sum2(4, 0.0);
    const int seeds = 100;
    for (int s = 0; s < seeds; ++s) {
        const Harmonic hs(springs, n, 1000 + s);
        const Mbar m(hs.matrix(), n);
        for (std::size_t k = 1; k < 4; ++k) {
            const double d = m.free_energies()[k] - hs.exact_f(k);
            sum[k] += d;
            sum2[k] += d * d;
        }
    }
    for (std::size_t k = 1; k < 4; ++k) {
        const double spread = std::sqrt((sum2[k] - sum[k] * sum[k] / seeds) / (seeds - 1));
        CHECK(boot.error[k] == Approx(spread).epsilon(0.35));
        // The 100 estimates are unbiased: their mean within 4 standard errors of the exact value.
        CHECK(std::abs(sum[k] / seeds) < 4 * spread / std::sqrt(seeds));
    }

    // The self-consistent iteration alone reaches the same minimum (its error is ~ the last step
    // over the contraction gap, 1e-10 / (1 - rate); 1e-8 allows a rate up to 0.99).
    edwards::MbarOptions sc;
    sc.newton = false;
    const Mbar plain(h.matrix(), n, sc);
    CHECK(plain.iterations() > mbar.iterations());
    for (std::size_t k = 0; k < 4; ++k)
        CHECK(plain.free_energies()[k] == Approx(mbar.free_energies()[k]).margin(1e-8));

    // Reweighting to a sampled state reproduces its f; the overlap matrix is row-stochastic and
    // neighbours (spring ratio 2) overlap strongly.
    const auto own = mbar.reweight_state(2);
    CHECK(own.free_energy == Approx(mbar.free_energies()[2]).margin(1e-9));
    const Eigen::MatrixXd overlap = mbar.overlap_matrix();
    for (Eigen::Index i = 0; i < 4; ++i) CHECK(overlap.row(i).sum() == Approx(1.0).margin(1e-9));
    CHECK(overlap(0, 1) > 0.1);
    CHECK(overlap(0, 3) < overlap(0, 1));
}

TEST_CASE("MBAR reaches an unsampled intermediate state: <x^2> = 1 / k_t") {
    const std::vector<double> springs{1.0, 2.0, 4.0};
    const std::vector<std::size_t> n{2000, 0, 2000};
    const Harmonic h(springs, n, 21);
    const Mbar mbar(h.matrix(), n);
    const auto x2 = h.x2();
    const auto u_t = h.target(2.0);

    const auto r = mbar.reweight(u_t);
    CHECK(r.free_energy == Approx(mbar.free_energies()[1]).margin(1e-12));
    // k_t = 2 lies between the sampled 1 and 4: almost every one of the 4000 samples counts (3897).
    CHECK(r.effective_samples > 2000);
    CHECK(r.effective_samples < 4000);
    double total = 0;
    for (double lw : r.log_weights) total += std::exp(lw);
    CHECK(total == Approx(1.0).margin(1e-12));

    const std::vector<edwards::MbarExpectation> targets{{u_t, x2, {}}};
    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 200;
    const auto boot = edwards::bootstrap_expectations(mbar, targets, o);
    CHECK(boot.estimate[0] == Approx(r.expectation(x2)).epsilon(1e-13));
    // 4 sigma (sigma from the bootstrap, itself good to 1/sqrt(400) = 5%).
    CHECK(std::abs(boot.estimate[0] - 0.5) < 4 * boot.error[0]);
    // Roughly the error of a mean of x^2 (variance 2 / k_t^2 = 0.5) over the Kish count: only a
    // guide (it ignores the error of the f), hence 50%; a bootstrap that resampled nothing, or
    // every sample as a block of one state, would miss it by far more.
    CHECK(boot.error[0] == Approx(std::sqrt(0.5 / r.effective_samples)).epsilon(0.5));
    const auto f = edwards::mbar_bootstrap(
        mbar, [](const Mbar& m) { return m.free_energies(); }, o);
    CHECK(std::abs(f.estimate[1] - h.exact_f(1)) < 4 * f.error[1]);
}

TEST_CASE("MBAR with one state is the sample mean, with log-weights g the weighted mean") {
    const Harmonic h({1.5}, {1000}, 3);
    const Mbar mbar(h.matrix(), {1000});
    CHECK(mbar.iterations() == 0);
    CHECK(mbar.free_energies()[0] == 0.0);
    const double mean = std::accumulate(h.x.begin(), h.x.end(), 0.0) / 1000.0;
    const auto r = mbar.reweight_state(0);
    // Round-off only: each weight is 1/N to a few ulps of u (~1e-16 relative), summed over 1000 terms.
    CHECK(r.expectation(h.x) == Approx(mean).margin(1e-14));
    CHECK(r.effective_samples == Approx(1000.0).epsilon(1e-12));
    CHECK(r.free_energy == Approx(0.0).margin(1e-12));

    std::vector<double> g(1000);
    double sw = 0, swx = 0, sw2 = 0;
    for (std::size_t i = 0; i < 1000; ++i) {
        g[i] = 0.8 * h.x[i];
        const double w = std::exp(g[i]);
        sw += w;
        swx += w * h.x[i];
        sw2 += w * w;
    }
    const auto rg = mbar.reweight_state(0, g);
    CHECK(rg.expectation(h.x) == Approx(swx / sw).epsilon(1e-13));
    CHECK(rg.effective_samples == Approx(sw * sw / sw2).epsilon(1e-12));

    // g = -inf removes a sample (its observable may then be NaN).
    g.assign(1000, 0.0);
    g[0] = -std::numeric_limits<double>::infinity();
    auto x = h.x;
    x[0] = NAN;
    CHECK(mbar.reweight_state(0, g).expectation(x) == Approx((mean * 1000 - h.x[0]) / 999).margin(1e-14));
}

TEST_CASE("MBAR is invariant under permutations within a state and covariant under shifts of u_k") {
    const std::vector<std::size_t> n{400, 300, 500};
    Harmonic h({1.0, 3.0, 9.0}, n, 5);
    const Mbar mbar(h.matrix(), n);

    Harmonic permuted = h;
    edwards::Random rng(77);
    for (std::size_t k = 0, first = 0; k < n.size(); first += n[k++])
        for (std::size_t i = n[k] - 1; i > 0; --i) {
            const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i + 1));
            std::swap(permuted.x[first + i], permuted.x[first + j]);
        }
    REQUIRE(permuted.x != h.x);
    const Mbar mp(permuted.matrix(), n);
    for (std::size_t k = 0; k < 3; ++k)
        CHECK(mp.free_energies()[k] == Approx(mbar.free_energies()[k]).margin(1e-12));

    Harmonic shifted = h;
    shifted.shift = {250.0, -1000.0, 37.5};
    const Mbar ms(shifted.matrix(), n);
    for (std::size_t k = 0; k < 3; ++k)
        // f ~ 1e3: the 1e-10 convergence tolerance, not round-off (1e-13), sets the margin.
        CHECK(ms.free_energies()[k] ==
              Approx(mbar.free_energies()[k] + shifted.shift[k] - shifted.shift[0]).margin(1e-9));
    // A warm start 40 off converges to the same f (Newton from the start, line search).
    edwards::MbarOptions far;
    far.initial_free_energies = {0.0, 40.0, -40.0};
    const Mbar mf(h.matrix(), n, far);
    for (std::size_t k = 0; k < 3; ++k)
        CHECK(mf.free_energies()[k] == Approx(mbar.free_energies()[k]).margin(1e-10));
    // Expectations do not see the shifts at all.
    const auto x2 = h.x2();
    CHECK(ms.reweight_state(1).expectation(x2) ==
          Approx(mbar.reweight_state(1).expectation(x2)).epsilon(1e-9));
}

TEST_CASE("MBAR stays finite for reduced potentials of 1e3 to 1e5 with large gaps") {
    // beta from 1e3 to 1e5 (ratio 1.6 between neighbours), E = 1 + x^2 / 2: u ~ beta, exp(-u) below
    // 1e-400, gaps of 1e4 between neighbours; alternate constant shifts of +-3e4 on top.
    std::vector<double> beta;
    for (double b = 1e3; b <= 1.0001e5; b *= 1.6) beta.push_back(b);
    const std::size_t K = beta.size();
    std::vector<std::size_t> n(K, 300);
    n[3] = 0;  // one unsampled state inside the ladder
    Harmonic h(beta, n, 9, 1.0);
    for (std::size_t k = 0; k < K; ++k) h.shift[k] = (k % 2 ? 3e4 : -3e4);
    const Mbar mbar(h.matrix(), n);
    edwards::MbarBootstrapOptions o;
    o.bootstrap.n_replicates = 100;
    const auto boot = edwards::mbar_bootstrap(
        mbar, [](const Mbar& m) { return m.free_energies(); }, o);
    for (std::size_t k = 1; k < K; ++k) {
        INFO("state " << k << " beta " << beta[k]);
        REQUIRE(std::isfinite(mbar.free_energies()[k]));
        REQUIRE(std::isfinite(boot.error[k]));
        // 4 sigma; sigma from 100 replicates is good to 7%, hence 4.5 of them.
        CHECK(std::abs(mbar.free_energies()[k] - h.exact_f(k)) < 4.5 * boot.error[k]);
    }
    const auto r = mbar.reweight(h.target(std::sqrt(beta[2] * beta[3])));
    for (double lw : r.log_weights) REQUIRE(!std::isnan(lw));
    const double expected = 1.0 / std::sqrt(beta[2] * beta[3]);
    // <x^2> from > 100 effective samples: relative error sqrt(2 / n_eff) < 14%; 4 of them.
    REQUIRE(r.effective_samples > 100);
    CHECK(r.expectation(h.x2()) == Approx(expected).epsilon(4 * std::sqrt(2 / r.effective_samples)));

    // Two states that do not overlap at all (exp(-5000) underflows): finite, the overlap matrix says so.
    Eigen::MatrixXd u(2, 200);
    edwards::Random rng(4);
    for (Eigen::Index i = 0; i < 200; ++i) {
        const double x = rng.normal() + (i < 100 ? 0.0 : 100.0);
        u(0, i) = 0.5 * x * x;
        u(1, i) = 0.5 * (x - 100) * (x - 100);
    }
    const Mbar apart(u, {100, 100});
    CHECK(std::isfinite(apart.free_energies()[1]));
    CHECK(apart.overlap_matrix()(0, 1) < 1e-100);
}

TEST_CASE("MBAR refuses bad input and reports a solve that does not converge") {
    const Harmonic h({1.0, 4.0, 16.0}, {200, 200, 200}, 2);
    Eigen::MatrixXd u = h.matrix();
    CHECK_THROWS_AS(Mbar(u, {200, 200}), edwards::InputError);
    CHECK_THROWS_AS(Mbar(u, {200, 200, 100}), edwards::InputError);
    Eigen::MatrixXd bad = u;
    bad(1, 5) = NAN;
    CHECK_THROWS_WITH(Mbar(bad, {200, 200, 200}), Catch::Contains("u(1, 5)"));
    bad = u;
    bad(0, 5) = std::numeric_limits<double>::infinity();  // sample 5 is state 0's own
    CHECK_THROWS_WITH(Mbar(bad, {200, 200, 200}), Catch::Contains("drawn from state 0"));
    bad(0, 5) = u(0, 5);
    bad(2, 5) = std::numeric_limits<double>::infinity();  // impossible in another state: allowed
    CHECK_NOTHROW(Mbar(bad, {200, 200, 200}));

    edwards::MbarOptions o;
    o.newton = false;
    o.max_iterations = 3;
    CHECK_THROWS_AS(Mbar(u, {200, 200, 200}, o), edwards::PhysicsError);
    CHECK_THROWS_WITH(Mbar(u, {200, 200, 200}, o), Catch::Contains("did not converge in 3 iterations"));

    const Mbar mbar(u, {200, 200, 200});
    CHECK_THROWS_AS(mbar.reweight(std::vector<double>(10, 0.0)), edwards::InputError);
    std::vector<double> g(600, -std::numeric_limits<double>::infinity());
    CHECK_THROWS_WITH(mbar.reweight_state(0, g), Catch::Contains("weight zero"));
    CHECK_THROWS_AS(mbar.resampled(std::vector<std::size_t>(600, 0)), edwards::InputError);
}
