// Sigma(E) binned, S(E) = ln Sigma(E), and X_E(E) = 1/S'(E) from a smooth fit with a bootstrap band.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace edwards {

struct EntropyCurveParams {
    std::size_t bins = 0;               ///< energy bins; 0: ceil(sqrt(states)), at least 3
    std::size_t min_states_per_bin = 3; ///< fewer distinct states in a bin: too sparse for the fit
    std::size_t grid_points = 21;       ///< E points of X_E over the fitted range
    std::size_t n_bootstrap = 200;      ///< resamples of the states for the band
    std::uint64_t seed = 7;
};

/// Sigma_k = sum of the flat weights (normalised so that a state without symmetry counts 1:
/// w_s = 1 / |Aut s|) of the states in bin k of [E_min, E_max]; S_k = ln Sigma_k. The fit is
/// weighted least squares of S(E) by a quadratic (a line with two usable bins) over the bins with
/// at least min_states_per_bin states (weights = states in the bin: var ln n ~ 1/n); X_E = 1/S'(E)
/// on a grid of the fitted range. The band is 1/S' at the 84th and 16th percentiles of S' over
/// resamples of the states (with replacement); where that S' band contains 0 (near the maximum of
/// S, where X_E changes sign through infinity) the band is unbounded (NaN). Outside [fit_E_lo, fit_E_hi], and in any listed sparse bin, the
/// count is too sparse for a derivative.
struct EntropyCurve {
    std::vector<double> edges;          ///< bins + 1 edges [G d_L^3]
    std::vector<std::size_t> states;    ///< distinct states per bin
    std::vector<double> sigma;          ///< weighted count per bin
    std::vector<double> S;              ///< ln sigma (NaN for an empty bin)
    std::vector<std::size_t> sparse_bins;
    bool fitted = false;
    int degree = 0;
    double fit_E_lo = 0, fit_E_hi = 0;
    std::vector<double> E_grid, X_E, X_E_lo, X_E_hi;  ///< [G d_L^3]
};

/// E [G d_L^3] and weights (1/|Aut|) of the distinct states.
EntropyCurve entropy_curve(const std::vector<double>& E, const std::vector<double>& weight,
                           const EntropyCurveParams& prm);

}  // namespace edwards
