// FIRE 2.0 minimiser (damped dynamics) at fixed box, for any contact model.
#pragma once
#include <algorithm>
#include <cmath>

#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/integrate/TimeStep.hpp"

namespace edwards {

/// FIRE parameters (Guenole et al., Comput. Mater. Sci. 175, 109584 (2020)).
/// Times in t0, lengths in d_L.
struct FireParams {
    double dt_start = 0.1;
    double dt_max = 1.0;
    double dt_min = 1e-4;
    int n_delay = 5;
    double f_inc = 1.1;
    double f_dec = 0.5;
    double alpha_start = 0.1;
    double f_alpha = 0.99;
    double max_step = 0.02;       ///< largest displacement of a particle per iteration [d_L]
    long max_iterations = 200000;
    /// Converged when max_i |F_i| (and |tau_i|/R_i) < force_tol * mean contact force.
    double force_tol = 1e-9;
};

/// FIRE steps scaled to the Hertz contact time t_c at `pressure` [G] (hertz_contact_time of two
/// large spheres, E_star [G]): dt_max = 0.1 t_c, dt_start = 0.02 t_c, dt_min = 1e-4 t_c, at most
/// 400000 iterations, converged at `force_tol` times the mean contact force.
inline FireParams fire_params_for_pressure(double pressure, double E_star, double force_tol) {
    const double tc = hertz_contact_time(pressure, 0.5, sphere_volume(0.5), E_star);
    FireParams f;
    f.dt_max = 0.1 * tc;
    f.dt_start = 0.02 * tc;
    f.dt_min = 1e-4 * tc;
    f.force_tol = force_tol;
    f.max_iterations = 400000;
    return f;
}

struct FireResult {
    bool converged = false;
    long iterations = 0;  ///< steps taken (max_iterations when the budget ran out)
    double residual = 0;  ///< max |F_i| / mean contact force at the end (of the returned state)
    ForceTotals totals;
};

/// Largest net force (or torque / radius) on a particle, relative to the mean
/// normal contact force; 0 for a packing without contacts and forces.
inline double relative_residual(const Particles& p, const ForceTotals& t) {
    double fmax2 = 0;
    for (std::size_t i = 0; i < p.size(); ++i) fmax2 = std::max(fmax2, p.f[i].squaredNorm());
    for (std::size_t i = 0; i < p.torque.size(); ++i)
        fmax2 = std::max(fmax2, p.torque[i].squaredNorm() / (p.radius[i] * p.radius[i]));
    if (t.contacts == 0) return std::sqrt(fmax2);
    return std::sqrt(fmax2) / (t.normal_force_sum / static_cast<double>(t.contacts));
}

/// Minimise (relax) at fixed box. For frictional models this is damped
/// dynamics of the full frictional law (springs advance with the motion), so the
/// end state is a mechanically stable frictional packing. Velocities are zero on exit.
/// `stop(totals)` may end the minimisation early (e.g. once a packing is clearly
/// unjammed); the result then counts as converged.
template <class FF, class Box, class Stop = bool (*)(const ForceTotals&)>
FireResult fire_minimize(Particles& p, Box& box, FF& ff, const FireParams& prm,
                         Stop stop = [](const ForceTotals&) { return false; }) {
    const std::size_t n = p.size();
    for (auto& v : p.v) v.setZero();
    for (auto& w : p.omega) w.setZero();
    double dt = prm.dt_start, alpha = prm.alpha_start;
    int n_pos = 0;
    FireResult res;
    ff.update(p, box);
    res.totals = ff.compute(p, box, 0.0);
    for (long it = 0; it < prm.max_iterations; ++it) {
        res.residual = relative_residual(p, res.totals);
        res.iterations = it;
        if (res.residual < prm.force_tol || (res.totals.contacts == 0 && res.residual == 0) ||
            stop(res.totals)) {
            res.converged = true;
            break;
        }
        double power = 0;
        for (std::size_t i = 0; i < n; ++i) power += p.f[i].dot(p.v[i]);
        for (std::size_t i = 0; i < p.omega.size(); ++i) power += p.torque[i].dot(p.omega[i]);
        if (power > 0) {
            if (++n_pos > prm.n_delay) {
                dt = std::min(dt * prm.f_inc, prm.dt_max);
                alpha *= prm.f_alpha;
            }
        } else {
            n_pos = 0;
            dt = std::max(dt * prm.f_dec, prm.dt_min);
            alpha = prm.alpha_start;
            for (std::size_t i = 0; i < n; ++i) {
                p.x[i] -= 0.5 * dt * p.v[i];
                p.v[i].setZero();
            }
            for (auto& w : p.omega) w.setZero();
        }
        // Semi-implicit Euler, then the FIRE velocity mixing.
        double v2 = 0, f2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            p.v[i] += (dt / p.mass[i]) * p.f[i];
            v2 += p.v[i].squaredNorm();
            f2 += p.f[i].squaredNorm();
        }
        for (std::size_t i = 0; i < p.omega.size(); ++i) p.omega[i] += (dt / p.inertia(i)) * p.torque[i];
        if (f2 > 0) {
            const double mix = alpha * std::sqrt(v2 / f2);
            for (std::size_t i = 0; i < n; ++i) p.v[i] = (1 - alpha) * p.v[i] + mix * p.f[i];
        }
        double vmax2 = 0;
        for (std::size_t i = 0; i < n; ++i) vmax2 = std::max(vmax2, p.v[i].squaredNorm());
        const double step = std::sqrt(vmax2) * dt;
        const double cap = step > prm.max_step ? prm.max_step / step : 1.0;
        for (std::size_t i = 0; i < n; ++i) p.x[i] += (cap * dt) * p.v[i];
        ff.update(p, box);
        res.totals = ff.compute(p, box, cap * dt);
    }
    if (!res.converged) {  // the budget ran out: all of it was used, and the residual is the end state's
        res.iterations = prm.max_iterations;
        res.residual = relative_residual(p, res.totals);
    }
    for (auto& v : p.v) v.setZero();
    for (auto& w : p.omega) w.setZero();
    return res;
}

}  // namespace edwards
