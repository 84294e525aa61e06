// SLLOD step for simple shear in a Lees-Edwards box (peculiar velocities, streaming u = rate * y e_x).
#pragma once
#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"

namespace edwards {

/// SLLOD equations of motion (Evans & Morriss, Statistical Mechanics of Nonequilibrium
/// Liquids, ch. 6) with peculiar velocities c_i = v_i - u(y_i), u(y) = rate y e_x:
///   dx/dt = c + rate y e_x,   dc/dt = F/m + F_ext/m - rate c_y e_x,   dw/dt = tau / I.
/// Split as: half kick (forces, then the SLLOD term), drift (streaming with the
/// mid-step y), box offset advance, force evaluation (velocity-dependent contact
/// forces use the relative velocity c_i - c_j + rate dr_y e_x, i.e. the velocity
/// jump gamma_dot L across the sheared faces is included), half kick (SLLOD term,
/// then forces). Second order, and with dissipation through the contacts only
/// (no thermostat) it is the athermal sheared granular flow.
template <class FF>
ForceTotals sllod_step(Particles& p, LeesEdwardsBox& box, FF& ff, double dt, bool observe = true) {
    const double rate = box.shear_rate();
    const double h = 0.5 * dt;
    const bool ext = !p.f_ext.empty();
    // Per particle, so on the system threads: the first half kick (forces, then the SLLOD term) and
    // the drift in one pass, the second half kick (SLLOD term, then forces) in another.
    const bool rot = !p.omega.empty();
    auto kick_forces = [&](std::size_t i) {
        Vec3 f = p.f[i];
        if (ext) f += p.f_ext[i];
        p.v[i] += (h / p.mass[i]) * f;
        if (rot) p.omega[i] += (h / p.inertia(i)) * p.torque[i];
    };
    auto kick_sllod = [&](std::size_t i) { p.v[i].x() -= h * rate * p.v[i].y(); };
    for_each_item(p.size(), [&](std::size_t i) {
        kick_forces(i);
        kick_sllod(i);
        const double y_mid = p.x[i].y() + h * p.v[i].y();
        p.x[i] += dt * p.v[i];
        p.x[i].x() += dt * rate * y_mid;
    });
    box.advance(dt);
    ff.update(p, box);
    const ForceTotals t = ff.compute(p, box, dt, observe);
    for_each_item(p.size(), [&](std::size_t i) {
        kick_sllod(i);
        kick_forces(i);
    });
    return t;
}

}  // namespace edwards
