// The hard case of a Newton polish on a singular Hessian: H = d^2E/dx^2 has zero modes (translations,
// a free rattler) and, at a contact that opens, a stiffness that vanishes with the overlap. The polish
// (polish_to_balance, the pseudo-inverse of the dense H) must step only in the non-zero modes, stay
// finite, follow Newton's analytic rate on the degenerate root and report when it does not converge.
#include <algorithm>
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>

#include "HardCases.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/sampler/JammedEnergy.hpp"
#include "support/Packings.hpp"

using namespace edwards;
using namespace edwards::test;

TEST_CASE("Newton on two touching spheres: H has rank 3 of 6, delta -> delta / 3 per step, reported not converged") {
    // The only balanced states of two spheres are apart (F = 0, H = 0): the root delta = 0 of
    // F = K delta^{3/2} is degenerate (k_n = dF/d delta -> 0). Newton's step along the one loaded mode is
    // d delta = -F / k_n = -(2/3) delta, so delta_k = delta_0 / 3^k exactly (a linear rate of 1/3, not
    // quadratic), and max|F| / mean contact force stays 1: the polish must end after its budget,
    // finite, saying it did not converge. A plain inverse of H (3 translations and 2 more zero-force
    // modes) would give inf/NaN; a step into the null space would move the pair sideways.
    const HertzNormal law{k_glass.E_star};
    const PeriodicBox box(5.0);
    Particles p;
    p.add(Vec3(1.0, 2.0, 2.5), 0.5, sphere_volume(0.5), 0);
    const double delta0 = 0.02;
    p.add(Vec3(1.0 + 1.0 - delta0, 2.0, 2.5), 0.5, sphere_volume(0.5), 0);
    const Vec3 centre0 = 0.5 * (p.x[0] + p.x[1]);
    QuenchParams prm;
    prm.newton_max_iterations = 12;
    const QuenchResult r = polish_to_balance(p, box, law, prm);
    const double delta = 1.0 - (p.x[1] - p.x[0]).norm();
    const double expected = delta0 / std::pow(3.0, prm.newton_max_iterations);
    std::printf("[measured] two-sphere Newton: %d iterations, delta %.6e (analytic delta0 / 3^12 = %.6e), residual "
                "%.3g, converged %d\n",
                r.newton_iterations, delta, expected, r.residual, int(r.converged));
    CHECK(r.newton_iterations == prm.newton_max_iterations);
    CHECK_FALSE(r.converged);
    CHECK_FALSE(r.no_contacts);
    CHECK(std::isfinite(r.residual));
    // delta_12 = 1.9e-8 d; the separation is resolved to ~2 ulp of x ~ 2 (4e-16), relative 2e-8: 1e-6.
    CHECK(delta == Approx(expected).epsilon(1e-6));
    // Only the loaded mode moved: the pair stays on its axis and its centre of mass does not move.
    CHECK(std::abs(p.x[1].y() - p.x[0].y()) < 1e-15);
    CHECK(std::abs(p.x[1].z() - p.x[0].z()) < 1e-15);
    CHECK((0.5 * (p.x[0] + p.x[1]) - centre0).norm() < 1e-15);
    for (double h : r.newton_residuals) CHECK(h == Approx(1.0).epsilon(1e-12));  // one contact: |F| = mean
}

TEST_CASE("Newton on a jammed packing with a free rattler: 6 zero modes, quadratic to 1e-12, the rattler unmoved") {
    // The 32-sphere packing (FIRE-balanced to 1e-9 of the mean contact force) plus a tiny sphere in a gap,
    // touching nothing: H gets three exact zero modes of its own. Newton must still converge
    // quadratically (zero modes get no step), and the rattler, whose force is exactly zero, must not
    // move at all. A solver that regularised H by a shift (H + eps I) would move it by F / eps = 0 too,
    // but would slow the quadratic rate; one that inverted H outright would give NaN.
    const PreparedPacking& pk = jammed_packing(32, 3);
    Particles p = pk.particles;
    const PeriodicBox box = pk.box;
    // The point of the box farthest from every sphere surface, by a coarse search.
    Vec3 best = Vec3::Zero();
    double best_gap = -1;
    const int m = 24;
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
            for (int c = 0; c < m; ++c) {
                const Vec3 x = box.lengths().cwiseProduct(Vec3(a + 0.5, b + 0.5, c + 0.5) / m);
                double gap = std::numeric_limits<double>::max();
                for (std::size_t i = 0; i < p.size(); ++i)
                    gap = std::min(gap, box.minimum_image(x - p.x[i]).norm() - p.radius[i]);
                if (gap > best_gap) best_gap = gap, best = x;
            }
    REQUIRE(best_gap > 0.02);
    const double r_tiny = 0.5 * best_gap;
    p.add(best, r_tiny, sphere_volume(r_tiny), 1);
    p.id.back() = 999;
    const Vec3 x_rattler = p.x.back();
    const HertzNormal law{k_glass.E_star};

    // The zero modes of H: 3 translations + 3 of the rattler.
    JammedEnergy<PeriodicBox> je(law, 1.0, 0.15);
    je.update(p, box);
    je.forces(p);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(je.dense_hessian(p.size()));
    const double lmax = es.eigenvalues().cwiseAbs().maxCoeff();
    int zero = 0;
    for (Eigen::Index k = 0; k < es.eigenvalues().size(); ++k) zero += std::abs(es.eigenvalues()[k]) <= 1e-10 * lmax;

    QuenchParams prm;
    const QuenchResult r = polish_to_balance(p, box, law, prm);
    std::printf("[measured] Newton with a rattler (gap %.4f d, radius %.4f d): %d zero modes, %d iterations, "
                "residual %.3e -> %.3e, rattler moved %.3e\n",
                best_gap, r_tiny, zero, r.newton_iterations, r.newton_residuals.front(), r.residual,
                (p.x.back() - x_rattler).norm());
    CHECK(zero == 6);
    CHECK(r.converged);
    CHECK(r.residual <= prm.force_tol);
    CHECK(r.newton_iterations <= 4);  // quadratic from 1e-9: 1e-9 -> ~1e-15 in one or two steps
    CHECK(p.x.back() == x_rattler);   // bitwise: no step in its modes
    for (const auto& x : p.x) CHECK(x.allFinite());
}
