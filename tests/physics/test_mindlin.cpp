// Mindlin tangential spring: analytic loading curve with Coulomb sliding, history under rigid rotation,
// torques.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Random.hpp"

using namespace edwards;

namespace {

const ReducedElastic elastic(0.2);
constexpr double mu = 0.3;

/// Two spheres in contact at overlap delta along the oblique normal n (from j to i),
/// centred in a large box; t1 and t2 complete an orthonormal frame (n, t1, t2).
template <class Model>
struct LoadedPair {
    static constexpr double L = 20;
    double Ri, Rj, delta;
    Vec3 n = Vec3(2, -1, 2) / 3.0;
    Vec3 t1 = Vec3(1, 2, 0) / std::sqrt(5.0);
    Vec3 t2 = n.cross(t1);
    Vec3 centre = Vec3::Constant(0.5 * L);
    PeriodicBox box{L};
    Particles p;
    ForceField<Model, PeriodicBox> ff;

    LoadedPair(const Model& model, double R_i, double R_j, double overlap)
        : Ri(R_i), Rj(R_j), delta(overlap), ff(model, 0.2) {
        const double r = Ri + Rj - delta;
        p.enable_rotation();
        p.add(centre + 0.5 * r * n, Ri, sphere_volume(Ri), 0);
        p.add(centre - 0.5 * r * n, Rj, sphere_volume(Rj), 1);
        delta = current_overlap();  // the placed overlap, with the round-off of the positions
        ff.update(p, box);
        ff.compute(p, box, 0.0);
    }
    double current_overlap() const { return Ri + Rj - box.minimum_image(p.x[0] - p.x[1]).norm(); }
    double R_eff() const { return effective_radius(Ri, Rj); }
    double lever_i() const { return Ri - 0.5 * delta; }
    double lever_j() const { return Rj - 0.5 * delta; }
    /// Analytic Hertz normal force and Mindlin stiffness at this overlap.
    double Fn() const { return 4.0 / 3.0 * elastic.E_star * std::sqrt(R_eff()) * std::pow(delta, 1.5); }
    double kt() const { return 8.0 * elastic.G_star * std::sqrt(R_eff() * delta); }
    /// Current unit normal and the normal / tangential parts of the force on i.
    Vec3 normal() const { return box.minimum_image(p.x[0] - p.x[1]).normalized(); }
    double force_normal() const { return p.f[0].dot(normal()); }
    Vec3 force_tangential() const { return p.f[0] - force_normal() * normal(); }
};

}  // namespace

TEST_CASE("Mindlin loading curve: F_t = -k_t s up to mu F_n, then exactly mu F_n, unloading with slope k_t") {
    // Positions stay fixed (fixed overlap and normal); the spring is driven by a prescribed
    // tangential velocity, so after k steps s = k u dt exactly. Tolerances: 1e-12 relative
    // (round-off of the few hundred increments xi += v_t dt).
    for (const bool by_spin : {false, true}) {
        LoadedPair pair(UndampedFrictionalContact{HertzNormal{elastic.E_star}, NoDamping{},
                                                  MindlinTangential{elastic.G_star, mu}},
                        0.5, 0.409, 1e-3);
        const double Fn = pair.Fn(), kt = pair.kt(), limit = mu * Fn;
        const double dt = 0.1;
        const double u = limit / kt / (173.3 * dt);  // sliding starts between steps 173 and 174
        // The contact point of i moves by u t1 relative to j, either by translation or by
        // a spin of i with lever arm l_i = R_i - delta/2 (then -(l_i w_i) x n = u t1).
        auto drive = [&](double sign) {
            if (by_spin)
                pair.p.omega[0] = -sign * u / pair.lever_i() * pair.n.cross(pair.t1);
            else
                pair.p.v[0] = sign * u * pair.t1;
        };
        INFO((by_spin ? "driven by the spin of i" : "driven by the translation of i"));
        REQUIRE(pair.force_normal() == Approx(Fn).epsilon(1e-12));

        // Loading: no slip while k_t s < mu F_n.
        drive(+1);
        double s = 0;
        int k = 0, first_slide = -1;
        for (; k < 400; ++k) {
            pair.ff.compute(pair.p, pair.box, dt);
            s += u * dt;
            const Vec3 Ft = pair.force_tangential();
            CHECK(pair.force_normal() == Approx(Fn).epsilon(1e-12));
            if (kt * s < limit * (1 - 1e-12)) {
                CHECK((Ft + kt * s * pair.t1).norm() <= 1e-12 * limit);
            } else if (kt * s > limit * (1 + 1e-12)) {
                if (first_slide < 0) first_slide = k;
                CHECK(Ft.norm() == Approx(limit).epsilon(1e-12));
                CHECK((Ft + limit * pair.t1).norm() <= 1e-12 * limit);
                // The stored spring is rescaled to the Coulomb limit.
                CHECK((pair.ff.history()[0] - limit / kt * pair.t1).norm() <= 1e-12 * limit / kt);
            }
            // Torques: tau = -l n x F_t on each sphere with its own lever arm.
            CHECK((pair.p.torque[0] + pair.lever_i() * pair.n.cross(Ft)).norm() <= 1e-12 * limit);
            CHECK((pair.p.torque[1] + pair.lever_j() * pair.n.cross(Ft)).norm() <= 1e-12 * limit);
        }
        CHECK(first_slide == 173);

        // Unloading: reverse the drive; F_t grows from -mu F_n with slope k_t through zero
        // to +mu F_n (a travel of 2 mu F_n / k_t), then slides the other way.
        drive(-1);
        double back = 0;
        for (int m = 0; m < 600; ++m) {
            pair.ff.compute(pair.p, pair.box, dt);
            back += u * dt;
            const Vec3 Ft = pair.force_tangential();
            const double expected = -limit + kt * back;  // along t1
            if (expected < limit * (1 - 1e-12)) {
                CHECK((Ft - expected * pair.t1).norm() <= 1e-12 * limit);
            } else if (expected > limit * (1 + 1e-12)) {
                CHECK(Ft.norm() == Approx(limit).epsilon(1e-12));
                CHECK((Ft - limit * pair.t1).norm() <= 1e-12 * limit);
            }
        }
    }
}

namespace {

struct RigidTurn {
    Vec3 Ft;         ///< tangential force on i after the turn
    Vec3 Ft_rigid;   ///< the initial one turned by the same rotation
    double Ft_norm;  ///< k_t(delta at the end) |xi_0|: what the rescaled spring must give
};

/// Load the spring to half the Coulomb limit along t1, then turn the pair rigidly by
/// `angle` about `axis` (through the pair centre) in `steps` steps, with velocities and
/// spins of the rigid rotation (so v_t = 0). The positions move by about 0.6 d_L, so the
/// neighbour list is rebuilt on the way and the spring is carried over by particle id.
RigidTurn rigid_rotation(const Vec3& axis_in_pair_frame, double angle, int steps) {
    LoadedPair pair(UndampedFrictionalContact{HertzNormal{elastic.E_star}, NoDamping{},
                                              MindlinTangential{elastic.G_star, mu}},
                    0.5, 0.409, 1e-3);
    const double dt = 0.1;
    pair.p.v[0] = 0.5 * mu * pair.Fn() / pair.kt() / dt * pair.t1;
    pair.ff.compute(pair.p, pair.box, dt);
    pair.p.v[0].setZero();
    pair.ff.compute(pair.p, pair.box, dt);
    const Vec3 Ft0 = pair.force_tangential();
    const double xi0 = pair.ff.history()[0].norm();

    const Vec3 a = (axis_in_pair_frame.x() * pair.n + axis_in_pair_frame.y() * pair.t1 +
                    axis_in_pair_frame.z() * pair.t2)
                       .normalized();
    const double d_angle = angle / steps;
    const Mat3 Q = Eigen::AngleAxisd(d_angle, a).toRotationMatrix();
    const Vec3 Omega = (d_angle / dt) * a;
    // Rotate about the midpoint of the two centres.
    const Vec3 c = 0.5 * (pair.p.x[0] + pair.p.x[1]);
    const std::size_t builds = pair.ff.list().builds();
    for (int k = 0; k < steps; ++k) {
        for (int q = 0; q < 2; ++q) {
            pair.p.x[q] = c + Q * (pair.p.x[q] - c);
            pair.p.v[q] = Omega.cross(pair.p.x[q] - c);
            pair.p.omega[q] = Omega;
        }
        pair.ff.update(pair.p, pair.box);
        pair.ff.compute(pair.p, pair.box, dt);
    }
    if (std::abs(a.dot(pair.n)) < 0.99) CHECK(pair.ff.list().builds() > builds);
    pair.delta = pair.current_overlap();  // drifts by round-off of the rotated positions
    return {pair.force_tangential(), Eigen::AngleAxisd(angle, a) * Ft0, pair.kt() * xi0};
}

double angle_between(const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

}  // namespace

TEST_CASE("Mindlin history follows a rigid rotation of the pair that turns the normal (no twist)") {
    // Axes perpendicular to n: the contact frame rolls and projecting the spring onto the new
    // tangent plane transports it along. |F_t| is kept by the rescaling: 1e-12 relative to
    // k_t(delta) |xi_0| (delta itself drifts by the round-off of the rotated positions, ~1e-11).
    // Direction: exact to round-off when the axis is normal to the spring or along it; for an
    // oblique axis each projection errs by O(d_angle^2), so the error after a 90-degree turn is
    // O(angle d_angle): measured 6.9e-4 rad in 900 steps; checked < 1e-3 rad and first order
    // (ten times the steps, a tenth of the error within 20%).
    const double angle = 0.5 * std::numbers::pi;
    for (const Vec3& axis : {Vec3(0, 0, 1), Vec3(0, 1, 0), Vec3(0, 1, 1), Vec3(0, 1, -2)}) {
        const RigidTurn r = rigid_rotation(axis, angle, 900);
        const double error = angle_between(r.Ft, r.Ft_rigid);
        INFO("axis (n, t1, t2 components) = ("
             << axis.transpose() << "), |F_t| / |F_t rigid| - 1 = " << r.Ft.norm() / r.Ft_rigid.norm() - 1
             << ", angle to rotated F_t = " << error);
        CHECK(r.Ft.norm() == Approx(r.Ft_norm).epsilon(1e-12));
        CHECK(r.Ft.norm() == Approx(r.Ft_rigid.norm()).epsilon(1e-10));
        CHECK(error < 1e-3);
        if (axis.y() != 0 && axis.z() != 0) {
            const double fine = angle_between(rigid_rotation(axis, angle, 9000).Ft, r.Ft_rigid);
            INFO("with 9000 steps: " << fine);
            CHECK(fine == Approx(0.1 * error).epsilon(0.2));
        } else {
            CHECK(error < 1e-10);
        }
    }
}

TEST_CASE("Mindlin history follows a rigid rotation of the pair about any axis (with twist)") {
    // The spring is carried along when n turns (projection) and when the pair turns about n
    // itself (the twist rotation by (w_i + w_j) . n dt / 2). Before the twist rotation was added,
    // a 90 degree turn about n left F_t 90 degrees off. Same bounds as the no-twist case.
    const double angle = 0.5 * std::numbers::pi;
    for (const Vec3& axis : {Vec3(1, 0, 0), Vec3(1, 1, 1)}) {
        const RigidTurn r = rigid_rotation(axis, angle, 900);
        INFO("axis (n, t1, t2 components) = ("
             << axis.transpose() << "), |F_t| / |F_t rigid| - 1 = " << r.Ft.norm() / r.Ft_rigid.norm() - 1
             << ", angle to rotated F_t = " << angle_between(r.Ft, r.Ft_rigid));
        CHECK(r.Ft.norm() == Approx(r.Ft_norm).epsilon(1e-12));
        CHECK(angle_between(r.Ft, r.Ft_rigid) < 1e-3);
    }
}

TEST_CASE("Contact torques balance: sum tau + sum x x F = 0 about the origin") {
    // Angular momentum balance of a pair for random velocities and spins, damped Hertz-Mindlin,
    // both in the stuck and in the sliding regime. Round-off: |x| ~ 10 times |F|, so the bound
    // is 1e-14 of sum |x| |F| + sum |tau|.
    Random rng(12345);
    auto random_vec = [&] { return Vec3(rng.normal(), rng.normal(), rng.normal()); };
    const double gamma = damping_from_restitution(0.5);
    for (int trial = 0; trial < 20; ++trial) {
        LoadedPair pair(FrictionalContact{HertzNormal{elastic.E_star}, ViscousDamping{gamma, gamma},
                                          MindlinTangential{elastic.G_star, mu}},
                        0.5, trial % 2 ? 0.409 : 0.5, 1e-3 * (1 + trial % 10));
        const double vscale = trial < 10 ? 1e-6 : 1e-3;  // the second half slides
        for (int q = 0; q < 2; ++q) {
            pair.p.v[q] = vscale * random_vec();
            pair.p.omega[q] = vscale * random_vec();
        }
        int sliding = 0;
        double max_ratio = 0;
        for (int k = 0; k < 50; ++k) {
            pair.ff.compute(pair.p, pair.box, 0.1);
            Vec3 L_dot = Vec3::Zero(), F_sum = Vec3::Zero();
            double scale = 0;
            for (int q = 0; q < 2; ++q) {
                L_dot += pair.p.torque[q] + pair.p.x[q].cross(pair.p.f[q]);
                F_sum += pair.p.f[q];
                scale += pair.p.torque[q].norm() + pair.p.x[q].norm() * pair.p.f[q].norm();
            }
            const Vec3 Ft = pair.force_tangential();
            sliding += Ft.norm() >= mu * pair.force_normal() * (1 - 1e-12);
            max_ratio = std::max(max_ratio, Ft.norm() / (mu * pair.force_normal()));
            INFO("trial " << trial << ", step " << k);
            CHECK(L_dot.norm() <= 1e-14 * scale);
            CHECK(F_sum.norm() <= 1e-15 * pair.p.f[0].norm());
        }
        INFO("trial " << trial << ", max |F_t| / mu F_n = " << max_ratio);
        if (trial >= 10)
            CHECK(sliding > 0);
        else
            CHECK(sliding == 0);
    }
}
