// Velocity Verlet step for translations and (frictional models) rotations.
#pragma once
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/SystemThreads.hpp"

namespace edwards {

/// Half kick of translations and rotations by h (forces and torques as stored). Per particle, so on
/// the system threads.
inline void half_kick(Particles& p, double h) {
    const bool rot = !p.omega.empty();
    for_each_item(p.size(), [&](std::size_t i) {
        p.v[i] += (h / p.mass[i]) * p.f[i];
        if (rot) p.omega[i] += (h / p.inertia(i)) * p.torque[i];
    });
}

/// One velocity Verlet step of length dt in a non-sheared box. Expects p.f
/// (and p.torque) to hold the forces of the current positions; leaves those of
/// the new ones. Velocity-dependent forces are evaluated with the half-step
/// velocities v(t + dt/2), as LAMMPS `fix nve/sphere` does; springs advance by
/// v_t dt once per step. The virial is computed only when `observe` is true.
template <class FF, class Box>
ForceTotals verlet_step(Particles& p, Box& box, FF& ff, double dt, bool observe = true) {
    const double h = 0.5 * dt;
    const bool rot = !p.omega.empty();
    for_each_item(p.size(), [&](std::size_t i) {  // half kick and drift in one pass
        p.v[i] += (h / p.mass[i]) * p.f[i];
        if (rot) p.omega[i] += (h / p.inertia(i)) * p.torque[i];
        p.x[i] += dt * p.v[i];
    });
    ff.update(p, box);
    const ForceTotals t = ff.compute(p, box, dt, observe);
    half_kick(p, 0.5 * dt);
    return t;
}

}  // namespace edwards
