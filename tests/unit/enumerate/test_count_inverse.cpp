// X_E from a count: the root of each measure's canonical <E>_X against two-state closed forms, and the
// bootstrap that sees a rarely found state.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/enumerate/CountInverse.hpp"

using namespace edwards;

namespace {
// Two states at E0 < E1, found n0 and n1 times; |Aut| and ln det' H by hand.
EnumerationResult two_states(std::size_t n0, std::size_t n1) {
    EnumerationResult r;
    r.states.resize(2);
    const double E[2] = {1.0e-2, 1.2e-2}, lndet[2] = {-2.0, -4.0};
    const int aut[2] = {2, 1};
    const std::size_t n[2] = {n0, n1};
    for (int s = 0; s < 2; ++s) {
        r.states[s].analysis.E = E[s];
        r.states[s].analysis.ln_det_H = lndet[s];
        r.states[s].automorphisms = aut[s];
        r.states[s].count = n[s];
        for (std::size_t k = 0; k < n[s]; ++k) r.outcome.push_back(s);
    }
    return r;
}
// <E> = (E0 + g E1 e^{-D/X}) / (1 + g e^{-D/X}) with g = w1 / w0 solves to X = D / ln(g (E1 - Et) / (Et - E0)).
double two_state_root(double g, double Et) { return 2.0e-3 / std::log(g * (1.2e-2 - Et) / (Et - 1.0e-2)); }
}  // namespace

TEST_CASE("invert_count: the flat, raw and basin roots of a two-state count are the closed forms") {
    const EnumerationResult r = two_states(600, 400);
    const double Et = 1.05e-2;
    const auto est = invert_count(r, {{"quenched", Et, 1e-5}}, 1e-5, 1.0, 100, 7);
    REQUIRE(est.size() == 3);
    // Flat: w = 48 / |Aut| = 24, 48 -> g = 2. Raw: w / |det' H| -> g = 2 e^{2}. Basin: g = 400 / 600.
    const double g[3] = {2.0, 2.0 * std::exp(2.0), 400.0 / 600.0};
    const char* names[3] = {"flat", "raw", "basin"};
    for (int m = 0; m < 3; ++m) {
        INFO(names[m]);
        CHECK(est[m].measure == names[m]);
        REQUIRE(est[m].found());
        CHECK(est[m].X == Approx(two_state_root(g[m], Et)).epsilon(1e-10));
    }
    // Both states are in every resample (hundreds of finds): the flat and raw roots do not move, the
    // basin root does (its weights are the resampled counts).
    CHECK(est[0].X_err_method == Approx(0).margin(1e-15));
    CHECK(est[1].X_err_method == Approx(0).margin(1e-15));
    CHECK(est[2].X_err_method > 0);
    CHECK(est[0].X_err == Approx(est[0].X_err_target).epsilon(1e-12));
}

TEST_CASE("invert_count: a target the measure cannot reach, and a state found once") {
    // The flat <E> rises from E0 (X -> 0) to (24 E0 + 48 E1) / 72 = 1.133e-2 (X -> inf): 1.15e-2 is above.
    const auto above = invert_count(two_states(600, 400), {{"q", 1.15e-2, 1e-5}}, 1e-5, 1e3, 50, 7);
    CHECK_FALSE(above[0].found());
    CHECK(above[0].outcome.find("above the range") != std::string::npos);
    // State 1 found once in 1000 quenches: a third of the resamples lack it, and then the flat <E> is
    // E0 at every X, so they have no root; the error is from the others.
    const auto rare = invert_count(two_states(999, 1), {{"q", 1.05e-2, 1e-5}}, 1e-5, 1.0, 300, 7);
    REQUIRE(rare[0].found());
    // P(absent) = (1 - 1/1000)^1000 = 0.368; 300 resamples: 110 +- 8.
    CHECK(rare[0].failed_replicates > 80);
    CHECK(rare[0].failed_replicates < 140);
}
