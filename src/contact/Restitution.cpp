// Restitution coefficient of the damped Hertz collision, from its scale-free equation of motion.
#include <cmath>

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "edwards/contact/ViscousDamping.hpp"
#include "edwards/core/Error.hpp"

namespace edwards {

namespace {
// Scaled overlap x(s): x'' = -(x^{3/2} + g sqrt(3/2) x^{1/4} x'), the bracket being
// the (clamped, non-negative) normal force.
double scaled_force(double x, double xdot, double g) {
    const double xp = std::max(x, 0.0);
    return std::max(0.0, xp * std::sqrt(xp) + g * std::sqrt(1.5) * std::sqrt(std::sqrt(xp)) * xdot);
}
int rhs(double, const double y[], double dydt[], void* params) {
    const double g = *static_cast<double*>(params);
    dydt[0] = y[1];
    dydt[1] = -scaled_force(y[0], y[1], g);
    return GSL_SUCCESS;
}
}  // namespace

double restitution_from_damping(double gamma_n) {
    if (!(gamma_n >= 0) || !std::isfinite(gamma_n))
        throw InputError(fmt::format("ViscousDamping: gamma_n must be in [0, inf), got {}", gamma_n));
    double g = gamma_n;
    gsl_odeiv2_system sys{rhs, nullptr, 2, &g};
    const double h = 1e-3;  // contact lasts ~3.2 scaled time units; rk8pd is exact to ~1e-13 here
    gsl_odeiv2_step* stepper = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
    double y[2] = {0.0, 1.0}, yerr[2], s = 0.0;
    double prev[2] = {0.0, 1.0};
    double e = 0.0;
    for (int k = 0; k < 100000; ++k) {
        prev[0] = y[0];
        prev[1] = y[1];
        if (gsl_odeiv2_step_apply(stepper, s, h, y, yerr, nullptr, nullptr, &sys) != GSL_SUCCESS) break;
        s += h;
        if (y[1] < 0 && (y[0] <= 0 || scaled_force(y[0], y[1], g) <= 0)) {
            // Locate the end of contact inside the step by bisection on the state.
            double lo = 0, hi = 1;
            for (int it = 0; it < 60; ++it) {
                const double mid = 0.5 * (lo + hi);
                const double xm = prev[0] + mid * (y[0] - prev[0]);
                const double vm = prev[1] + mid * (y[1] - prev[1]);
                (xm <= 0 || scaled_force(xm, vm, g) <= 0) ? hi = mid : lo = mid;
            }
            e = -(prev[1] + hi * (y[1] - prev[1]));
            break;
        }
    }
    gsl_odeiv2_step_free(stepper);
    return e;
}

double damping_from_restitution(double e) {
    if (!(e > 0 && e <= 1))
        throw InputError(fmt::format("ViscousDamping: restitution must be in (0, 1], got {}", e));
    if (e == 1.0) return 0.0;
    double lo = 0.0, hi = 1.0;
    while (restitution_from_damping(hi) > e) hi *= 2.0;
    for (int it = 0; it < 60 && hi - lo > 1e-11 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (restitution_from_damping(mid) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace edwards
