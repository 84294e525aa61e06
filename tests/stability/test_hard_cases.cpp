// The hard cases: storage of frictionless models, refused overlaps, 100 MPa NVE stability, long Lees-Edwards
// strains, a sampler driven past the Hertz overlap limit.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/Prepare.hpp"

using namespace edwards;

namespace {

const ReducedElastic k_glass(0.2);  // the default material (nu = 0.2), reduced units

PreparedPacking prepare_one(std::size_t n, double P_Pa, bool frictional, std::uint64_t seed) {
    PrepareConfig c;
    c.n = n;
    c.pressures_Pa = {P_Pa};
    c.frictional = frictional;
    c.seed = seed;
    auto out = run_prepare(c);
    REQUIRE(out.size() == 1);
    REQUIRE(out[0].report.converged);
    return out[0];
}

FrictionlessContact frictionless_model() { return FrictionlessContact{HertzNormal{k_glass.E_star}}; }

FrictionalContact frictional_model() {
    const double gamma = damping_from_restitution(0.5);
    return FrictionalContact{HertzNormal{k_glass.E_star}, ViscousDamping{gamma, gamma},
                             MindlinTangential{k_glass.G_star, 0.3}};
}

/// Random velocities (and spins, if allocated) with zero total momentum, scaled so
/// that the kinetic energy is `kinetic` [G d^3].
void give_random_velocities(Particles& p, double kinetic, std::uint64_t seed) {
    Random rng(seed);
    for (auto& v : p.v) v = Vec3(rng.normal(), rng.normal(), rng.normal());
    for (auto& w : p.omega) w = Vec3(rng.normal(), rng.normal(), rng.normal());
    double M = 0;
    for (double m : p.mass) M += m;
    const Vec3 vcm = p.momentum() / M;
    for (auto& v : p.v) v -= vcm;
    const double s = std::sqrt(kinetic / p.kinetic_energy());
    for (auto& v : p.v) v *= s;
    for (auto& w : p.omega) w *= s;
}

double max_force_norm(const Particles& p) {
    double m = 0;
    for (const auto& f : p.f) m = std::max(m, f.norm());
    return m;
}

bool all_finite(const Particles& p) {
    for (const auto& f : p.f)
        if (!f.allFinite()) return false;
    for (const auto& t : p.torque)
        if (!t.allFinite()) return false;
    return true;
}

/// A handful of well separated spheres in a periodic box (ids deliberately differ from indices).
Particles sparse_set(PeriodicBox& box) {
    box = PeriodicBox(6.0);
    Particles p;
    const double R = 0.5, r = 0.409;
    p.add(Vec3(0.5, 0.5, 0.5), R, sphere_volume(R), 0);
    p.add(Vec3(2.0, 0.5, 0.5), r, sphere_volume(r), 1);
    p.add(Vec3(0.5, 3.0, 0.5), R, sphere_volume(R), 0);
    p.add(Vec3(4.0, 4.0, 4.0), r, sphere_volume(r), 1);
    p.add(Vec3(3.0, 1.5, 4.5), R, sphere_volume(R), 0);
    p.add(Vec3(1.0, 4.5, 2.5), r, sphere_volume(r), 1);
    for (std::size_t k = 0; k < p.size(); ++k) p.id[k] = 100 + 7 * static_cast<std::int64_t>(k);
    return p;
}

/// Runs update + compute and returns the PhysicsError message ("" if none was thrown).
template <class Model>
std::string physics_error_of(const Model& model, Particles p, const PeriodicBox& box, double limit = -1) {
    ForceField<Model, PeriodicBox> ff(model, 0.1);
    if (limit > 0) ff.set_overlap_limit(limit);
    ff.update(p, box);
    try {
        ff.compute(p, box, 0.0);
    } catch (const PhysicsError& e) {
        return e.what();
    }
    return "";
}

bool names_pair(const std::string& msg, std::int64_t a, std::int64_t b) {
    const std::string sa = "id " + std::to_string(a), sb = "id " + std::to_string(b);
    return msg.find(sa) != std::string::npos && msg.find(sb) != std::string::npos;
}

}  // namespace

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

// ---------------------------------------------------------------- (d) long Lees-Edwards strain

TEST_CASE("Lees-Edwards strain to 1e3: forces from the maintained list equal those from a fresh list") {
    const PreparedPacking pk = prepare_one(64, 1e7, false, 7);
    const Vec3 L = pk.box.lengths();
    LeesEdwardsBox box(L, 0.0);
    Particles p = pk.particles;

    // Affine motion only: after a strain of order 1 the packing is a strongly overlapping
    // arrangement; that is fine for bookkeeping, so the overlap limit is lifted.
    const double no_limit = std::numeric_limits<double>::max();
    ForceField<FrictionlessContact, LeesEdwardsBox> kept(frictionless_model(), 0.1);
    kept.set_overlap_limit(no_limit);
    ForceField<FrictionlessContact, LeesEdwardsBox> fresh(frictionless_model(), 0.1);
    fresh.set_overlap_limit(no_limit);

    const double d_gamma = 0.01;
    const long steps = 100000;  // strain 1e3
    const double dt = 1.0;
    box.set_shear_rate(d_gamma / dt);

    double worst_rel = 0, worst_energy_rel = 0;
    long compared = 0, compared_after_wrap = 0, contact_mismatch = 0;
    auto compare = [&](bool after_wrap) {
        const ForceTotals a = kept.compute(p, box, 0.0);
        Particles q = p;
        fresh.list().invalidate();
        fresh.update(q, box);
        const ForceTotals b = fresh.compute(q, box, 0.0);
        const double scale = std::max(max_force_norm(q), std::numeric_limits<double>::min());
        double dev = 0;
        for (std::size_t i = 0; i < p.size(); ++i) dev = std::max(dev, (p.f[i] - q.f[i]).norm());
        worst_rel = std::max(worst_rel, dev / scale);
        worst_energy_rel =
            std::max(worst_energy_rel, std::abs(a.energy - b.energy) / std::max(b.energy, 1e-300));
        if (a.contacts != b.contacts) ++contact_mismatch;
        ++compared;
        if (after_wrap) ++compared_after_wrap;
    };

    kept.update(p, box);
    compare(false);
    int since_wrap = 100;  // steps since the offset last wrapped
    for (long s = 1; s <= steps; ++s) {
        const double old_offset = box.offset();
        if (s <= steps / 2) {
            box.advance(dt);
        } else {
            box.set_strain(static_cast<double>(s) * d_gamma);  // the second half by set_strain
        }
        for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += d_gamma * p.x[i].y();
        kept.update(p, box);
        if (box.offset() < old_offset)
            since_wrap = 0;
        else
            ++since_wrap;
        const bool just_wrapped = since_wrap <= 2;
        if (just_wrapped || s % 500 == 0)
            compare(just_wrapped);
        else
            kept.compute(p, box, 0.0);
    }
    // Also strains set directly just past a wrap (offset a few ulps above 0).
    for (double k : {1.0, 10.0, 999.0, 1000.0}) {
        const double gamma = k * L.x() / L.y();
        for (double eps : {1e-12, 1e-9, 1e-3}) {
            const double before = box.strain();
            box.set_strain(gamma + eps);
            for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += (box.strain() - before) * p.x[i].y();
            kept.update(p, box);
            compare(true);
        }
    }
    std::printf(
        "[measured] Lees-Edwards to strain %.6g (offset %.6g of Lx = %.6g): %ld comparisons (%ld just past a "
        "wrap), max |F_kept - F_fresh| / max |F| = %.3e, max energy rel. diff = %.3e, contact-count "
        "mismatches %ld, list builds %zu\n",
        box.strain(), box.offset(), L.x(), compared, compared_after_wrap, worst_rel, worst_energy_rel,
        contact_mismatch, kept.list().builds());
    CHECK(box.strain() > 999.0);
    CHECK(compared_after_wrap > 100);
    CHECK(contact_mismatch == 0);
    CHECK(worst_rel < 1e-12);
    CHECK(worst_energy_rel < 1e-12);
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
