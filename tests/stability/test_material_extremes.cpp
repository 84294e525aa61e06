// The hard cases of the material: a size ratio of 10 (material.radius_ratio = 0.1) and a Poisson ratio
// of 0.49 (near the incompressible limit 0.5). Packings are prepared, force balanced and stable under
// NVE at the shear protocol's time step (a shear time step too long for two small spheres is refused);
// the values outside the allowed ranges are refused by name.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "HardCases.hpp"
#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/Shear.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

/// max |E - E0| / K0 of an NVE run of `steps` steps of dt (kinetic energy K0 = 1% of the packing's E).
template <class Model>
double nve_energy_error(const PreparedPacking& pk, const Model& model, double dt, long steps, double* K0_out = nullptr) {
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    ForceField<Model, PeriodicBox> ff(model, 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    give_random_velocities(p, 0.01 * t.energy, 3);
    const double K0 = p.kinetic_energy();
    const double E0 = K0 + t.energy + t.tangential_energy;
    double worst = 0;
    for (long s = 0; s < steps; ++s) {
        t = verlet_step(p, box, ff, dt);
        worst = std::max(worst, std::abs(p.kinetic_energy() + t.energy + t.tangential_energy - E0));
    }
    REQUIRE(all_finite(p));
    if (K0_out) *K0_out = K0;
    return worst / K0;
}

}  // namespace

TEST_CASE("Size ratio 10 (radius_ratio = 0.1): prepared, force balanced, NVE stable at the shear time step") {
    Material m;
    m.radius_ratio = 0.1;
    const PreparedPacking pk = prepare_one(64, 1e7, false, 5, m);
    const PackingReport& r = pk.report;
    std::printf("[measured] radius_ratio 0.1, N = 64, 10 MPa: converged %d, P/P_t - 1 = %.2e, phi %.4f, Z %.3f, "
                "rattlers %.3f, residual %.2e, %ld FIRE iterations, %.2f s\n",
                int(r.converged), r.pressure / (1e7 / 29e9) - 1, r.phi, r.Z, r.rattler_fraction, r.residual,
                r.fire_iterations, r.wall_seconds);
    const ReducedElastic el(m.poisson_ratio);
    const double tc = hertz_contact_time(1e7 / 29e9, 0.5, sphere_volume(0.5), el.E_star);
    const double dt = ShearConfig{}.dt_fraction * tc;
    double K0 = 0;
    const double e1 = nve_energy_error(pk, frictionless_model(), dt, 4000, &K0);
    const double e2 = nve_energy_error(pk, frictionless_model(), dt / 2, 8000);
    std::printf("[measured] radius_ratio 0.1 NVE: max |dE|/K0 = %.3e (dt = %.3g), %.3e (dt/2), order %.2f\n", e1, dt,
                e2, std::log2(e1 / e2));
    CHECK(r.converged);
    CHECK(std::abs(r.pressure / (1e7 / 29e9) - 1) <= 1e-4);
    CHECK(r.residual <= 1e-9);
    CHECK(all_finite(pk.particles));
    // The small spheres (1e-3 of a large one's volume) all rattle in the large spheres' network here.
    CHECK(r.rattler_fraction >= 0.45);
    CHECK(e1 < 0.02);                               // as at 100 MPa: fluctuations below 2% of K0
    CHECK(std::log2(e1 / e2) == Approx(2.0).margin(0.2));  // Verlet's O(dt^2)

    // Small spheres only (small_fraction = 1): every contact is small-small, whose contact time at a
    // pressure is radius_ratio times the large spheres' (t_c ~ sqrt(m / k_n) ~ R at fixed P).
    PrepareConfig c;
    c.material = m;
    c.n = 64;
    c.small_fraction = 1.0;
    c.pressures_Pa = {1e7};
    c.seed = 5;
    const auto small = run_prepare(c);
    const PackingReport& rs = small[0].report;
    std::printf("[measured] radius_ratio 0.1, small spheres only: converged %d, P/P_t - 1 = %.2e, phi %.4f, Z %.3f, "
                "residual %.2e, %ld FIRE iterations, %.2f s\n",
                int(rs.converged), rs.pressure / (1e7 / 29e9) - 1, rs.phi, rs.Z, rs.residual, rs.fire_iterations,
                rs.wall_seconds);
    CHECK(rs.converged);
    CHECK(rs.residual <= 1e-9);
    CHECK(rs.rattler_fraction < 0.2);  // now the small spheres carry the load
    // At the default dt_fraction (0.04 of the large spheres' contact time, 0.4 of the small spheres')
    // the stiffest modes have omega dt > 2 and velocity Verlet blows up within a few hundred steps
    // (measured: a pair beyond the overlap limit). A shear scene with it is therefore refused, naming
    // the key and the bound 0.2 radius_ratio; at dt_fraction = 0.004 (0.04 of the small spheres'
    // contact time) NVE conserves energy as a packing of large spheres does at 0.04.
    bool blew_up = false;
    try {
        nve_energy_error(small[0], frictionless_model(), dt, 4000);
    } catch (const PhysicsError&) {
        blew_up = true;
    }
    CHECK(blew_up);
    Scene scene = Scene::from_string("protocol = \"shear\"\n[material]\nradius_ratio = 0.1\n", "ratio10.toml");
    try {
        read_shear_config(scene, "shear.", ShearConfig{});
        FAIL("a shear scene at radius_ratio 0.1 with dt_fraction 0.04 was accepted");
    } catch (const InputError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK_THAT(what, Catch::Contains("'shear.dt_fraction' = 0.04 is 0.4 of the contact time of two small spheres"));
        CHECK_THAT(what, Catch::Contains("shear.dt_fraction <= 0.02"));
        CHECK_THAT(what, Catch::Contains("ratio10.toml"));
    }
    Scene ok = Scene::from_string("protocol = \"shear\"\n[material]\nradius_ratio = 0.1\n[shear]\ndt_fraction = 0.004\n",
                                  "ratio10.toml");
    CHECK(read_shear_config(ok, "shear.", ShearConfig{}).dt_fraction == 0.004);
    const double es1 = nve_energy_error(small[0], frictionless_model(), 0.1 * dt, 4000);
    const double es2 = nve_energy_error(small[0], frictionless_model(), 0.05 * dt, 8000);
    std::printf("[measured] radius_ratio 0.1 small only NVE: blew up at dt = %.3g: %d; max |dE|/K0 = %.3e (dt/10), "
                "%.3e (dt/20), order %.2f\n",
                dt, int(blew_up), es1, es2, std::log2(es1 / es2));
    CHECK(es1 < 0.02);
    CHECK(std::log2(es1 / es2) == Approx(2.0).margin(0.2));
}

TEST_CASE("Poisson ratio 0.49: E* and G* as Hertz-Mindlin gives them, prepared packings, damped NVE only dissipates") {
    Material m;
    m.poisson_ratio = 0.49;
    const ReducedElastic el(m.poisson_ratio);
    // E* = G / (1 - nu) and G* = G / (2 (2 - nu)) for identical grains; k_t / k_n = 4 G* / E* =
    // 2 (1 - nu) / (2 - nu) = 0.6755 (0.889 at nu = 0.2).
    CHECK(el.E_star == Approx(1.0 / 0.51).epsilon(1e-15));
    CHECK(el.G_star == Approx(1.0 / (2 * 1.51)).epsilon(1e-15));
    CHECK(4 * el.G_star / el.E_star == Approx(2 * 0.51 / 1.51).epsilon(1e-14));
    const PreparedPacking smooth = prepare_one(64, 1e7, false, 4, m);
    const PreparedPacking rough = prepare_one(64, 1e7, true, 4, m);
    for (const PreparedPacking* pk : {&smooth, &rough}) {
        const PackingReport& r = pk->report;
        std::printf("[measured] nu = 0.49, %s: converged %d, P/P_t - 1 = %.2e, phi %.4f, Z %.3f, residual %.2e, "
                    "max overlap/R %.4f\n",
                    pk == &smooth ? "frictionless" : "frictional", int(r.converged), r.pressure / (1e7 / 29e9) - 1,
                    r.phi, r.Z, r.residual, r.max_overlap_ratio);
        CHECK(r.converged);
        CHECK(std::abs(r.pressure / (1e7 / 29e9) - 1) <= 1e-4);
        CHECK(all_finite(pk->particles));
    }
    // Damped Hertz-Mindlin NVE from the frictional packing at the shear time step: the mechanical
    // energy E + tangential springs + K never grows beyond integration noise, and it dissipates.
    const double gamma = damping_from_restitution(0.5);
    const FrictionalContact model{HertzNormal{el.E_star}, ViscousDamping{gamma, gamma},
                                  MindlinTangential{el.G_star, 0.3}};
    Particles p = rough.particles;
    PeriodicBox box = rough.box;
    ForceField<FrictionalContact, PeriodicBox> ff(model, 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    give_random_velocities(p, 0.01 * t.energy, 19);
    const double K0 = p.kinetic_energy(), E0 = K0 + t.energy + t.tangential_energy;
    const double dt = ShearConfig{}.dt_fraction * hertz_contact_time(1e7 / 29e9, 0.5, sphere_volume(0.5), el.E_star);
    double E_min = E0, rise = 0, E = E0, K_max = K0;
    for (int s = 0; s < 10000; ++s) {
        t = verlet_step(p, box, ff, dt);
        const double K = p.kinetic_energy();
        E = K + t.energy + t.tangential_energy;
        E_min = std::min(E_min, E);
        rise = std::max(rise, E - E_min);
        K_max = std::max(K_max, K);
    }
    std::printf("[measured] nu = 0.49 damped NVE: (E_end - E0) / K0 = %.4f, K_max / K0 = %.3f, largest rise over an "
                "earlier minimum / K_max = %.2e, K_end / K0 = %.2e\n",
                (E - E0) / K0, K_max / K0, rise / K_max, p.kinetic_energy() / K0);
    CHECK(all_finite(p));
    CHECK(E < E0);
    // The fresh springs start at zero, so the packing relaxes (E drops by several K0) while it damps;
    // velocity Verlet's energy fluctuates by ~(omega dt)^2 / 8 = 2e-3 of the kinetic energy at
    // omega dt = 0.04 pi, so a rise over an earlier minimum below 1% of K_max is integration noise,
    // while an energy-creating tangential law (springs not rotated or not capped) gives O(1).
    CHECK(rise / K_max < 1e-2);
}

TEST_CASE("Material keys at and beyond their limits are refused, naming the key and the allowed range") {
    auto refused = [](const std::string& key_value) {
        Scene s = Scene::from_string("protocol = \"prepare\"\n[material]\n" + key_value + "\n", "material.toml");
        try {
            read_material(s);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    const std::string nu = refused("poisson_ratio = 0.5");  // the range (-1, 0.5) is open: incompressible refused
    INFO(nu);
    CHECK_THAT(nu, Catch::Contains("material.poisson_ratio") && Catch::Contains("0.5"));
    const std::string rr = refused("radius_ratio = 0.0");
    INFO(rr);
    CHECK_THAT(rr, Catch::Contains("material.radius_ratio") && Catch::Contains("(0, 1]"));
    CHECK(refused("poisson_ratio = 0.49").empty());
    CHECK(refused("radius_ratio = 0.1").empty());
    Material m;
    m.poisson_ratio = 0.5;
    CHECK_THROWS_WITH(m.validate(), Catch::Contains("poisson_ratio must be in (-1, 0.5), got 0.5"));
}
