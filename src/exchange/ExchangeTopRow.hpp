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

/// The top row's basins (`top_seen`, from top_mobility) that the column's bottom never weighed
/// (`bottom_seen`, per run state; `bottom` the run states' catalogue), with their predicted shares and
/// shifts of <E>_raw (ColumnEstimate::top_unseen; after the column's averages).
void unseen_top_basins(const ExchangeResult& r, const StateCatalogue& bottom,
                       const std::vector<std::uint8_t>& bottom_seen, const std::vector<std::uint8_t>& top_seen,
                       ColumnEstimate& c);

}  // namespace edwards
