// X_E as the root of a measure's <E>(X) = E_target: the target, the estimate with its error budget, and
// the bracketed root finder (GSL Brent on ln X) that the count and the exchange sampler share.
#pragma once
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace edwards {

/// An energy to match [G d_L^3]: its name ("quenched", "sheared"), mean and standard error.
struct EnergyTarget {
    std::string name;
    double E = 0, E_err = 0;
};

/// X_E for one target on one measure, searched in [X_min, X_max] [G d_L^3].
/// X_err_method is the spread of the root over the method's own bootstrap replicates (the count:
/// resampled quenches; the exchange: resampled replicas of the bottom rungs), X_err_target the
/// target's error through the slope, E_target_err / |d<E>/dX|, and X_err their quadrature sum (the
/// shear and the count or sampler are independent).
struct CompactivityEstimate {
    std::string target, measure;        ///< EnergyTarget::name; "flat", "raw" (1/|det' H|) or "basin"
    double E_target = 0, E_target_err = 0;
    double X = NAN, X_err = NAN, X_err_method = NAN, X_err_target = NAN;
    double slope = NAN;                 ///< d<E>/dX at X (central difference, +-0.1% in X) [1]
    double X_min = NAN, X_max = NAN;
    double E_at_min = NAN, E_at_max = NAN;  ///< the curve at the ends of the range
    std::size_t replicates = 0, failed_replicates = 0;  ///< bootstrap replicates without a root in range
    std::string outcome;                ///< "found", or why not
    bool found() const { return outcome == "found"; }
};

/// The X in [lo, hi] (0 < lo < hi) where curve(X) = E, by Brent's method on ln X to 1e-12 (GSL), or
/// NaN if curve(X) - E has the same sign (or is not finite) at both ends.
double bracketed_root(const std::function<double(double)>& curve, double E, double lo, double hi);

/// Completes `e` from the estimate of the root X (NaN: no root) and the curve: the ends of the
/// range, the slope, the error budget (X_err_method given) and the outcome ("found", or the target
/// below / above the range, with the curve's values there).
void finish_estimate(CompactivityEstimate& e, const std::function<double(double)>& curve, double X,
                     double X_err_method);

/// The estimate's fields as summary.json writes them (X as "X_E", the slope as "dE_dX").
nlohmann::json estimate_fields_json(const CompactivityEstimate& e);

}  // namespace edwards
