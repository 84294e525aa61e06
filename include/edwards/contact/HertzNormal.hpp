// Hertz normal contact between elastic spheres: force, energy, stiffness, pair Hessian.
#pragma once
#include <cmath>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Hertz law for two spheres of the same material, overlap delta = R_i + R_j - r > 0:
///   F_n(delta) = K delta^{3/2},  K = (4/3) E* sqrt(R*),
///   V(delta)   = (2/5) K delta^{5/2},
///   k_n(delta) = dF_n/d delta = (3/2) K delta^{1/2} = 2 E* sqrt(R* delta),
/// with R* = R_i R_j / (R_i + R_j) and E* = G / (1 - nu) (reduced units: G = 1).
/// The force on i is +F_n n with n = (x_i - x_j) / r (repulsive).
/// Reference: K. L. Johnson, Contact Mechanics (1985), ch. 4; PHYSICS.md section 2.
struct HertzNormal {
    static constexpr bool needs_history = false;
    static constexpr bool needs_velocity = false;

    double E_star;  ///< effective modulus E* [G]

    struct Result {
        double force;      ///< F_n [G d^2], >= 0
        double stiffness;  ///< k_n = dF_n/d delta [G d]
        double energy;     ///< V [G d^3]
    };

    /// delta > 0 [d], R_eff = R* [d].
    Result evaluate(double delta, double R_eff) const {
        const double a = std::sqrt(R_eff * delta);  // contact radius
        const double kn = 2.0 * E_star * a;
        const double fn = (2.0 / 3.0) * kn * delta;  // (4/3) E* sqrt(R*) delta^{3/2}
        return {fn, kn, 0.4 * fn * delta};
    }

    /// Pair Hessian block d^2 V / dx_i dx_j^T (= -k_ij): with V(r),
    /// k_ij = V''(r) n n^T + V'(r)/r (I - n n^T), V'(r) = -F_n, V''(r) = k_n.
    static Mat3 stiffness_block(const Result& c, const Vec3& n, double r) {
        const Mat3 nn = n * n.transpose();
        return c.stiffness * nn - (c.force / r) * (Mat3::Identity() - nn);
    }
};

/// Effective radius R* = R_i R_j / (R_i + R_j).
inline double effective_radius(double Ri, double Rj) { return Ri * Rj / (Ri + Rj); }
/// Effective mass m* = m_i m_j / (m_i + m_j).
inline double effective_mass(double mi, double mj) { return mi * mj / (mi + mj); }

}  // namespace edwards
