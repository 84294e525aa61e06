// The quench: every periodic image counts, Newton converges quadratically to the force tolerance.
#include <catch2/catch.hpp>

#include <cmath>

#include "EnumerateSupport.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"

using namespace edwards;
using namespace edwards::test;

TEST_CASE("Energy and forces count every periodic image of a pair (box side below two contact distances)") {
    const std::size_t n = 6;
    const double L = enumeration_box_length(n, 0.818, 0.7);
    REQUIRE(L < 2.0 * 0.818);  // smaller than two small-small contact distances: multiple images touch
    Particles p = quenched(n, 0.7, 3, 0);
    const StateAnalysis a = analyse_state(p, PeriodicBox(L), test_law(), 1e-9);
    const BruteForce b = brute_force(p, L, test_law());
    // Relative 1e-12: both are sums of ~20 terms of the same size in double precision.
    CHECK(a.E == Approx(b.E).epsilon(1e-12));
    double fmax = 0;
    for (const Vec3& f : b.F) fmax = std::max(fmax, f.norm());
    // The brute-force residual agrees with the polish: forces at balance to ~1e-12 of the mean force
    // (the brute sum is uncompensated: allow 1e-11).
    CHECK(fmax <= 1e-11 * a.mean_contact_force);
    // The state does use multiple images of one pair: count pairs touching through >= 2 images.
    int multi = 0;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            int touching = 0;
            for (int nx = -1; nx <= 1; ++nx)
                for (int ny = -1; ny <= 1; ++ny)
                    for (int nz = -1; nz <= 1; ++nz)
                        touching += (p.x[i] - p.x[j] - L * Vec3(nx, ny, nz)).norm() < p.radius[i] + p.radius[j];
            multi += touching >= 2;
        }
    CHECK(multi > 0);
}

TEST_CASE("Newton polish converges quadratically and ends at max|F| <= 1e-12 mean contact force") {
    QuenchParams loose;
    loose.fire_force_tol = 1e-3;  // leave Newton several steps to show its rate
    int rigid = 0;
    for (std::uint64_t k = 0; k < 12; ++k) {
        QuenchResult r;
        Particles p = quenched(8, 0.7, 11, k, &r, loose);
        const double L = enumeration_box_length(8, 0.818, 0.7);
        const StateAnalysis a = analyse_state(p, PeriodicBox(L), test_law(), 1e-9);
        INFO("quench " << k << " residuals " << r.newton_residuals.size());
        REQUIRE(r.converged);
        CHECK(a.residual <= 1e-12);
        if (a.kind != StateKind::rigid) continue;
        ++rigid;
        // Quadratic: every step from a residual <= 1e-4 has r_{k+1} <= C r_k^2, C = 1e3 (r
        // is relative to the mean force; the measured C is ~1-10: 5e-6 -> 4e-11, 2e-6 -> 8e-12). A
        // linear method (fixed ratio r_{k+1}/r_k ~ 0.1-0.9) fails this bound at r_k <= 1e-4.
        const auto& h = r.newton_residuals;
        int quadratic_steps = 0;
        for (std::size_t i = 0; i + 1 < h.size(); ++i) {
            if (h[i] > 1e-4) continue;
            // ... unless the step reaches the round-off floor (~3e-14 here).
            CHECK(h[i + 1] <= std::max(1e3 * h[i] * h[i], 1e-13));
            quadratic_steps += h[i] >= 1e-8;
        }
        CHECK(quadratic_steps >= 1);
    }
    CHECK(rigid >= 6);
}
