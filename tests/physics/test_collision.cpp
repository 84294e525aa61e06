// Two-sphere head-on collisions: Hertz contact duration, elastic reversal, restitution of ViscousDamping.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"

using namespace edwards;

namespace {

const double E_star = ReducedElastic(0.2).E_star;

struct Collision {
    double duration = -1;    ///< contact duration, interpolated between steps [t0]
    double t_c = 0;          ///< hertz_collision_time for the impact [t0]
    double vn_in = 0;        ///< normal relative velocity before contact (< 0)
    double vn_out = 0;       ///< normal relative velocity after contact (> 0)
    double max_overlap = 0;  ///< largest delta seen [d_L]
};

/// Head-on collision along an oblique line (1, 2, 2)/3 in a box much larger
/// than the pair, in the centre-of-mass frame, with dt = t_c / steps_per_tc.
/// The initial gap is a non-integer number of steps of travel so that contact
/// starts between two steps (the interpolation is then actually exercised).
template <class Model>
Collision collide(const Model& model, double Ri, double Rj, double v, double steps_per_tc) {
    const double mi = sphere_volume(Ri), mj = sphere_volume(Rj);
    Collision c;
    c.t_c = hertz_collision_time(effective_mass(mi, mj), effective_radius(Ri, Rj), E_star, v);
    const double dt = c.t_c / steps_per_tc;
    const Vec3 u = Vec3(1, 2, 2) / 3.0;
    const double L = 20;
    PeriodicBox box(L);
    const Vec3 centre = Vec3::Constant(0.5 * L);
    const double gap = 10.37 * v * dt;
    Particles p;
    p.add(centre - 0.5 * (Ri + Rj + gap) * u, Ri, mi, 0);
    p.add(centre + 0.5 * (Ri + Rj + gap) * u, Rj, mj, 1);
    p.v[0] = v * mj / (mi + mj) * u;
    p.v[1] = -v * mi / (mi + mj) * u;

    ForceField<Model, PeriodicBox> ff(model, 0.2);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    auto overlap = [&] { return Ri + Rj - box.minimum_image(p.x[0] - p.x[1]).norm(); };
    auto normal_velocity = [&] {
        const Vec3 n = box.minimum_image(p.x[0] - p.x[1]).normalized();
        return (p.v[0] - p.v[1]).dot(n);
    };
    c.vn_in = normal_velocity();
    double d_prev = overlap(), t_start = -1;
    const long max_steps = static_cast<long>(20 * steps_per_tc);
    for (long k = 1; k <= max_steps; ++k) {
        verlet_step(p, box, ff, dt);
        const double d = overlap();
        c.max_overlap = std::max(c.max_overlap, d);
        if (t_start < 0 && d_prev <= 0 && d > 0) t_start = (k - 1) * dt + dt * (-d_prev) / (d - d_prev);
        if (t_start >= 0 && d_prev > 0 && d <= 0) {
            c.duration = (k - 1) * dt + dt * d_prev / (d_prev - d) - t_start;
            break;
        }
        d_prev = d;
    }
    verlet_step(p, box, ff, dt);  // one free step: forces are zero again
    c.vn_out = normal_velocity();
    return c;
}

struct PairRadii {
    double Ri, Rj;
};
const PairRadii pairs[] = {{0.5, 0.5}, {0.409, 0.409}, {0.5, 0.409}};
const double speeds[] = {1e-3, 1e-2, 5e-2};  // reduced units of sqrt(G / rho): ~3, 30, 170 m/s for glass

}  // namespace

TEST_CASE("Hertz collision: contact duration equals 2.868 (m*^2 / (R* E*^2 v))^(1/5)") {
    // 0.5%: the brief's bound; with 1000 steps per collision the measured error
    // is 9.3e-5, which is the rounding of the coefficient 2.868 (exact: 2.86823).
    for (const auto& pr : pairs)
        for (double v : speeds) {
            const Collision c = collide(FrictionlessContact{HertzNormal{E_star}}, pr.Ri, pr.Rj, v, 1000);
            INFO("R_i = " << pr.Ri << ", R_j = " << pr.Rj << ", v = " << v
                          << ", duration / t_c - 1 = " << c.duration / c.t_c - 1);
            REQUIRE(c.duration > 0);
            CHECK(std::abs(c.duration / c.t_c - 1) < 5e-3);
            CHECK(c.max_overlap < 0.3 * std::min(pr.Ri, pr.Rj));
        }
}

TEST_CASE("Hertz collision without damping reverses the normal relative velocity") {
    // dt = t_c / 300 gives |v_out / v_in + 1| = 2.3e-7 (t_c / 100 gives 4.1e-6: the error
    // goes as dt^2.6, the x^{3/2} force having no second derivative at first contact); bound 1e-6.
    for (const auto& pr : pairs)
        for (double v : speeds) {
            const Collision c = collide(FrictionlessContact{HertzNormal{E_star}}, pr.Ri, pr.Rj, v, 300);
            INFO("R_i = " << pr.Ri << ", R_j = " << pr.Rj << ", v = " << v
                          << ", v_out / v_in + 1 = " << c.vn_out / c.vn_in + 1);
            CHECK(c.vn_in == Approx(-v).epsilon(1e-12));
            CHECK(std::abs(c.vn_out / c.vn_in + 1) < 1e-6);
        }
}

TEST_CASE("ViscousDamping: measured restitution equals restitution_from_damping(gamma_n)") {
    // 1e-3: the damping force sees the half-step velocity, an O(dt) error; with
    // dt = t_c / 1000 it is 1.8e-4 at gamma_n = 1 (e = 0.27), smaller for weaker damping.
    for (double gamma_n : {0.05, 0.2, 0.5, 1.0}) {
        const double e = restitution_from_damping(gamma_n);
        for (const auto& pr : pairs) {
            const Collision c = collide(DampedContact{HertzNormal{E_star}, ViscousDamping{gamma_n, 0.0}},
                                        pr.Ri, pr.Rj, 1e-2, 1000);
            const double e_measured = -c.vn_out / c.vn_in;
            INFO("gamma_n = " << gamma_n << ", e = " << e << ", R_i = " << pr.Ri << ", R_j = " << pr.Rj
                              << ", measured - e = " << e_measured - e);
            CHECK(std::abs(e_measured - e) < 1e-3);
        }
    }
}

TEST_CASE("ViscousDamping: restitution does not depend on the impact speed") {
    // Why the damping form was chosen: -gamma_n sqrt(m* k_n) v_n makes the collision
    // scale free, so with dt a fixed fraction of t_c(v) the discrete collision is the
    // same at every speed: a factor 50 in v changes e by round-off only (bound 1e-9).
    // A constant-coefficient dashpot would fail: its damping time is fixed while t_c ~ v^{-1/5}.
    for (double gamma_n : {0.2, 1.0}) {
        double e_min = 2, e_max = -1;
        for (double v : speeds) {
            const Collision c = collide(DampedContact{HertzNormal{E_star}, ViscousDamping{gamma_n, 0.0}}, 0.5,
                                        0.409, v, 1000);
            const double e = -c.vn_out / c.vn_in;
            e_min = std::min(e_min, e);
            e_max = std::max(e_max, e);
        }
        INFO("gamma_n = " << gamma_n << ", spread of e over v = 1e-3 .. 5e-2: " << e_max - e_min);
        CHECK(e_max - e_min < 1e-9);
        CHECK(std::abs(e_min - restitution_from_damping(gamma_n)) < 1e-3);
    }
}
