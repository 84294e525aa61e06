// SLLOD under Lees-Edwards: imposed profile in a dilute gas, co-moving momentum, boundary-straddling pairs.
#include <catch2/catch.hpp>

#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/Sllod.hpp"

using namespace edwards;

TEST_CASE("A dilute undamped gas keeps the imposed linear profile and its co-moving momentum") {
    // Non-interacting gas (radii tiny): peculiar velocities only feel the SLLOD term, whose
    // effect on the mean vanishes when the mean peculiar c_y is zero; the lab profile stays u = rate y.
    const double L = 10.0, rate = 0.05;
    LeesEdwardsBox box(L, rate);
    Particles p;
    Random rng(2);
    for (int i = 0; i < 400; ++i) {
        p.add(Vec3(rng.uniform(0, L), rng.uniform(0, L), rng.uniform(0, L)), 1e-3, 1.0, 0);
        p.v.back() = 0.01 * Vec3(rng.normal(), rng.normal(), rng.normal());
    }
    Vec3 mean = p.momentum() / p.size();
    for (auto& v : p.v) v -= mean;  // zero total peculiar momentum
    ForceField<DampedContact, LeesEdwardsBox> ff(DampedContact{HertzNormal{1.25}, ViscousDamping{0.5, 0}}, 0.1);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    const Vec3 P0 = p.momentum();
    for (int k = 0; k < 2000; ++k) sllod_step(p, box, ff, 0.05);
    // Co-moving momentum: dP/dt = -rate P_y e_x with P_y = 0 stays zero (round-off scale).
    CHECK((p.momentum() - P0).norm() < 1e-12 * p.size());
    // Lab velocity profile: fit v_lab,x = c_x + rate * y (y wrapped into the box).
    double sy = 0, sv = 0, syy = 0, syv = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 x = p.x[i];
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        box.wrap(x, img);
        const double vlab = p.v[i].x() + rate * x.y();
        sy += x.y(); sv += vlab; syy += x.y() * x.y(); syv += x.y() * vlab;
    }
    const double n = static_cast<double>(p.size());
    const double slope = (n * syv - sy * sv) / (n * syy - sy * sy);
    // Thermal scatter 0.01 over 400 particles: slope error ~ 0.01 / (sqrt(400) * L / sqrt(12)) ~ 2e-4.
    CHECK(slope == Approx(rate).margin(1e-3));
}

TEST_CASE("A contact pair straddling the sheared boundary feels the same force as in the bulk") {
    const double L = 6.0, rate = 0.02;
    LeesEdwardsBox box(L, rate);
    box.set_strain(0.4321);  // offset 2.5926
    const DampedContact model{HertzNormal{1.25}, ViscousDamping{0.3, 0}};
    const Vec3 dr(0.31, 0.72, -0.25);  // separation, |dr| = 0.82 < 0.909
    const Vec3 ci(0.003, -0.001, 0.002), cj(-0.002, 0.004, 0.0);
    auto force_on_i = [&](const Vec3& xj) {
        Particles p;
        p.add(xj + dr, 0.5, 1.0, 0);
        p.add(xj, 0.409, 0.55, 1);
        p.v[0] = ci;
        p.v[1] = cj;
        ForceField<DampedContact, LeesEdwardsBox> ff(model, 0.1);
        ff.update(p, box);
        const auto t = ff.compute(p, box, 0.0);
        REQUIRE(t.contacts == 1);
        return Vec3(p.f[0]);
    };
    const Vec3 bulk = force_on_i(Vec3(3.0, 2.0, 3.0));
    // j just below the top face: i's image sits across the boundary, shifted by the offset.
    const Vec3 across = force_on_i(Vec3(5.8, L - 0.3, 0.1));
    CHECK((bulk - across).norm() <= 1e-12 * bulk.norm());
}
