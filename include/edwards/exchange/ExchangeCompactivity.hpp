// X_E at energies the scene names (exchange.E_target): the roots of the sampler's MBAR curve <E>(T*) on the
// flat and raw measures, each beside the reference count's root for the same energy and measure.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/match/CompactivityEstimate.hpp"

namespace edwards {

/// One energy on one measure: the sampler's X_E and, with a reference count, the count's.
struct TargetCompactivity {
    CompactivityEstimate sampler;
    std::optional<CompactivityEstimate> exact;
    /// (X_sampler - X_count) / sqrt(X_err_sampler^2 + X_err_count^2); NaN unless both were found.
    double z = NAN;
};

/// exchange.E_target as energy targets "E_target[k]", given without error (X_E_err is the sampler's own).
std::vector<EnergyTarget> energy_targets(const std::vector<double>& E_target);

/// Each of the sampler's estimates (invert_exchange's at `targets`: per target, flat then raw, roots in
/// the columns' range [T*_min, T*_max]) beside, if `reference` is given, invert_count's root over the
/// counted states for the same energy, measure and range (200 resamples of its quenches, as verify's
/// count), and z.
std::vector<TargetCompactivity> compactivity_at(const ExchangeResult& r, const std::vector<CompactivityEstimate>& sampler,
                                                const std::vector<EnergyTarget>& targets,
                                                const EnumerationResult* reference);

/// results.compactivity: [{target, measure, E_target, X_E, X_E_err, ..., exact: {...} or null, z}].
nlohmann::json compactivity_json(const std::vector<TargetCompactivity>& c);
/// A line per energy and measure for the stdout table.
std::string compactivity_table(const std::vector<TargetCompactivity>& c);

}  // namespace edwards
