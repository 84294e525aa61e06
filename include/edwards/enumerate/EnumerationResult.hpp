// The outcome of an enumeration: the distinct rigid states, every quench's outcome, convergence statistics.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "edwards/enumerate/EnumeratedState.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"

namespace edwards {

/// Outcome codes of a quench other than a rigid state's index (>= 0).
enum QuenchOutcome : std::int32_t {
    outcome_saddle = -1,
    outcome_floppy = -2,
    outcome_unjammed = -3,
    outcome_not_converged = -4,  ///< Newton did not reach the force tolerance
};

struct EnumerationResult {
    EnumerationConfig config;
    double L = 0;                        ///< box side [d_L]
    std::vector<EnumeratedState> states;  ///< distinct rigid states, in order of discovery
    std::vector<std::int32_t> outcome;   ///< per quench: state index, or a QuenchOutcome
    std::size_t rigid = 0, rigid_with_rattlers = 0, saddle = 0, floppy = 0, unjammed = 0, not_converged = 0;
    double max_residual = 0;             ///< largest final residual of a converged quench
    double mean_fire_iterations = 0, mean_newton_iterations = 0;
    double seconds = 0;                  ///< wall time of the quenches and deduplication
    std::size_t extension_blocks = 0;    ///< blocks after `quenches` (config.target_coverage)

    /// Distinct rigid states after each quench (the discovery curve), K entries.
    std::vector<std::size_t> discovery_curve() const;
    /// 1-based index of the quench that found the last new state (0 if none).
    std::size_t last_discovery() const;
};

/// Runs cfg.quenches quenches from uniform random starts (threads over batches), classifies and
/// deduplicates them in quench order: the result does not depend on the thread count (nor on the
/// batch). With cfg.target_coverage, more quenches in blocks until the coverage meets it or the budget.
/// Throws InputError for a bad configuration (n outside [2, enumeration_dense_limit], phi outside
/// (0, 1), no quench).
EnumerationResult run_enumeration(const EnumerationConfig& cfg,
                                  const std::function<void(std::size_t done)>& progress = nullptr);

/// The Good-Turing coverage 1 - n1 / K of a count so far (estimate_richness over all its quenches).
double count_coverage(const EnumerationResult& r);

}  // namespace edwards
