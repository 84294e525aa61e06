// The exchange run's outputs: the "results" JSON of summary.json, the stdout table, the run.h5 series.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "edwards/exchange/ExchangeAnalysis.hpp"

namespace edwards {

class H5Output;

/// Ladder, diagnostics (per-pair acceptance, round trips, tau_int, effective samples, equipartition at
/// the bottom, costs), per-column raw and flat averages, the visited states, and with a reference the
/// exact test (results.exact_test: [{T_star, E_raw, E_raw_err, E_raw_exact, E_flat, E_flat_err,
/// E_flat_exact, ...}]). Reduced units (G d_L^3); NaN is written as null.
nlohmann::json exchange_json(const ExchangeResult& r, const ExchangeAnalysis& a, const EnumerationResult* reference);

std::string exchange_table(const ExchangeResult& r, const ExchangeAnalysis& a);

/// exchange/rung_<k>/{E, E_jammed, replica} and exchange/column_<m>/visit per sample.
void write_exchange_h5(H5Output& h5, const ExchangeResult& r);

}  // namespace edwards
