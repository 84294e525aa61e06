// The hard cases of storage and refusal: frictionless models allocate no frictional state; coincident
// particles, overlaps beyond the limit (to the ulp) and non-finite states stop the run, naming what went wrong.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "HardCases.hpp"
#include "edwards/sampler/JammedEnergy.hpp"

using namespace edwards;
using namespace edwards::test;

// ---------------------------------------------------------------- (a) storage

TEST_CASE("Frictionless models allocate no spins, torques or contact history, frictional ones do") {
    const PreparedPacking smooth = prepare_one(64, 1e7, false, 3);
    Particles p = smooth.particles;
    PeriodicBox box = smooth.box;
    CHECK_FALSE(p.rotational());
    CHECK(p.omega.size() == 0);
    CHECK(p.torque.size() == 0);

    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    const ForceTotals t = ff.compute(p, box, 0.0);
    CHECK(t.contacts > 0);
    CHECK(ff.list().pair_count() > 0);
    CHECK(ff.history().size() == 0);
    CHECK(p.omega.size() == 0);
    CHECK(p.torque.size() == 0);
    // A few steps (and a forced rebuild) do not create any either.
    const double dt = 0.04 * hertz_contact_time(1e7 / 29e9, 0.5, sphere_volume(0.5), k_glass.E_star);
    for (int s = 0; s < 10; ++s) verlet_step(p, box, ff, dt);
    ff.list().invalidate();
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    CHECK(ff.history().size() == 0);
    CHECK(p.omega.size() == 0);
    CHECK(p.torque.size() == 0);

    // The same packing under the frictional law: spins allocated, one spring per listed pair.
    Particles q = smooth.particles;
    q.enable_rotation();
    CHECK(q.rotational());
    CHECK(q.omega.size() == q.size());
    CHECK(q.torque.size() == q.size());
    ForceField<FrictionalContact, PeriodicBox> fff(frictional_model(), 0.1);
    fff.update(q, box);
    fff.compute(q, box, 0.0);
    CHECK(fff.history().size() == fff.list().pair_count());
    for (int s = 0; s < 10; ++s) verlet_step(q, box, fff, dt);
    fff.list().invalidate();
    fff.update(q, box);
    fff.compute(q, box, dt);
    CHECK(fff.history().size() == fff.list().pair_count());

    // The frictional prepare protocol returns particles with spins.
    const PreparedPacking rough = prepare_one(32, 1e7, true, 3);
    CHECK(rough.particles.rotational());
    CHECK(rough.particles.omega.size() == rough.particles.size());
    CHECK(rough.particles.torque.size() == rough.particles.size());
}

// ---------------------------------------------------------------- (b) refused input

TEST_CASE("Coincident particles and overlaps beyond the limit are refused, naming both ids") {
    PeriodicBox box(1.0);
    const Particles base = sparse_set(box);
    // Sanity: the well separated set is accepted.
    CHECK(physics_error_of(frictionless_model(), base, box).empty());

    SECTION("two coincident particles (frictionless and frictional)") {
        Particles p = base;
        p.x[4] = p.x[1];
        const std::string msg = physics_error_of(frictionless_model(), p, box);
        INFO(msg);
        REQUIRE_FALSE(msg.empty());
        CHECK(names_pair(msg, p.id[1], p.id[4]));
        Particles q = p;
        q.enable_rotation();
        const std::string msg2 = physics_error_of(frictional_model(), q, box);
        INFO(msg2);
        REQUIRE_FALSE(msg2.empty());
        CHECK(names_pair(msg2, q.id[1], q.id[4]));
    }
    SECTION("overlap beyond the default limit of 0.5 of the smaller radius") {
        Particles p = base;
        // Particles 0 (R = 0.5) and 1 (r = 0.409): delta = 0.6 r.
        const double d = 0.5 + 0.409 - 0.6 * 0.409;
        p.x[1] = p.x[0] + Vec3(d, 0, 0);
        const std::string msg = physics_error_of(frictionless_model(), p, box);
        INFO(msg);
        REQUIRE_FALSE(msg.empty());
        CHECK(names_pair(msg, p.id[0], p.id[1]));
        CHECK(msg.find("limit 0.5") != std::string::npos);
        // Accepted with a larger limit, and below the default limit.
        CHECK(physics_error_of(frictionless_model(), p, box, 0.7).empty());
        p.x[1] = p.x[0] + Vec3(0.5 + 0.409 - 0.45 * 0.409, 0, 0);
        CHECK(physics_error_of(frictionless_model(), p, box).empty());
    }
    SECTION("overlap across a periodic face") {
        Particles p = base;
        p.x[1] = Vec3(5.9, 0.5, 0.5);  // 0.6 from particle 0 through the x face
        const std::string msg = physics_error_of(frictionless_model(), p, box);
        INFO(msg);
        REQUIRE_FALSE(msg.empty());
        CHECK(names_pair(msg, p.id[0], p.id[1]));
    }
    SECTION("coincident particles with a third one near them") {
        // Particle 2 touches neither but sits within the skin of particle 0 and in the
        // same cell, so it is listed among 0's partners ahead of particle 4; the message
        // must still name the coincident pair (0, 4), not (0, 2).
        Particles p = base;
        p.x[0] = Vec3(0.1, 0.1, 0.1);
        p.x[2] = Vec3(0.7, 0.7, 0.7);  // gap 1.039 - 1 = 0.039 < skin 0.1
        p.x[4] = p.x[0];
        const std::string msg = physics_error_of(frictionless_model(), p, box);
        INFO(msg);
        REQUIRE_FALSE(msg.empty());
        CHECK(msg.find("id " + std::to_string(p.id[0])) != std::string::npos);
        // The cold-path search looks for pairs beyond the overlap limit first, so the coincident
        // pair is named, not a non-touching neighbour of one of its particles (an earlier bug).
        CHECK(names_pair(msg, p.id[0], p.id[4]));
    }
}

// ---------------------------------------------------------------- non-finite state

TEST_CASE("A non-finite velocity in a contact stops the run") {
    PeriodicBox box(1.0);
    Particles base = sparse_set(box);
    base.x[1] = base.x[0] + Vec3(0.5 + 0.409 - 0.05, 0, 0);  // a small contact (0, 1)
    base.v[1] = Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    auto throws = [&](auto model, bool rotation, bool virial) {
        Particles p = base;
        if (rotation) p.enable_rotation();
        ForceField<decltype(model), PeriodicBox> ff(model, 0.1);
        ff.update(p, box);
        try {
            ff.compute(p, box, 0.01, virial);
        } catch (const PhysicsError&) {
            return true;
        }
        return false;
    };
    // Frictional law: the NaN reaches the tangential force and the virial.
    CHECK(throws(frictional_model(), true, true));
    // With the virial off (verlet_step/sllod_step with observe = false) a NaN force is still
    // detected (a running sum of the pair forces), and the damping clamp lets a NaN through.
    CHECK(throws(frictional_model(), true, false));
    const DampedContact damped{HertzNormal{k_glass.E_star}, ViscousDamping{1.0, 1.0}};
    CHECK(throws(damped, false, true));
}

TEST_CASE("A sampler driven past the overlap limit stops, naming the job, the step and the temperatures") {
    // 100 MPa and T_aux = 1e-2 G d^3 (thermal forces far above the contact forces): the first few
    // steps push a pair past half the smaller radius, where Hertz no longer holds. Found on the seed's
    // A point at 100 MPa (T* = 40 E_prep): the run must stop there, not go on with a meaningless force.
    Scene s = Scene::from_string(R"(
protocol = "anneal"
seed = 4
[prepare]
n = 32
pressure_MPa = 100
[anneal]
energy_unit = "G_d3"
replicas = 1
threads = 1
[anneal.trunk]
T_star = 1e3
T_aux = 1e-2
[anneal.trunk.equilibrate]
steps = 2000
[anneal.branches.path1.cool]
steps = 1000
T_aux = 1e-12
)", "hot");
    s.get_string("protocol", std::nullopt);
    const AnnealScene a = read_anneal_scene(s);
    s.finish();
    try {
        run_anneal(a.config);
        FAIL("no PhysicsError");
    } catch (const PhysicsError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK_THAT(what, Catch::StartsWith("anneal job 'trunk_r0', in step "));
        CHECK_THAT(what, Catch::Contains(" of 2000 (T* = "));  // the trunk's length
        CHECK_THAT(what, Catch::Contains("T* = 1000, T_aux = 0.01 G d^3"));
        CHECK_THAT(what, Catch::Contains("of the smaller radius (limit 0.5)"));
    }
}

// ---------------------------------------------------------------- exactly at the refuse limit

namespace {

/// delta / min(R_i, R_j) of particles 0 and 1 as the force pass forms it ((x_i - x_j) - shift, then
/// R_i + R_j - sqrt(|dr|^2), divided by the smaller radius).
double overlap_ratio_01(const Particles& p) {
    const Vec3 dr = p.x[1] - p.x[0];
    return (p.radius[0] + p.radius[1] - std::sqrt(dr.squaredNorm())) / std::min(p.radius[0], p.radius[1]);
}

/// The largest separation along x (moved one ulp at a time) whose overlap ratio is above `limit`:
/// at it the pair is one ulp beyond the limit, one ulp further out it is at or below it.
Particles one_ulp_beyond(Particles p, double limit) {
    const double r_small = std::min(p.radius[0], p.radius[1]);
    p.x[1] = p.x[0] + Vec3(p.radius[0] + p.radius[1] - limit * r_small, 0, 0);
    while (overlap_ratio_01(p) <= limit) p.x[1].x() = std::nextafter(p.x[1].x(), -1.0);
    for (;;) {
        Particles q = p;
        q.x[1].x() = std::nextafter(q.x[1].x(), 1e9);
        if (overlap_ratio_01(q) <= limit) break;
        p = q;
    }
    return p;
}

}  // namespace

TEST_CASE("Overlaps exactly at the refuse limit: accepted with the Hertz force, one ulp beyond refused") {
    // The hot force loop and the cold path that names the pair compute the ratio separately; if they
    // rounded differently, a pair one ulp beyond the limit would be refused by the first and not found
    // by the second ("no single pair identified"), or a pair at the limit refused. Both the default
    // limit (0.5) and set_overlap_limit values, for ForceField and for the sampler's JammedEnergy.
    PeriodicBox box(1.0);
    const Particles base = sparse_set(box);
    const HertzNormal law{k_glass.E_star};
    for (double limit : {0.5, 0.3, 0.05}) {
        const Particles beyond = one_ulp_beyond(base, limit);
        Particles at = beyond;
        at.x[1].x() = std::nextafter(at.x[1].x(), 1e9);
        INFO("limit " << limit << ": ratio at " << overlap_ratio_01(at) << ", beyond " << overlap_ratio_01(beyond));
        REQUIRE(overlap_ratio_01(at) <= limit);
        REQUIRE(overlap_ratio_01(beyond) > limit);
        const double lim_arg = limit == 0.5 ? -1 : limit;  // -1: the default limit, not set
        // At the limit: accepted, and the force is Hertz's (4/3) E* sqrt(R*) delta^{3/2} to round-off.
        CHECK(physics_error_of(frictionless_model(), at, box, lim_arg).empty());
        {
            Particles p = at;
            ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
            if (lim_arg > 0) ff.set_overlap_limit(limit);
            ff.update(p, box);
            const ForceTotals t = ff.compute(p, box, 0.0);
            const double delta = overlap_ratio_01(at) * std::min(at.radius[0], at.radius[1]);
            const double R_eff = effective_radius(at.radius[0], at.radius[1]);
            const double F_hertz = 4.0 / 3.0 * law.E_star * std::sqrt(R_eff) * std::pow(delta, 1.5);
            CHECK(t.contacts == 1);
            CHECK(t.max_overlap_ratio == overlap_ratio_01(at));
            CHECK(p.f[1].norm() == Approx(F_hertz).epsilon(1e-13));
            CHECK((p.f[0] + p.f[1]).norm() == 0.0);
        }
        // One ulp beyond: refused, naming both ids and the limit.
        const std::string msg = physics_error_of(frictionless_model(), beyond, box, lim_arg);
        INFO(msg);
        REQUIRE_FALSE(msg.empty());
        CHECK(names_pair(msg, beyond.id[0], beyond.id[1]));
        CHECK_THAT(msg, Catch::Contains(fmt::format("(limit {})", limit)));
        // The same two states in the sampler's energy.
        JammedEnergy<PeriodicBox> je(law, 1.0, 0.1);
        je.set_overlap_limit(limit);
        Particles p = at;
        je.update(p, box);
        CHECK_NOTHROW(je.forces(p));
        Particles q = beyond;
        je.list().invalidate();
        je.update(q, box);
        try {
            je.forces(q);
            FAIL("JammedEnergy accepted a pair one ulp beyond the limit");
        } catch (const PhysicsError& e) {
            const std::string what = e.what();
            INFO(what);
            CHECK(names_pair(what, q.id[0], q.id[1]));
            CHECK_THAT(what, Catch::StartsWith("JammedEnergy: pair"));
        }
    }
}
