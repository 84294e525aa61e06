// The ensemble from a count: canonical averages on hand-built states, Chao1 and coverage, S(E) and X_E.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/EntropyCurve.hpp"
#include "edwards/enumerate/RichnessEstimate.hpp"

using namespace edwards;

TEST_CASE("Canonical averages of a hand-built list: exact values and the limits X -> inf, X -> 0") {
    const std::vector<double> E{1.0, 2.0, 4.0};
    const std::vector<double> w{1.0, 2.0, 0.5};
    std::vector<double> lw;
    for (double v : w) lw.push_back(std::log(v));
    // X = 1: by hand, sum w E e^{-E} / sum w e^{-E}.
    const double num = 1 * 1 * std::exp(-1) + 2 * 2 * std::exp(-2) + 0.5 * 4 * std::exp(-4);
    const double den = 1 * std::exp(-1) + 2 * std::exp(-2) + 0.5 * std::exp(-4);
    CHECK(canonical_average(E, lw, 1.0) == Approx(num / den).epsilon(1e-14));
    // X -> inf: the plain weighted mean (1 + 4 + 2) / 3.5; flat weights: the plain mean 7/3.
    CHECK(canonical_average(E, lw, std::numeric_limits<double>::infinity()) == Approx(7.0 / 3.5).epsilon(1e-15));
    CHECK(canonical_average(E, lw, 1e12) == Approx(7.0 / 3.5).epsilon(1e-10));
    CHECK(canonical_average(E, {0, 0, 0}, 1e12) == Approx(7.0 / 3).epsilon(1e-10));
    // X -> 0: the lowest state, whatever the weights (no overflow at X = 1e-6: log-sum-exp).
    CHECK(canonical_average(E, lw, 1e-3) == Approx(1.0).epsilon(1e-12));
    CHECK(canonical_average(E, lw, 1e-6) == 1.0);
    // Weights far beyond the double range (a 1/|det'H| of 1e400) are fine in log form.
    CHECK(canonical_average(E, {0, 921.0, 0}, 1.0) == Approx(2.0).epsilon(1e-12));
    // Zero weight (log -inf) removes a state; all removed: NaN.
    const double ninf = -std::numeric_limits<double>::infinity();
    CHECK(canonical_average(E, {ninf, 0, ninf}, 1.0) == 2.0);
    CHECK(std::isnan(canonical_average(E, {ninf, ninf, ninf}, 1.0)));
}

TEST_CASE("Canonical probabilities: by hand, what canonical_average averages over, zero weights") {
    const std::vector<double> E{1.0, 2.0, 4.0}, lw{0.0, std::log(2.0), std::log(0.5)};
    const double w[3] = {std::exp(-1.0), 2 * std::exp(-2.0), 0.5 * std::exp(-4.0)};
    const std::vector<double> p = canonical_probabilities(E, lw, 1.0);
    REQUIRE(p.size() == 3);
    for (int s = 0; s < 3; ++s) CHECK(p[s] == Approx(w[s] / (w[0] + w[1] + w[2])).epsilon(1e-14));
    CHECK(p[0] * E[0] + p[1] * E[1] + p[2] * E[2] == Approx(canonical_average(E, lw, 1.0)).epsilon(1e-14));
    const double ninf = -std::numeric_limits<double>::infinity();
    CHECK(canonical_probabilities(E, {ninf, 0, 921.0}, 1.0) == std::vector<double>{0.0, 0.0, 1.0});
    CHECK(canonical_probabilities({}, {}, 1.0).empty());
}

TEST_CASE("Canonical table over quenches: the three measures and their bootstrap errors") {
    // Three states found 50, 30 and 20 times in 100 quenches; symmetry and ln det chosen by hand.
    EnumerationResult r;
    r.states.resize(3);
    const double E[3] = {1.0, 2.0, 3.0}, lndet[3] = {0.0, -1.0, -3.0};
    const int aut[3] = {48, 1, 2};
    const std::size_t count[3] = {50, 30, 20};
    for (int s = 0; s < 3; ++s) {
        r.states[s].analysis.E = E[s];
        r.states[s].analysis.ln_det_H = lndet[s];
        r.states[s].automorphisms = aut[s];
        r.states[s].count = count[s];
        for (std::size_t k = 0; k < count[s]; ++k) r.outcome.push_back(s);
    }
    const auto t = canonical_table(r, {std::numeric_limits<double>::infinity()}, 400, 3);
    // X = inf: weighted means. Flat: w = 48/|Aut| = 1, 48, 24. Basin: 0.5, 0.3, 0.2. 1/det: flat e^{-lndet}.
    CHECK(t[0].E_flat == Approx((1 * 1 + 48 * 2 + 24 * 3) / 73.0).epsilon(1e-14));
    CHECK(t[0].E_basin == Approx(0.5 * 1 + 0.3 * 2 + 0.2 * 3).epsilon(1e-14));
    const double w0 = 1, w1 = 48 * std::exp(1.0), w2 = 24 * std::exp(3.0);
    CHECK(t[0].E_detH == Approx((w0 * 1 + w1 * 2 + w2 * 3) / (w0 + w1 + w2)).epsilon(1e-14));
    // The basin mean is a sample mean over 100 quenches: its bootstrap error is the standard error
    // sqrt(var / K) = sqrt(0.61 / 100) = 0.078 (var = 0.5 + 1.2 + 1.8 - 1.7^2), to the bootstrap's
    // own precision (1/sqrt(2 * 400) = 4%; allow 15%).
    CHECK(t[0].E_basin_err == Approx(std::sqrt(0.61 / 100)).epsilon(0.15));
    // Every state is found in every resample (all counts >= 20): the flat and 1/det averages do not move.
    CHECK(t[0].E_flat_err == Approx(0).margin(1e-12));
    CHECK(t[0].E_detH_err == Approx(0).margin(1e-12));
}

TEST_CASE("Good-Turing coverage and Chao1 with its interval") {
    // 10 quenches: states found 5, 2, 1, 1, 1 times: n1 = 3, n2 = 1.
    const RichnessEstimate r = estimate_richness({5, 2, 1, 1, 1}, 10);
    CHECK(r.observed == 5);
    CHECK(r.coverage == Approx(1 - 3.0 / 10));
    CHECK(r.chao1 == Approx(5 + 9.0 / 2));
    // Chao's log-normal interval: var = n2 (q^2/2 + q^3 + q^4/4), q = 3; T = 4.5.
    const double var = 1 * (9 / 2.0 + 27 + 81 / 4.0), T = 4.5;
    const double C = std::exp(1.96 * std::sqrt(std::log(1 + var / (T * T))));
    CHECK(r.chao1_lo == Approx(5 + T / C));
    CHECK(r.chao1_hi == Approx(5 + T * C));
    CHECK(r.chao1_lo > 5);
    // No singleton: complete as far as the data tell; coverage 1.
    const RichnessEstimate full = estimate_richness({4, 3, 2}, 9);
    CHECK(full.coverage == 1.0);
    CHECK(full.chao1 == 3.0);
    CHECK(full.chao1_hi == 3.0);
    // No doubleton: the bias-corrected form n1 (n1 - 1) / 2.
    CHECK(estimate_richness({3, 1, 1, 1}, 6).chao1 == Approx(4 + 3.0));
}

TEST_CASE("S(E) and X_E from states with an exact exponential density of states") {
    // States with density g(E) = exp(E / X0) on [0, 1]: S(E) = E / X0 + const, so X_E = X0
    // everywhere. Place state k at the E where the cumulative count reaches k + 1/2.
    const double X0 = 0.25;
    const double total = X0 * (std::exp(1 / X0) - 1);  // integral of g over [0, 1] ~ 13.4
    const int n = 4000;
    std::vector<double> E, w(n, 1.0);
    for (int k = 0; k < n; ++k) E.push_back(X0 * std::log(1 + (k + 0.5) / n * total / X0));
    EntropyCurveParams prm;
    prm.bins = 20;
    prm.n_bootstrap = 100;
    const EntropyCurve c = entropy_curve(E, w, prm);
    REQUIRE(c.fitted);
    CHECK(c.degree == 2);
    // S(E) is linear, the quadratic term small: X_E = X0 within 5% over the fitted range (the bin
    // count of the lowest bins is ~12 states, so ln n scatters by ~0.3 there; the fit weighs it down).
    for (std::size_t g = 0; g < c.E_grid.size(); ++g) {
        INFO("E = " << c.E_grid[g]);
        CHECK(c.X_E[g] == Approx(X0).epsilon(0.05));
        CHECK(c.X_E_lo[g] <= c.X_E[g] * 1.02);
        CHECK(c.X_E_hi[g] >= c.X_E[g] * 0.98);
    }
    // S_k = ln(states in bin): bins summed give all states.
    std::size_t sum = 0;
    for (std::size_t s : c.states) sum += s;
    CHECK(sum == std::size_t(n));
    // Too few states in the lowest bins for min_states_per_bin = 100: they are listed as sparse and
    // the fit range starts above them.
    prm.min_states_per_bin = 100;
    const EntropyCurve sparse = entropy_curve(E, w, prm);
    CHECK(!sparse.sparse_bins.empty());
    CHECK(sparse.sparse_bins.front() == 0);
    CHECK(sparse.fit_E_lo > c.fit_E_lo);
}
