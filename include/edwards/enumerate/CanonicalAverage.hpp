// Canonical averages <E>_X over a list of states under a weight (flat, basin, 1/|det' H|), with bootstrap errors.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/enumerate/EnumerationResult.hpp"

namespace edwards {

/// <E>_X = sum_s w_s E_s e^{-E_s/X} / sum_s w_s e^{-E_s/X}, w_s = exp(log_w[s]) (log-sum-exp, so
/// weights spanning hundreds of decades are fine; log_w = -inf is weight 0). X [same unit as E] > 0;
/// X = +inf gives the plain weighted mean. NaN for an empty list or all weights 0.
double canonical_average(const std::vector<double>& E, const std::vector<double>& log_w, double X);

/// The probabilities p_s = w_s e^{-E_s/X} / sum_t w_t e^{-E_t/X} that canonical_average averages over
/// (log-sum-exp; log_w = -inf is 0), for a finite X > 0. Empty for an empty list, NaN where every weight is 0.
std::vector<double> canonical_probabilities(const std::vector<double>& E, const std::vector<double>& log_w, double X);

/// <E>_X under the three measures at one X, each with a bootstrap standard error over quenches.
struct CanonicalPoint {
    double X = 0;  ///< [G d_L^3]
    double E_flat = 0, E_flat_err = 0;    ///< w_s = 48 / |Aut s| (PHYSICS.md section 5, flat)
    double E_basin = 0, E_basin_err = 0;  ///< w_s = quench frequency
    double E_detH = 0, E_detH_err = 0;    ///< w_s = (48 / |Aut s|) / |det' H_s| (det in G d_L units)
};

/// The three averages on the grid `X`, errors by `n_bootstrap` resamples of the K quenches (a state
/// absent from a resample drops out of all three measures, so the flat and 1/|det' H| errors measure
/// how much the rarely found states matter; on a complete count they tend to 0).
std::vector<CanonicalPoint> canonical_table(const EnumerationResult& r, const std::vector<double>& X,
                                            std::size_t n_bootstrap, std::uint64_t seed);

struct Resample;
/// How often each state of r occurs in one resample of its quenches (`resample.counts` per quench),
/// into `count` (one entry per state, overwritten).
void resampled_state_counts(const EnumerationResult& r, const Resample& resample, std::vector<double>& count);

/// log weights of the three measures, one per state of r (flat, basin, detH).
std::vector<double> flat_log_weights(const EnumerationResult& r);
std::vector<double> basin_log_weights(const EnumerationResult& r);
std::vector<double> det_h_log_weights(const EnumerationResult& r);
/// One state's log weight under the raw (T_aux -> 0) measure: ln(48 / |Aut s|) - ln |det' H_s|.
double det_h_log_weight(const EnumeratedState& s);
/// The log weights of a measure by name: "flat", "raw" (det_h) or "basin"; InputError otherwise.
std::vector<double> measure_log_weights(const EnumerationResult& r, const std::string& measure);

}  // namespace edwards
