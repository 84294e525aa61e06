// Pressure-controlled isotropic compression: box rescaling steps, each relaxed by FIRE.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "edwards/box/AffineScaling.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/integrate/Fire.hpp"

namespace edwards {

struct CompressionParams {
    double pressure;               ///< target static pressure [G]
    double pressure_tol = 1e-4;    ///< |P - P_t| / P_t at the end
    double max_log_step = 0.01;    ///< largest |d ln L| per cycle
    double relax_tol = 1e-6;       ///< FIRE force tolerance of the intermediate relaxations
    int max_cycles = 5000;
    /// Intermediate relaxations need not reach the final tolerance: each gets at most this many
    /// FIRE iterations (a creeping frictional contact could otherwise hold one for its whole budget).
    long relax_max_iterations = 50000;
    /// Total FIRE iterations before the compression gives up (reported as not converged).
    long max_fire_iterations = 5000000;
    FireParams fire;               ///< force_tol here is the final tolerance
};

struct CompressionResult {
    bool converged = false;
    int cycles = 0;
    long fire_iterations = 0;
    double pressure = 0;   ///< static pressure at the end [G]
    double residual = 0;   ///< max |F_i| / mean contact force at the end
    ForceTotals totals;
    std::vector<double> phi_history, pressure_history;  ///< one entry per cycle
};

/// Static (contact) pressure P = tr(sum_c r_c (x) F_c) / (3 V) [G].
inline double static_pressure(const ForceTotals& t, double volume) {
    return t.virial.trace() / (3.0 * volume);
}

/// Bring a packing to the target static pressure: affine isotropic rescaling
/// of the box by d ln L, chosen by a secant step on ln P versus ln L (a fixed
/// compression step while the packing is unjammed), each followed by FIRE
/// relaxation at fixed box; ends with a tight relaxation and pressure check.
///
/// Why a quench-and-rescale loop rather than a barostat inside FIRE: it never
/// overshoots into large overlaps, every cycle is a mechanically relaxed state
/// (so its pressure is the one of a packing, not of a transient), and the
/// secant on ln P converges in a handful of cycles above jamming.
template <class FF>
CompressionResult compress_to_pressure(Particles& p, PeriodicBox& box, FF& ff,
                                       const CompressionParams& prm) {
    CompressionResult res;
    const double solid = solid_volume(p);
    FireParams loose = prm.fire;
    loose.force_tol = prm.relax_tol;
    loose.max_iterations = std::min(prm.fire.max_iterations, prm.relax_max_iterations);

    // An unjammed state is recognised without waiting for the last overlap to vanish.
    const double floor = 1e-7 * prm.pressure * 3.0 * box.volume();
    auto unjammed = [&](const ForceTotals& t) { return t.virial.trace() < floor; };
    auto relax = [&](const FireParams& fp) {
        FireResult fr = fire_minimize(p, box, ff, fp, unjammed);
        res.fire_iterations += fr.iterations;
        res.totals = fr.totals;
        res.residual = fr.residual;
        return fr.converged;
    };
    auto rescale = [&](double dlnL) {
        scale_affinely(p, box, std::exp(dlnL));
        ff.list().invalidate();
    };

    relax(loose);
    // The root in ln L is bracketed by [lo, hi]: P > P_t at lo, P < P_t at hi.
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    double lnL_prev = 0, lnP_prev = 0;
    bool have_prev = false;
    for (res.cycles = 0; res.cycles < prm.max_cycles && res.fire_iterations < prm.max_fire_iterations;
         ++res.cycles) {
        const double P = static_pressure(res.totals, box.volume());
        res.pressure = P;
        res.phi_history.push_back(solid / box.volume());
        res.pressure_history.push_back(P);
        const double lnL = std::log(box.lengths().x());
        if (std::abs(P / prm.pressure - 1) < prm.pressure_tol) {
            // Tighten the relaxation; accept if the pressure is still within tolerance.
            const bool ok = relax(prm.fire);
            res.pressure = static_pressure(res.totals, box.volume());
            if (ok && std::abs(res.pressure / prm.pressure - 1) < prm.pressure_tol) {
                res.converged = true;
                break;
            }
            if (!ok) break;  // FIRE could not reach the force tolerance: report, do not loop
            continue;
        }
        // A measurement that contradicts the bracket means the structure changed
        // (frictional packings are path dependent): drop the stale end.
        if (P > prm.pressure) {
            if (lnL >= hi) hi = std::numeric_limits<double>::infinity();
            lo = lnL;
        } else {
            if (lnL <= lo) lo = -std::numeric_limits<double>::infinity();
            hi = lnL;
        }
        double target;
        if (P <= 1e-6 * prm.pressure) {
            target = lnL - prm.max_log_step;  // unjammed: compress by a fixed step
            have_prev = false;
        } else {
            const double lnP = std::log(P);
            // Hertz packings: P ~ (phi - phi_c)^{3/2}, so ln P is steep in ln L near jamming.
            double slope = -150.0;
            if (have_prev && lnL != lnL_prev) {
                const double sec = (lnP - lnP_prev) / (lnL - lnL_prev);
                if (sec < 0) slope = sec;
            }
            const double step = std::clamp((std::log(prm.pressure) - lnP) / slope, -prm.max_log_step,
                                           prm.max_log_step);
            target = lnL + step;
            lnL_prev = lnL;
            lnP_prev = lnP;
            have_prev = true;
        }
        // Safeguard: stay strictly inside the bracket (bisect otherwise).
        if (std::isfinite(lo) && std::isfinite(hi) && !(target > lo && target < hi)) target = 0.5 * (lo + hi);
        rescale(target - lnL);
        relax(loose);
    }
    return res;
}

}  // namespace edwards
