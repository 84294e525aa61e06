// The chi-squared test of state frequencies against a canonical prediction: calibrated on draws from the
// prediction itself, sharp against draws from another X, and strict about unmatched energies.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "edwards/core/Random.hpp"
#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/CanonicalFit.hpp"

using namespace edwards;

namespace {
// Eight states at E = 1, 1.1, ..., 1.7 (x 1e-2) with |Aut| = 1 or 2.
EnumerationResult ladder_of_states() {
    EnumerationResult r;
    r.states.resize(8);
    for (int s = 0; s < 8; ++s) {
        r.states[s].analysis.E = 1e-2 * (1.0 + 0.1 * s);
        r.states[s].automorphisms = 1 + s % 2;
    }
    return r;
}
// n draws of state energies from p_s = w_s e^{-E_s/X} / Z.
std::vector<double> draws(const EnumerationResult& r, double X, std::size_t n, std::uint64_t seed) {
    const std::vector<double> lw = flat_log_weights(r);
    std::vector<double> p;
    double z = 0;
    for (std::size_t s = 0; s < r.states.size(); ++s) z += std::exp(lw[s] - r.states[s].analysis.E / X);
    for (std::size_t s = 0; s < r.states.size(); ++s) p.push_back(std::exp(lw[s] - r.states[s].analysis.E / X) / z);
    Random rng(seed);
    std::vector<double> E;
    for (std::size_t k = 0; k < n; ++k) {
        double u = rng.uniform(), c = 0;
        std::size_t s = 0;
        while (s + 1 < p.size() && (c += p[s]) < u) ++s;
        E.push_back(r.states[s].analysis.E);
    }
    return E;
}
}  // namespace

TEST_CASE("canonical_fit_test: draws from the prediction pass, draws from another X fail") {
    const EnumerationResult r = ladder_of_states();
    const std::vector<double> lw = flat_log_weights(r);
    // Under the null hypothesis p is uniform; over 40 seeds about 4 fall below 0.1. Allow 10 (the
    // binomial(40, 0.1) tail beyond 10 is 0.2%), and require the calibration to be non-trivial (>= 1
    // is not required: with 40 draws, P(none below 0.1) = 1.5%).
    int low = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const CanonicalFitTest t = canonical_fit_test(r, lw, 3e-3, draws(r, 3e-3, 400, seed));
        REQUIRE(t.matched == 400);
        REQUIRE(t.dof >= 1);
        if (t.p_value < 0.1) ++low;
    }
    CHECK(low <= 10);
    // 400 draws at X = 1e-2 tested against X = 3e-3: the upper states are 2.6x more frequent.
    const CanonicalFitTest bad = canonical_fit_test(r, lw, 3e-3, draws(r, 1e-2, 400, 99));
    CHECK(bad.p_value < 1e-6);
}

TEST_CASE("canonical_fit_test: energies that are no counted state are unmatched, bins expect >= 5") {
    const EnumerationResult r = ladder_of_states();
    std::vector<double> E = draws(r, 3e-3, 100, 5);
    E.push_back(1.05e-2);                 // between two states
    E.push_back(1e-2 * (1 + 1e-5));       // 1e-5 relative off state 0: beyond the 1e-7 tolerance
    const CanonicalFitTest t = canonical_fit_test(r, flat_log_weights(r), 3e-3, E);
    CHECK(t.matched == 100);
    CHECK(t.unmatched == 2);
    double total = 0;
    for (double e : t.expected) total += e;
    CHECK(total == Approx(100).epsilon(1e-12));
    CHECK(t.dof == static_cast<int>(t.bins) - 2);
}
