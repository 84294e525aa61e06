// Internal to src/exchange: what the top rows' quenched basins tell about a column (ExchangeAnalysis.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edwards/enumerate/StateCatalogue.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"

namespace edwards {

/// The top rung's basin statistics of column m (see ColumnEstimate); returns which top basins it found
/// (one flag per ExchangeResult::top_states, empty without top samples).
std::vector<std::uint8_t> top_mobility(const ExchangeResult& r, std::size_t m, ColumnEstimate& c);

/// What the basins column m found predict for its <E>_raw at the flat measure's weights: over the
/// states its bottom weighed (`bottom_seen`, per run state; `bottom` the run states' catalogue) and the
/// top row's basins (`top_seen`, from top_mobility) that the bottom never weighed, the canonical raw
/// average (ColumnEstimate::E_raw_predicted) and those unseen basins' shares and shifts
/// (ColumnEstimate::top_unseen). After the column's averages.
void basin_prediction(const ExchangeResult& r, const StateCatalogue& bottom,
                      const std::vector<std::uint8_t>& bottom_seen, const std::vector<std::uint8_t>& top_seen,
                      ColumnEstimate& c);

}  // namespace edwards
