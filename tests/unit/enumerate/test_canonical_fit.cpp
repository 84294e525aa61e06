// The chi-squared test of state frequencies against a canonical prediction: calibrated on draws from the
// prediction itself, sharp against draws from another X, and strict about unmatched energies.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "edwards/core/Random.hpp"
#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/CanonicalFit.hpp"
#include "edwards/match/CompactivityEstimate.hpp"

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
    std::vector<double> E_s;
    for (const auto& st : r.states) E_s.push_back(st.analysis.E);
    // As the verification uses it: X fitted to each sample (the root of <E>_X = the sample mean, the
    // maximum-likelihood canonical X), then tested. Under the null hypothesis P(p < 0.1) = 0.1: of 200
    // seeds 20 +- 4.2 fall below it (19 here); [8, 34] is +-3.3 sigma of the binomial.
    int low = 0, tested = 0;
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        const std::vector<double> E = draws(r, 3e-3, 400, seed);
        double mean = 0;
        for (double e : E) mean += e / double(E.size());
        const double X = bracketed_root([&](double x) { return canonical_average(E_s, lw, x); }, mean, 1e-5, 1.0);
        REQUIRE(std::isfinite(X));
        const CanonicalFitTest t = canonical_fit_test(r, lw, X, E);
        REQUIRE(t.matched == 400);
        REQUIRE(t.dof >= 1);
        ++tested;
        if (t.p_value < 0.1) ++low;
    }
    INFO("seeds with p < 0.1: " << low);
    CHECK(tested == 200);
    CHECK(low >= 8);
    CHECK(low <= 34);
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
