// The hard cases at 100 MPa: frictionless and damped frictional packings stay stable under NVE at the
// benchmark time step.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "HardCases.hpp"

using namespace edwards;
using namespace edwards::test;

// ---------------------------------------------------------------- (c) 100 MPa NVE

TEST_CASE("100 MPa frictionless packing is stable under NVE at the benchmark time step") {
    const double P_Pa = 1e8;
    const PreparedPacking pk = prepare_one(128, P_Pa, false, 5);
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    const double P = P_Pa / 29e9;
    const double dt = 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), k_glass.E_star);

    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    const double U0 = t.energy;
    // Small vibrations: kinetic energy 1% of the elastic energy of the packing.
    give_random_velocities(p, 0.01 * U0, 17);
    const double K0 = p.kinetic_energy();
    const double E0 = K0 + U0;
    const double p_scale = std::sqrt(2.0 * K0 * static_cast<double>(p.size()));  // ~ sum m |v|

    const int steps = 20000;
    double worst_dev = 0, worst_overlap = t.max_overlap_ratio, worst_momentum = 0;
    double E_end = E0;
    REQUIRE_NOTHROW([&] {
        for (int s = 1; s <= steps; ++s) {
            t = verlet_step(p, box, ff, dt);
            const double E = p.kinetic_energy() + t.energy;
            worst_dev = std::max(worst_dev, std::abs(E - E0));
            worst_overlap = std::max(worst_overlap, t.max_overlap_ratio);
            worst_momentum = std::max(worst_momentum, p.momentum().norm());
            E_end = E;
        }
    }());
    std::printf(
        "[measured] 100 MPa frictionless NVE, N = %zu, dt = %.4g t0, %d steps: max |E - E0| / K0 = %.3e, "
        "(E_end - E0) / K0 = %.3e, max |E - E0| / E0 = %.3e, max overlap/R = %.4f, max |P| / P_scale = %.2e, "
        "list builds %zu\n",
        p.size(), dt, steps, worst_dev / K0, (E_end - E0) / K0, worst_dev / E0, worst_overlap,
        worst_momentum / p_scale, ff.list().builds());
    CHECK(all_finite(p));
    CHECK(worst_dev / K0 < 0.02);
    CHECK(std::abs(E_end - E0) / K0 < 0.01);
    CHECK(worst_overlap < 0.2);
    CHECK(worst_momentum / p_scale < 1e-10);
}

TEST_CASE("100 MPa frictional packing under damped Hertz-Mindlin NVE: energy only dissipates") {
    const double P_Pa = 1e8;
    const PreparedPacking pk = prepare_one(128, P_Pa, true, 5);
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    REQUIRE(p.rotational());
    const double P = P_Pa / 29e9;
    const double dt = 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), k_glass.E_star);

    ForceField<FrictionalContact, PeriodicBox> ff(frictional_model(), 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    const double U0 = t.energy;
    // Residual force of the returned packing under a fresh force field: its springs start at
    // zero (PreparedPacking carries no contact history), so the packing is not in balance at
    // first (residual ~ 1.5 mean contact forces measured) and relaxes a little while it damps.
    double fmax = 0;
    for (const auto& f : p.f) fmax = std::max(fmax, f.norm());
    const double fresh_residual = fmax / (t.normal_force_sum / static_cast<double>(t.contacts));
    give_random_velocities(p, 0.01 * U0, 19);
    const double K0 = p.kinetic_energy();
    const double E0 = K0 + U0 + t.tangential_energy;

    const int steps = 20000;
    double K_max = K0, E_rise = 0, worst_overlap = t.max_overlap_ratio;
    double K_end = K0, E_end = E0;
    bool finite = true;
    REQUIRE_NOTHROW([&] {
        double E_min = E0;
        for (int s = 1; s <= steps; ++s) {
            t = verlet_step(p, box, ff, dt);
            const double K = p.kinetic_energy();
            const double E = K + t.energy + t.tangential_energy;
            K_max = std::max(K_max, K);
            E_min = std::min(E_min, E);
            E_rise = std::max(E_rise, E - E_min);  // largest increase over any earlier minimum
            worst_overlap = std::max(worst_overlap, t.max_overlap_ratio);
            finite = finite && all_finite(p) && std::isfinite(E);
            K_end = K;
            E_end = E;
        }
    }());
    std::printf(
        "[measured] 100 MPa frictional damped NVE, N = %zu, %d steps: fresh-field residual %.3e, K_max / K0 "
        "= "
        "%.4f, K_end / K0 = %.3e, (E_end - E0) / K0 = %.4f, largest rise of E over an earlier minimum / K0 = "
        "%.3e, max overlap/R = %.4f\n",
        p.size(), steps, fresh_residual, K_max / K0, K_end / K0, (E_end - E0) / K0, E_rise / K0,
        worst_overlap);
    CHECK(finite);
    CHECK(K_max / K0 < 1.05);  // never grows more than 5% beyond its start
    CHECK(K_end / K0 < 0.05);  // dissipated
    CHECK(E_end < E0);
    CHECK(E_rise / K0 < 3e-3);  // total mechanical energy does not grow (integration noise only)
    CHECK(worst_overlap < 0.2);
}
