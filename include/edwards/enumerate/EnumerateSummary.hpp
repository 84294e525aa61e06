// The results of an enumeration as one typed value: states, completeness, canonical averages, S(E); JSON and table views.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/RunCost.hpp"

#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/EntropyCurve.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/enumerate/RichnessEstimate.hpp"

namespace edwards {

/// How the ensemble is evaluated from the count.
struct EnsembleParams {
    std::size_t X_points = 25;                     ///< log-spaced X grid
    double X_min_over_spread = 1e-2, X_max_over_spread = 1e2;  ///< X range over E_max - E_min
    std::size_t n_bootstrap = 200;                 ///< resamples of the quenches (canonical errors)
    std::uint64_t seed = 17;                       ///< of the bootstrap
    EntropyCurveParams entropy;
};

/// Everything an enumeration reports, in reduced units (energies and X in G d_L^3, P in G,
/// eigenvalues in G d_L). json() is the "results" part of summary.json; table() the stdout text.
struct EnumerateSummary {
    EnumerationResult result;
    RichnessEstimate richness;
    double weighted_states = 0;  ///< sum over states of 1 / |Aut s| (48 copies of a generic state count 48/48)
    double E_spread = 0;         ///< E_max - E_min over the states [G d_L^3]
    std::vector<CanonicalPoint> canonical;
    EntropyCurve entropy;

    /// results of the enumerate protocol; with a coverage target also `target` (target_coverage,
    /// coverage, target_met, stopped_by, blocks, quenches, max_quenches, cost) and target_met and cost
    /// beside `coverage`.
    nlohmann::json json() const;
    std::string table() const;

  private:
    nlohmann::json json_without_target() const;
    nlohmann::json target_json() const;
    bool target_met() const;  ///< the coverage reached config.target_coverage
    RunCost cost() const;     ///< FIRE and Newton iterations of every quench, x N, the count's seconds
};

/// Richness, canonical averages on the X grid and S(E) of an enumeration.
EnumerateSummary summarise_enumeration(EnumerationResult result, const EnsembleParams& prm);

}  // namespace edwards
