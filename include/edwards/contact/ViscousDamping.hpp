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

    double normal(double m_eff, double kn, double vn) const {
        return -gamma_n * std::sqrt(m_eff * kn) * vn;
    }
    double tangential_coefficient(double m_eff, double kt) const {
        return gamma_t * std::sqrt(m_eff * kt);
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
