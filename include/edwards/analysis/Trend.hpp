// A trend across independent measurements: the weighted least-squares line through (x, y +- err),
// its slope with the slope's error, and the z-score that tells a rise from a fall from no trend.
#pragma once
#include <cmath>
#include <cstddef>
#include <span>

namespace edwards {

struct Trend {
    double slope = NAN, slope_err = NAN;          ///< dy/dx (or d ln y / dx for log_trend) and its error
    double intercept = NAN, intercept_err = NAN;  ///< at x = 0
    double z = NAN;                               ///< slope / slope_err
    double chi2 = NAN;                            ///< of the line: sum ((y - line) / err)^2
    std::size_t dof = 0;                          ///< points - 2
    double p_value = NAN;                         ///< P(chi2' >= chi2) for dof >= 1; NaN at dof = 0
    /// slope_err widened by the Birge ratio sqrt(chi2 / dof) where it is above 1 (a line that does not
    /// fit the points says less about their trend than its formal error claims), and z with it.
    double slope_err_scaled = NAN, z_scaled = NAN;
    /// Rises (z_scaled > 2), falls (z_scaled < -2), or neither at two sigma.
    int sign() const { return z_scaled > 2 ? 1 : (z_scaled < -2 ? -1 : 0); }
};

/// y = intercept + slope x, weights 1/err^2 (errors taken as known: the slope's error is not rescaled
/// by the fit's chi2, which is reported instead). Points with a non-finite x, y or err, or err <= 0,
/// are skipped; below two distinct x the trend is all NaN.
Trend weighted_trend(std::span<const double> x, std::span<const double> y, std::span<const double> err);

/// The trend of ln y (y > 0; errors err / y, to first order): a slope of 10 means y grows by a factor
/// e per 0.1 in x. Points with y <= 0 are skipped. For quantities that span decades (T_eff from 1 to
/// 100 MPa).
Trend log_trend(std::span<const double> x, std::span<const double> y, std::span<const double> err);

}  // namespace edwards
