// A shear that measures until a target relative error: the scene's target and budget, the block rule, the outcome.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "edwards/core/RunCost.hpp"
#include "edwards/protocol/TargetBlocks.hpp"

namespace edwards {

/// shear.target_rel_error (on T_eff) and shear.target_rel_error_E (on <E>), with their budget. With
/// a target, each (model, rate) first measures measure_strain, then extends every replica's
/// measurement in blocks (next_block_strain) until each target is met or the budget runs out.
struct ShearTarget {
    double rel_error_T_eff = 0;     ///< T_eff_err / |T_eff| to reach, in (0, 1); 0: no target
    double rel_error_E = 0;         ///< E_mean_err / |E_mean| to reach, in (0, 1); 0: no target
    double max_measure_strain = 0;  ///< budget: measurement strain of each replica (>= measure_strain)
    double max_wall_seconds = 0;    ///< budget: seconds of the run's shear stages, summed over replicas (0: none)
    bool active() const { return rel_error_T_eff > 0 || rel_error_E > 0; }
};

/// One result's target and the relative error it reached.
struct TargetResult {
    double target_rel_error = 0;
    double rel_error = 0;  ///< error / |value| as reported (inf for a zero value)
    bool met() const { return rel_error <= target_rel_error; }
};

/// The outcome of a (model, rate) that had a target.
struct ShearTargetOutcome {
    std::optional<TargetResult> T_eff, E_mean;
    /// MD steps of its shear runs (pre-shear, transient and measurement, summed over replicas; the
    /// preparation is not counted), steps x N, and their seconds summed over replicas plus the seconds
    /// of the stopping rule's estimates.
    RunCost cost;
    double measure_strain = 0;  ///< reached by each replica
    int blocks = 0;             ///< extensions after the first measure_strain
    /// The largest lag of T_eff's fit [samples], pinned at the estimator's choice for the first
    /// measurement (a tenth of it) so that the estimate keeps one definition as the run grows: with a
    /// largest lag that grows with the run (the default), the error of D does not fall with strain
    /// (about 10 independent windows per tracer at any length), and the estimate moves with the window.
    std::size_t max_lag = 0;
    /// "target" (met), "max_measure_strain" or "max_wall_seconds" (the budget that ran out).
    std::string stopped_by;
    /// Every target met.
    bool met() const { return (!T_eff || T_eff->met()) && (!E_mean || E_mean->met()); }
};

/// How many more samples each replica of a (model, rate) measures next, `done` samples
/// `strain_per_sample` apart measured and `seconds` spent: next_block_strain in samples, clipped to
/// tg.max_measure_strain. 0 when it stops, with `stopped_by` set: "target" (every ratio <= 1),
/// "max_measure_strain", or "max_wall_seconds" (checked before each block, so the seconds can
/// exceed it by up to one block); else `stopped_by` is cleared.
long next_block_samples(const ShearTarget& tg, double measure_strain, const std::vector<double>& ratios,
                        double strain_per_sample, long done, double seconds, std::string& stopped_by);

/// `o` with the results' relative errors as the summary reports them (for the targets tg has).
ShearTargetOutcome with_errors(const ShearTarget& tg, ShearTargetOutcome o, double T_eff, double T_eff_err,
                               double E_mean, double E_mean_err);

}  // namespace edwards
