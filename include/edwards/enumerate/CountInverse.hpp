// X_E from a state count: where the canonical <E>_X over the counted states equals a target energy, on the
// flat, raw (1/|det' H|) and basin measures, with bootstrap errors over the quenches.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/match/CompactivityEstimate.hpp"

namespace edwards {

/// The seed of invert_count's resamples that verify and the exchange protocol both use.
inline constexpr std::uint64_t count_inverse_seed = 23;

/// X_E for every target on the three measures of canonical_table (per target: flat, raw, basin),
/// searched in [X_min, X_max]. X_err_method is the spread of the root over `n_bootstrap` resamples of
/// the quenches (a state absent from a resample drops out, as in canonical_table): how much the
/// rarely found states move X_E; it tends to 0 on a complete count.
std::vector<CompactivityEstimate> invert_count(const EnumerationResult& r, const std::vector<EnergyTarget>& targets,
                                               double X_min, double X_max, std::size_t n_bootstrap,
                                               std::uint64_t seed);

}  // namespace edwards
