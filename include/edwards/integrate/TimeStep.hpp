// Characteristic Hertz time scales used to choose time steps.
#pragma once
#include <cmath>
#include <numbers>

namespace edwards {

/// Duration of an undamped head-on Hertz collision at impact speed v [reduced]:
/// t_c = 2.868 (m*^2 / (R* E*^2 v))^{1/5}  (Johnson 1985, eq. 11.24 with E* = G/(1-nu)).
inline double hertz_collision_time(double m_eff, double R_eff, double E_star, double v) {
    return 2.868 * std::pow(m_eff * m_eff / (R_eff * E_star * E_star * v), 0.2);
}

/// Half period of small oscillations of a Hertz contact loaded by a force
/// f = P d^2 between two spheres (radius R, mass m each), pi sqrt(m*/k_n(delta)):
/// the contact time at pressure P. This is the clock of jammed packings; at 10 MPa for
/// glass beads of R = 100 um it is 3.1e-7 s (a 4% step is the 1.25e-8 s of the LAMMPS notes).
inline double hertz_contact_time(double pressure, double R, double m, double E_star) {
    const double d = 2.0 * R;
    const double f = pressure * d * d;
    const double R_eff = 0.5 * R, m_eff = 0.5 * m;
    const double K = 4.0 / 3.0 * E_star * std::sqrt(R_eff);
    const double delta = std::pow(f / K, 2.0 / 3.0);
    const double kn = 1.5 * K * std::sqrt(delta);
    return std::numbers::pi * std::sqrt(m_eff / kn);
}

}  // namespace edwards
