// The hard cases of pressure: just above jamming (1 kPa, where most contacts are weak) and 1000 MPa
// (overlaps of a quarter of a radius). Packings are prepared and force balanced, and NVE at the
// protocol time step conserves energy to O(dt^2) and momentum to round-off.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "HardCases.hpp"
#include "edwards/analysis/ContactNetwork.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

struct NveResult {
    double max_dE_over_K0 = 0, end_dE_over_K0 = 0, max_overlap = 0, max_dP = 0, p_scale = 0;
};

/// NVE from the packing with random velocities (K0 = `kinetic_fraction` of its elastic energy).
NveResult nve(const PreparedPacking& pk, double dt, long steps, double kinetic_fraction) {
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    give_random_velocities(p, kinetic_fraction * t.energy, 17);
    const double K0 = p.kinetic_energy(), E0 = K0 + t.energy;
    NveResult r;
    r.p_scale = std::sqrt(2.0 * K0 * static_cast<double>(p.size()));
    r.max_overlap = t.max_overlap_ratio;
    double E = E0;
    for (long s = 0; s < steps; ++s) {
        t = verlet_step(p, box, ff, dt);
        E = p.kinetic_energy() + t.energy;
        r.max_dE_over_K0 = std::max(r.max_dE_over_K0, std::abs(E - E0) / K0);
        r.max_overlap = std::max(r.max_overlap, t.max_overlap_ratio);
        r.max_dP = std::max(r.max_dP, p.momentum().norm());
    }
    REQUIRE(all_finite(p));
    r.end_dE_over_K0 = (E - E0) / K0;
    return r;
}

double contact_time(double P_Pa) { return hertz_contact_time(P_Pa / 29e9, 0.5, sphere_volume(0.5), k_glass.E_star); }

}  // namespace

TEST_CASE("Just above jamming (1 kPa): force balanced to 1e-9 of the mean force although most contacts are weak") {
    const double P_Pa = 1e3;  // P / G = 3.4e-8: overlaps ~1e-5 d, phi - phi_J ~ 1e-5
    const PreparedPacking pk = prepare_one(64, P_Pa, false, 21);
    const PackingReport& r = pk.report;
    // The contact forces of the packing.
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    const ForceTotals t = ff.compute(p, box, 0.0);
    std::vector<double> fn;
    NeighborList& list = ff.list();
    for (std::size_t i = 0; i < p.size(); ++i)
        for_each_contact_of(list, p, i, [&](const PairContact& c) {
            fn.push_back(HertzNormal{k_glass.E_star}.evaluate(c.delta, c.R_eff).force);
        });
    const double mean = t.normal_force_sum / static_cast<double>(t.contacts);
    const double weak = static_cast<double>(std::count_if(fn.begin(), fn.end(), [&](double f) { return f < mean; })) /
                        static_cast<double>(fn.size());
    const double f_min = *std::min_element(fn.begin(), fn.end());
    std::printf("[measured] 1 kPa, N = 64: converged %d, P/P_t - 1 = %.2e, phi %.5f, Z' = %.3f, rattlers %.3f, "
                "residual %.2e, %zu contacts, fraction below the mean force %.3f, min f / mean %.3e, max overlap/R "
                "%.2e, %ld FIRE iterations\n",
                int(r.converged), r.pressure / (P_Pa / 29e9) - 1, r.phi, r.Z_without_rattlers, r.rattler_fraction,
                r.residual, fn.size(), weak, f_min / mean, r.max_overlap_ratio, r.fire_iterations);
    CHECK(r.converged);
    CHECK(std::abs(r.pressure / (P_Pa / 29e9) - 1) <= 1e-4);
    CHECK(r.residual <= 1e-9);
    // A rigid frictionless backbone of N' spheres in a periodic box has at least d (N' - 1) contacts
    // (its degrees of freedom less the translations): Z' >= 2d - 2d / N'; just above jamming it is close.
    const double backbone = 64 * (1 - r.rattler_fraction);
    CHECK(r.Z_without_rattlers >= 6.0 - 6.0 / backbone - 1e-12);
    CHECK(r.Z_without_rattlers < 6.6);
    // Most contacts are weak: the force distribution of a marginal packing puts more than half of the
    // contacts below the mean (measured ~0.6), some far below it.
    CHECK(weak > 0.5);
    CHECK(f_min < 0.1 * mean);
    // NVE at the protocol time step (0.04 of the contact time at this pressure) over 40 contact times,
    // with K0 = 1% of E: the weak contacts open and close, Verlet's error must stay O(dt^2).
    const double dt = 0.04 * contact_time(P_Pa);
    const NveResult a = nve(pk, dt, 1000, 0.01), b = nve(pk, dt / 2, 2000, 0.01);
    std::printf("[measured] 1 kPa NVE: max |dE|/K0 = %.3e (dt), %.3e (dt/2), order %.2f, max |P| / P_scale %.2e\n",
                a.max_dE_over_K0, b.max_dE_over_K0, std::log2(a.max_dE_over_K0 / b.max_dE_over_K0),
                a.max_dP / a.p_scale);
    CHECK(a.max_dE_over_K0 < 0.02);
    CHECK(std::log2(a.max_dE_over_K0 / b.max_dE_over_K0) > 1.6);  // 2 expected; 1 would be a first-order bug
    CHECK(a.max_dP / a.p_scale < 1e-10);
}

TEST_CASE("1000 MPa: prepared below the overlap limit, NVE stable and conservative at the benchmark time step") {
    const double P_Pa = 1e9;  // P / G = 0.034: overlaps ~0.12 d, a quarter of a large radius
    const PreparedPacking pk = prepare_one(64, P_Pa, false, 5);
    const PackingReport& r = pk.report;
    std::printf("[measured] 1000 MPa, N = 64: converged %d, P/P_t - 1 = %.2e, phi %.4f, Z %.3f, residual %.2e, "
                "max overlap/R %.4f, %ld FIRE iterations\n",
                int(r.converged), r.pressure / (P_Pa / 29e9) - 1, r.phi, r.Z, r.residual, r.max_overlap_ratio,
                r.fire_iterations);
    CHECK(r.converged);
    CHECK(std::abs(r.pressure / (P_Pa / 29e9) - 1) <= 1e-4);
    CHECK(r.max_overlap_ratio < 0.5);  // Hertz still applies (the force loop's limit)
    const double dt = 0.04 * contact_time(P_Pa);
    const NveResult a = nve(pk, dt, 5000, 0.01), b = nve(pk, dt / 2, 10000, 0.01);
    std::printf("[measured] 1000 MPa NVE: max |dE|/K0 = %.3e (dt), %.3e (dt/2), order %.2f, (E_end - E0)/K0 = "
                "%.2e, max overlap/R %.4f, max |P| / P_scale %.2e\n",
                a.max_dE_over_K0, b.max_dE_over_K0, std::log2(a.max_dE_over_K0 / b.max_dE_over_K0),
                a.end_dE_over_K0, a.max_overlap, a.max_dP / a.p_scale);
    // As at 100 MPa (test_nve_100MPa.cpp): fluctuations below 2% of K0, no drift beyond 1%.
    CHECK(a.max_dE_over_K0 < 0.02);
    CHECK(std::abs(a.end_dE_over_K0) < 0.01);
    CHECK(std::log2(a.max_dE_over_K0 / b.max_dE_over_K0) > 1.6);
    CHECK(a.max_overlap < 0.5);
    CHECK(a.max_dP / a.p_scale < 1e-10);
}
