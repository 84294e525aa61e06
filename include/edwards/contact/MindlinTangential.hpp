// Mindlin no-slip tangential spring with per-contact history and Coulomb sliding.
#pragma once
#include <cmath>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Incremental Mindlin tangential force (PHYSICS.md section 2):
///   k_t = 8 G* sqrt(R* delta) = 4 G / (2 - nu) sqrt(R* delta)  (G* = G / (2 (2 - nu))),
///   xi += v_t dt  (tangential displacement of i relative to j at the contact),
///   F_t = -k_t xi (on i), and if |F_t| > mu F_n the spring is rescaled so that
///   |F_t| = mu F_n exactly (sliding, direction kept).
/// Before each use xi is rotated into the current tangent plane (projected and
/// rescaled to its previous length) and about the normal by the mean twist
/// (w_i + w_j) . n dt / 2, so a rigid rotation of the pair about any axis rotates it.
/// The contact-point velocity uses the lever arms l_i = R_i - delta/2:
///   v_t = v_rel - (v_rel . n) n - (l_i w_i + l_j w_j) x n,
/// so that a rigidly rotating pair has v_t = 0 exactly. Torque on i and on j:
///   tau = -l n x F_t (each with its own l), F_t the force on i.
/// The same k_t as Zhang & Makse (PRE 72, 011301) and LAMMPS `mindlin`.
struct MindlinTangential {
    static constexpr bool needs_history = true;
    static constexpr bool needs_velocity = true;

    double G_star;  ///< G* [G]
    double mu;      ///< Coulomb friction coefficient [-]

    double stiffness(double delta, double R_eff) const {
        return 8.0 * G_star * std::sqrt(R_eff * delta);
    }
    /// k_t / k_n = 8 G* / (2 E*) = 4 G* / E*: the same sqrt(R* delta) in both, so the
    /// force loop gets k_t from the Hertz stiffness without another square root.
    template <class Normal>
    double stiffness_ratio(const Normal& normal) const { return 4.0 * G_star / normal.E_star; }
    template <class Normal>
    double root_stiffness_ratio(const Normal& normal) const { return std::sqrt(stiffness_ratio(normal)); }

    /// Rotate xi (in the tangent plane) about n by the small angle theta (the twist of the
    /// contact); Rodrigues with series for cos and sin below 1e-3 (exact to round-off there).
    static void twist_history(Vec3& xi, const Vec3& n, double theta) {
        if (theta == 0.0) return;
        double c, s;
        if (std::abs(theta) < 1e-3) {
            const double t2 = theta * theta;
            c = 1.0 - 0.5 * t2 * (1.0 - t2 / 12.0);
            s = theta * (1.0 - t2 / 6.0 * (1.0 - t2 / 20.0));
        } else {
            c = std::cos(theta);
            s = std::sin(theta);
        }
        xi = c * xi + s * n.cross(xi) + (1.0 - c) * n.dot(xi) * n;
    }

    /// Rotate xi into the plane normal to n, keeping its length.
    static void rotate_history(Vec3& xi, const Vec3& n) {
        const double len2 = xi.squaredNorm();
        if (len2 == 0.0) return;
        const double d = xi.dot(n);
        xi -= d * n;
        const double new2 = len2 - d * d;
        // Rescale by sqrt(len2 / new2) = sqrt(1 + d^2 / new2); between steps d^2 / new2 is
        // tiny, where 1 + x/2 - x^2/8 is exact to round-off and saves a square root.
        if (new2 <= 0.0) return;
        const double x = d * d / new2;
        xi *= x < 1e-5 ? 1.0 + 0.5 * x - 0.125 * x * x : std::sqrt(1.0 + x);
    }

    /// Advance the spring over one step: rotate it into the tangent plane of the current normal n,
    /// twist it about n by theta, then add the slip vt dt [d].
    static void advance_history(Vec3& xi, const Vec3& n, double theta, const Vec3& vt, double dt) {
        rotate_history(xi, n);
        twist_history(xi, n, theta);
        xi += vt * dt;
    }

    /// Tangential force on i from the spring xi and a damping force fd (on i),
    /// applying the Coulomb limit mu F_n. On sliding, xi is rescaled so that
    /// -k_t xi + fd has magnitude mu F_n (the spring alone carries the limit
    /// when there is no damping). Returns the force on i.
    Vec3 force(Vec3& xi, double kt, double fn, const Vec3& fd) const {
        Vec3 ft = -kt * xi + fd;
        const double limit = mu * fn;
        const double mag2 = ft.squaredNorm();
        if (mag2 > limit * limit) {
            const double mag = std::sqrt(mag2);
            ft *= limit / mag;
            xi = kt > 0 ? Vec3((fd - ft) / kt) : Vec3::Zero();
        }
        return ft;
    }
};

/// No tangential force: frictionless contacts, no history, no torques.
struct NoTangential {
    static constexpr bool needs_history = false;
    static constexpr bool needs_velocity = false;
};

}  // namespace edwards
