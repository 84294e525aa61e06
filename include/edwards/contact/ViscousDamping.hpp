// Viscous contact damping with a constant coefficient of restitution for Hertz contacts.
#pragma once
#include <cmath>

namespace edwards {

/// Normal damping force F_d = -gamma_n sqrt(m* k_n(delta)) v_n (and, for a
/// tangential law, -gamma_t sqrt(m* k_t(delta)) v_t), with v_n = v_rel . n the
/// normal relative velocity (negative on approach). Because sqrt(k_n) scales as
/// delta^{1/4}, the equation of motion of a head-on Hertz collision is scale
/// free and the restitution coefficient e depends on gamma_n alone (the
/// Tsuji, Tanaka & Ishida 1992 form, up to a constant factor).
/// restitution_from_damping() integrates that dimensionless equation; the total
/// normal force is clamped at zero (contacts never pull), as in the engine.
struct ViscousDamping {
    static constexpr bool needs_velocity = true;

    double gamma_n;  ///< normal damping coefficient [-], >= 0
    double gamma_t;  ///< tangential damping coefficient [-], >= 0

    /// sqrt(m* k) [m_L / t0], the root both damping terms are made of. Since k_t / k_n is a
    /// material constant (MindlinTangential::stiffness_ratio), the force loop takes this root once
    /// per contact, for k_n, and scales it by sqrt(k_t / k_n) for the tangential term.
    static double root_mass_stiffness(double m_eff, double k) { return std::sqrt(m_eff * k); }

    /// Normal damping force -gamma_n sqrt(m* k_n) v_n [G d^2] from root_mkn = sqrt(m* k_n).
    double normal_from_root(double root_mkn, double vn) const { return -gamma_n * root_mkn * vn; }
    /// Normal damping force [G d^2]: m_eff = m* [m_L], kn = k_n [G d], vn = v_rel . n [d / t0].
    double normal(double m_eff, double kn, double vn) const {
        return normal_from_root(root_mass_stiffness(m_eff, kn), vn);
    }

    /// gamma_t sqrt(m* k_t) from root_mkn = sqrt(m* k_n) and root_ratio = sqrt(k_t / k_n).
    double tangential_coefficient_from_root(double root_mkn, double root_ratio) const {
        return gamma_t * root_mkn * root_ratio;
    }
    /// Tangential damping coefficient gamma_t sqrt(m* k_t) [G d^2 t0 / d]: F_t,d = -coefficient v_t.
    double tangential_coefficient(double m_eff, double kt) const {
        return gamma_t * root_mass_stiffness(m_eff, kt);
    }
};

/// No dissipation.
struct NoDamping {
    static constexpr bool needs_velocity = false;
};

/// Coefficient of restitution of a head-on Hertz collision under ViscousDamping
/// with normal coefficient gamma_n (exact to ~1e-10, from the scaled equation
/// x'' = -x^{3/2} - gamma_n sqrt(3/2) x^{1/4} x', x(0) = 0, x'(0) = 1).
double restitution_from_damping(double gamma_n);
/// Inverse of restitution_from_damping for e in (0, 1].
double damping_from_restitution(double e);

}  // namespace edwards
