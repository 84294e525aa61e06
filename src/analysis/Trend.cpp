// Weighted least-squares trends (GSL's gsl_fit_wlinear) with the chi-square of the line.
#include "edwards/analysis/Trend.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include <algorithm>
#include <vector>

namespace edwards {

Trend weighted_trend(std::span<const double> x, std::span<const double> y, std::span<const double> err) {
    std::vector<double> xs, ys, w;
    const std::size_t n = std::min({x.size(), y.size(), err.size()});
    for (std::size_t k = 0; k < n; ++k)
        if (std::isfinite(x[k]) && std::isfinite(y[k]) && std::isfinite(err[k]) && err[k] > 0) {
            xs.push_back(x[k]);
            ys.push_back(y[k]);
            w.push_back(1.0 / (err[k] * err[k]));
        }
    Trend t;
    bool distinct = false;
    for (double v : xs) distinct = distinct || v != xs.front();
    if (xs.size() < 2 || !distinct) return t;
    double c0, c1, cov00, cov01, cov11, chisq;
    if (gsl_fit_wlinear(xs.data(), 1, w.data(), 1, ys.data(), 1, xs.size(), &c0, &c1, &cov00, &cov01, &cov11,
                        &chisq) != 0)
        return t;
    t.intercept = c0;
    t.intercept_err = std::sqrt(cov00);
    t.slope = c1;
    t.slope_err = std::sqrt(cov11);
    t.z = t.slope / t.slope_err;
    t.chi2 = chisq;
    t.dof = xs.size() - 2;
    if (t.dof > 0) t.p_value = gsl_cdf_chisq_Q(chisq, static_cast<double>(t.dof));
    const double birge = t.dof > 0 ? std::sqrt(std::max(1.0, chisq / static_cast<double>(t.dof))) : 1.0;
    t.slope_err_scaled = t.slope_err * birge;
    t.z_scaled = t.slope / t.slope_err_scaled;
    return t;
}

Trend log_trend(std::span<const double> x, std::span<const double> y, std::span<const double> err) {
    const std::size_t n = std::min({x.size(), y.size(), err.size()});
    std::vector<double> xs, ly, le;
    for (std::size_t k = 0; k < n; ++k)
        if (y[k] > 0) {
            xs.push_back(x[k]);
            ly.push_back(std::log(y[k]));
            le.push_back(err[k] / y[k]);
        }
    return weighted_trend(xs, ly, le);
}

}  // namespace edwards
