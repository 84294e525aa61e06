// Internal to src/exchange: the MBAR views of an exchange run (continuous <E>(T*) and per-state flat weights).
#pragma once
#include <vector>

#include "edwards/exchange/ExchangeAnalysis.hpp"

namespace edwards {

/// <E>(T*) raw and flat by MBAR over the bottom rungs (CurvePoint), errors by block bootstrap with the
/// columns' block lengths.
std::vector<CurvePoint> mbar_curve(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                   const ExchangeAnalysisParams& prm);

/// StateWeight of every visited state, with block-bootstrap errors (blocks as for the columns).
std::vector<StateWeight> state_weights(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                       const ExchangeAnalysisParams& prm);

}  // namespace edwards
