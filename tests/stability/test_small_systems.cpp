// The hard cases of tiny boxes: N = 2 and N = 3 spheres in boxes smaller than two diameters, where a
// sphere touches several images of its partners and of itself. Energy and forces equal a brute-force
// lattice sum, NVE conserves momentum to round-off and energy to O(dt^2), and the prepare protocol on
// N = 2 and 3 ends with a finite, self-consistent report.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "HardCases.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

/// body(i, j, dr) for every pair i < j through every image n in [-3, 3]^3, and every particle i = j with
/// its own images n != 0; dr = x_i - x_j - L n.
template <class Body>
void for_each_image_pair(const Particles& p, double L, Body&& body) {
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i; j < p.size(); ++j)
            for (int nx = -3; nx <= 3; ++nx)
                for (int ny = -3; ny <= 3; ++ny)
                    for (int nz = -3; nz <= 3; ++nz) {
                        if (i == j && nx == 0 && ny == 0 && nz == 0) continue;
                        body(i, j, Vec3(p.x[i] - p.x[j] - L * Vec3(nx, ny, nz)));
                    }
}

/// E and the forces by a direct sum over every image n in [-3, 3]^3 (no neighbour list): pair (i, j)
/// with i < j through every image, and each particle with its own images n != 0 at half weight.
struct LatticeSum {
    double energy = 0;
    std::vector<Vec3> f;
};
LatticeSum lattice_sum(const Particles& p, double L, const HertzNormal& law) {
    LatticeSum s;
    s.f.assign(p.size(), Vec3::Zero());
    for_each_image_pair(p, L, [&](std::size_t i, std::size_t j, const Vec3& dr) {
        const double delta = p.radius[i] + p.radius[j] - dr.norm();
        if (delta <= 0) return;
        const auto hz = law.evaluate(delta, effective_radius(p.radius[i], p.radius[j]));
        const Vec3 F = hz.force * dr / dr.norm();
        if (i == j) {
            s.energy += 0.5 * hz.energy;  // the image pair (n, -n) shares one contact
        } else {
            s.energy += hz.energy;
            s.f[i] += F;
            s.f[j] -= F;
        }
    });
    return s;
}

/// The largest delta / min(R_i, R_j) over every pair and image (the lattice sum's pairs).
double max_overlap_ratio(const Particles& p, double L) {
    double worst = 0;
    for_each_image_pair(p, L, [&](std::size_t i, std::size_t j, const Vec3& dr) {
        worst = std::max(worst, (p.radius[i] + p.radius[j] - dr.norm()) / std::min(p.radius[i], p.radius[j]));
    });
    return worst;
}

/// The small systems: N = 2 in a box of side 0.95 (a large sphere touching its own 6 images by 0.05 and
/// the small one near the body centre through its 8 images), N = 3 in a box of side 1.3 (two large, one
/// small, placed at random until every overlap is below 0.4 of the smaller radius and the pairs touch
/// through at least 6 images in all).
Particles tiny(std::size_t n, double& L) {
    const double R = 0.5, r = 0.409;
    Particles p;
    if (n == 2) {
        L = 0.95;
        p.add(Vec3(0.11, 0.23, 0.31), R, sphere_volume(R), 0);
        p.add(Vec3(0.11 + 0.44, 0.23 + 0.46, 0.31 + 0.49), r, sphere_volume(r), 1);
        return p;
    }
    L = 1.3;
    Random rng(2026);
    for (int attempt = 0; attempt < 100000; ++attempt) {
        p = Particles{};
        p.add(Vec3(0.2, 0.3, 0.4), R, sphere_volume(R), 0);
        p.add(L * Vec3(rng.uniform(), rng.uniform(), rng.uniform()), R, sphere_volume(R), 0);
        p.add(L * Vec3(rng.uniform(), rng.uniform(), rng.uniform()), r, sphere_volume(r), 1);
        if (max_overlap_ratio(p, L) >= 0.4) continue;
        PeriodicBox box(L);
        ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
        Particles q = p;
        ff.update(q, box);
        if (ff.compute(q, box, 0.0).contacts >= 6) return p;
    }
    FAIL("no configuration of three spheres found");
    return p;
}

/// Worst |E(t) - E(0)| over `steps` velocity Verlet steps of dt, with the momentum drift.
struct NveRun {
    double max_dE = 0, max_dP = 0, E0 = 0;  ///< E0 = K + E at the start (the configurations start loaded)
};
NveRun nve(Particles p, const PeriodicBox& box, double dt, long steps) {
    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    NveRun r;
    const double E0 = p.kinetic_energy() + t.energy;
    r.E0 = E0;
    const Vec3 P0 = p.momentum();
    for (long s = 0; s < steps; ++s) {
        t = verlet_step(p, box, ff, dt);
        r.max_dE = std::max(r.max_dE, std::abs(p.kinetic_energy() + t.energy - E0));
        r.max_dP = std::max(r.max_dP, (p.momentum() - P0).norm());
    }
    return r;
}

}  // namespace

TEST_CASE("N = 2 and 3 in boxes below two diameters: E and F equal a brute-force lattice sum") {
    // Spheres touch through several images (N = 2: the large one its own images too). A list that drops an image or counts one twice (or a self-image
    // contact that is given a net force) fails here at the first digit; round-off allows ~1e-14.
    const HertzNormal law{k_glass.E_star};
    for (std::size_t n : {std::size_t(2), std::size_t(3)}) {
        double L = 0;
        Particles p = tiny(n, L);
        const PeriodicBox box(L);
        ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
        ff.update(p, box);
        const ForceTotals t = ff.compute(p, box, 0.0);
        const LatticeSum ref = lattice_sum(p, L, law);
        // Forces relative to the mean contact force (a net force can be small against it).
        const double fscale = t.normal_force_sum / static_cast<double>(t.contacts);
        double dev = 0, fmax = 0;
        for (std::size_t i = 0; i < n; ++i) {
            fmax = std::max(fmax, ref.f[i].norm());
            dev = std::max(dev, (p.f[i] - ref.f[i]).norm());
        }
        std::printf("[measured] N = %zu in L = %.2f: E = %.10e (lattice sum %.10e), %zu contacts, max |F_ref| / mean "
                    "contact force %.3f, max |F - F_ref| / mean contact force = %.2e\n",
                    n, L, t.energy, ref.energy, t.contacts, fmax / fscale, dev / fscale);
        CHECK(fmax > 0.1 * fscale);  // not balanced by symmetry: the check below has something to compare
        CHECK(t.contacts >= (n == 2 ? 11u : 6u));  // N = 2: 3 self-image contacts (each shared) + 8 images
        CHECK(t.energy == Approx(ref.energy).epsilon(1e-12));
        CHECK(dev / fscale < 1e-12);
        CHECK(all_finite(p));
    }
}

TEST_CASE("N = 2 and 3 in boxes below two diameters: NVE conserves momentum and energy to O(dt^2)") {
    for (std::size_t n : {std::size_t(2), std::size_t(3)}) {
        double L = 0;
        Particles p = tiny(n, L);
        const PeriodicBox box(L);
        give_random_velocities(p, 1e-5, 31 + n);  // K = 1e-5 G d^3, E = 6e-3 G d^3 (the start is not balanced)
        // dt = 0.02 and 0.01 t0 (omega dt ~ 0.05 for the stiffest pair) over the same time (100 t0).
        const NveRun a = nve(p, box, 0.02, 5000), b = nve(p, box, 0.01, 10000);
        const double order = std::log2(a.max_dE / b.max_dE);
        std::printf("[measured] N = %zu NVE: max |dE| / E0 = %.3e (dt 0.02), %.3e (dt 0.01), order %.3f; max |dP| = "
                    "%.2e\n",
                    n, a.max_dE / a.E0, b.max_dE / b.E0, order, std::max(a.max_dP, b.max_dP));
        // Velocity Verlet's energy error is O(dt^2): halving dt divides it by 4 (order 2 within 0.2;
        // a first-order error, e.g. forces one step late, gives order 1; a missed image, order ~0).
        CHECK(order == Approx(2.0).margin(0.2));
        // omega dt <~ 0.05 for the stiffest contact: Verlet's error (omega dt)^2 / 8 ~ 3e-4 of the energy.
        CHECK(a.max_dE / a.E0 < 1e-3);
        // Momentum: pair forces cancel exactly per contact (self-image forces are zero), so only
        // round-off of ~1e-16 of the momentum scale sqrt(2 m K) ~ 4e-3 survives.
        CHECK(std::max(a.max_dP, b.max_dP) < 1e-15);
    }
}

TEST_CASE("prepare on N = 2 and N = 3: a finite, self-consistent report (jammed through the images or not)") {
    // Two or three spheres jam only through their own periodic images; the protocol must end with a
    // report that is finite and says what it reached, not divide by zero contacts or loop forever.
    for (std::size_t n : {std::size_t(2), std::size_t(3)}) {
        PrepareConfig c;
        c.n = n;
        c.pressures_Pa = {1e7};
        c.seed = 11;
        const auto out = run_prepare(c);
        REQUIRE(out.size() == 1);
        const PackingReport& r = out[0].report;
        std::printf("[measured] prepare N = %zu: converged %d, P = %.6g (target %.6g) G, phi = %.4f, Z = %.3f, "
                    "residual %.2e, max overlap/R = %.4f, box %.4f, %d cycles, %ld FIRE iterations\n",
                    n, int(r.converged), r.pressure, 1e7 / 29e9, r.phi, r.Z, r.residual, r.max_overlap_ratio,
                    r.box_length, r.cycles, r.fire_iterations);
        CHECK(std::isfinite(r.phi));
        CHECK(std::isfinite(r.pressure));
        CHECK(std::isfinite(r.residual));
        CHECK(std::isfinite(r.Z));
        CHECK(r.phi > 0);
        CHECK(r.phi < 1);
        CHECK(all_finite(out[0].particles));
        if (r.converged) {
            // Converged means what it means for N = 1000: the target pressure to pressure_tol and
            // force balance to force_tol of the mean contact force.
            CHECK(std::abs(r.pressure / (1e7 / 29e9) - 1) <= c.pressure_tol);
            CHECK(r.residual <= c.force_tol);
        }
    }
}
