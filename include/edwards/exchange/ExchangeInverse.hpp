// X_E from an exchange run: where the sampler's MBAR curve <E>(T*) equals a target energy, on the flat and
// on the raw (1/|det' H|) measure, with bootstrap errors over the replicas.
#pragma once
#include <vector>

#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/match/CompactivityEstimate.hpp"

namespace edwards {

/// X_E for every target on both measures (per target: flat, then raw). The curve is the one of
/// CurvePoint: MBAR over the bottom rungs of every column, target the bottom rung at T* (T_aux = r_0
/// T*), observable the state energy of the rigid samples, weighed by |det' H| (flat) or 1 (raw). The
/// root is searched only inside the columns' range [T*_min, T*_max] (MBAR beyond it extrapolates);
/// X_err_method is the spread of the root over `prm.curve_bootstrap` bootstrap replicates (each re-solves
/// MBAR), their units the replicas as for the curve's errors (ExchangeAnalysisParams::curve_bootstrap).
/// Needs >= 2 columns; with one, every outcome says so.
std::vector<CompactivityEstimate> invert_exchange(const ExchangeResult& r, const ExchangeAnalysis& a,
                                                  const ExchangeAnalysisParams& prm,
                                                  const std::vector<EnergyTarget>& targets);

}  // namespace edwards
