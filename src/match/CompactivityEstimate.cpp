// The bracketed root of <E>(X) = E_target (GSL Brent on ln X) and the error budget of the resulting X_E.
#include "edwards/match/CompactivityEstimate.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

namespace edwards {

namespace {

struct RootProblem {
    const std::function<double(double)>* curve;
    double E;
};

double residual(double ln_X, void* p) {
    const auto* q = static_cast<const RootProblem*>(p);
    return (*q->curve)(std::exp(ln_X)) - q->E;
}

}  // namespace

double bracketed_root(const std::function<double(double)>& curve, double E, double lo, double hi) {
    RootProblem problem{&curve, E};
    const double a = std::log(lo), b = std::log(hi);
    const double fa = residual(a, &problem), fb = residual(b, &problem);
    if (!std::isfinite(fa) || !std::isfinite(fb)) return NAN;
    if (fa == 0) return lo;
    if (fb == 0) return hi;
    if ((fa > 0) == (fb > 0)) return NAN;
    gsl_function f{&residual, &problem};
    gsl_error_handler_t* old = gsl_set_error_handler_off();
    gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
    gsl_root_fsolver_set(s, &f, a, b);
    double x = NAN;
    for (int it = 0; it < 200; ++it) {
        if (gsl_root_fsolver_iterate(s) != GSL_SUCCESS) break;
        x = gsl_root_fsolver_root(s);
        // ln X to 1e-12: far below any statistical error of X.
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(s), gsl_root_fsolver_x_upper(s), 1e-12, 0) == GSL_SUCCESS)
            break;
    }
    gsl_root_fsolver_free(s);
    gsl_set_error_handler(old);
    return std::exp(x);
}

void finish_estimate(CompactivityEstimate& e, const std::function<double(double)>& curve, double X,
                     double X_err_method) {
    e.E_at_min = curve(e.X_min);
    e.E_at_max = curve(e.X_max);
    e.X = X;
    e.slope = e.X_err = e.X_err_method = e.X_err_target = NAN;
    if (!std::isfinite(X)) {
        const bool increasing = e.E_at_max > e.E_at_min;
        const bool below = increasing ? e.E_target < e.E_at_min : e.E_target > e.E_at_min;
        e.outcome = fmt::format("target {} the range: <E>({:.4g}) = {:.6g}, <E>({:.4g}) = {:.6g} G d^3",
                                below ? "below" : "above", e.X_min, e.E_at_min, e.X_max, e.E_at_max);
        return;
    }
    const double h = 1e-3;
    e.slope = (curve(X * (1 + h)) - curve(X * (1 - h))) / (2 * h * X);
    e.X_err_method = X_err_method;
    e.X_err_target = e.E_target_err / std::abs(e.slope);
    e.X_err = std::hypot(e.X_err_method, e.X_err_target);
    e.outcome = "found";
}

nlohmann::json estimate_fields_json(const CompactivityEstimate& e) {
    return {{"target", e.target}, {"measure", e.measure}, {"E_target", e.E_target}, {"E_target_err", e.E_target_err},
            {"X_E", e.X}, {"X_E_err", e.X_err}, {"X_E_err_method", e.X_err_method},
            {"X_E_err_target", e.X_err_target}, {"dE_dX", e.slope}, {"X_min", e.X_min}, {"X_max", e.X_max},
            {"E_at_min", e.E_at_min}, {"E_at_max", e.E_at_max}, {"replicates", e.replicates},
            {"failed_replicates", e.failed_replicates}, {"outcome", e.outcome}};
}

}  // namespace edwards
