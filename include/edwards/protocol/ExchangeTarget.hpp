// An exchange run that goes on until its X_E errors reach a target (and, if asked, until every column's
// <E>_raw agrees with what its basins predict): the scene's target, the look at a run so far, the outcome.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/RunCost.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/match/CompactivityEstimate.hpp"

namespace edwards {

/// PREFIX.target_rel_error_X_E and PREFIX.target_prediction (PREFIX "exchange." or "verify.exchange."),
/// with the budget PREFIX.max_rounds (ExchangeParams::max_rounds). With a target the run first does its
/// `rounds`, then is looked at (without the reference count: the exact values never steer it) and
/// extended in blocks (next_block_rounds) until every target is met or the budget is spent.
struct ExchangeTarget {
    /// X_E_err_method / |X_E| to reach on the flat measure at every energy the stage inverts
    /// (exchange.E_target, or verify's sheared and quenched <E>), in (0, 1); 0: none. The method's
    /// error, the sampler's share: a target energy's own error (verify's, through the slope) does not
    /// fall with rounds. For exchange.E_target, given without error, it is X_E_err.
    double rel_error_X_E = 0;
    /// Also every column's two prediction checks (ColumnEstimate::prediction_ok, flat_prediction_ok): a
    /// column whose <E>_raw or <E>_flat is off what its basins predict has visited some of them too
    /// rarely, and its error bar does not hold.
    bool prediction = false;
    bool active() const { return rel_error_X_E > 0 || prediction; }
};

/// The achieved-to-target ratios of a run so far (<= 1: met): per flat-measure estimate,
/// (X_E_err_method / |X_E|) / rel_error_X_E (infinite where no root or no error); with `prediction`, per column
/// max(|E_raw_predicted_z|, |E_flat_predicted_z|) / prediction_sigma (infinite for a column missing
/// either z: without an error there is nothing to claim yet).
std::vector<double> exchange_target_ratios(const ExchangeTarget& t, const ExchangeAnalysis& a,
                                           const std::vector<CompactivityEstimate>& x);

/// The production rounds of the next block after `done` of them: next_block_strain in rounds (the
/// missing rounds if the error falls as rounds^-1/2, clamped to [rounds / 4, rounds]), at least one
/// sample interval; 0 where every ratio is <= 1. run_exchange clips it to the budget.
long next_block_rounds(const std::vector<double>& ratios, long done, long rounds, long sample_every);

/// What a run with a target reached, from the analysis it reports.
struct ExchangeTargetOutcome {
    ExchangeTarget target;
    double rel_error_X_E = 0;   ///< the largest X_E_err_method / |X_E| on the flat measure (inf: a root or error missing; 0: no energy)
    bool prediction_ok = true;  ///< every column has both z within the prediction check's threshold
    bool met = false;           ///< every target the scene set
    std::string stopped_by;     ///< "target" (met) or "max_rounds" (the budget ran out)
    long blocks = 0;            ///< extensions after `rounds`
    long production_rounds = 0, max_rounds = 0;
    RunCost cost;               ///< MD steps of all replicas, x N, and the run's seconds (looks included)
};

ExchangeTargetOutcome exchange_target_outcome(const ExchangeTarget& t, const ExchangeResult& r,
                                              const ExchangeAnalysis& a, const std::vector<CompactivityEstimate>& x);
/// results.target of the stage.
nlohmann::json exchange_target_json(const ExchangeTargetOutcome& o);
/// target_rel_error, rel_error (X_E_err_method / |X_E|), target_met and cost beside each flat-measure
/// entry of `json`, the JSON of `estimates` entry by entry (results.compactivity).
void annotate_estimates(nlohmann::json& json, const std::vector<CompactivityEstimate>& estimates,
                        const ExchangeTargetOutcome& o);
/// The stdout table's line.
std::string exchange_target_table(const ExchangeTargetOutcome& o);

}  // namespace edwards
