// An exchange run extended until its target (see ExchangeTarget.hpp).
#include "edwards/protocol/ExchangeTarget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "edwards/io/Summary.hpp"
#include "edwards/protocol/TargetBlocks.hpp"

namespace edwards {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// X_E_err_method / |X_E| of an estimate (inf without a root or an error).
double method_rel_error(const CompactivityEstimate& e) {
    return e.found() ? relative_error(e.X, e.X_err_method) : inf;
}

/// |z| / threshold of a column's prediction checks, the larger of the raw and the flat one; inf without
/// a z (no error yet: nothing to claim).
double prediction_ratio(const ColumnEstimate& col, const ExchangeAnalysis& a) {
    const double raw = std::abs(col.E_raw_predicted_z) / a.prediction_sigma;
    const double flat = std::abs(col.E_flat_predicted_z) / a.prediction_sigma;
    return std::isfinite(raw) && std::isfinite(flat) ? std::max(raw, flat) : inf;
}

}  // namespace

std::vector<double> exchange_target_ratios(const ExchangeTarget& t, const ExchangeAnalysis& a,
                                           const std::vector<CompactivityEstimate>& x) {
    std::vector<double> ratios;
    if (t.rel_error_X_E > 0)
        for (const CompactivityEstimate& e : x)
            if (e.measure == "flat") ratios.push_back(method_rel_error(e) / t.rel_error_X_E);
    if (t.prediction)
        for (const ColumnEstimate& col : a.columns) ratios.push_back(prediction_ratio(col, a));
    return ratios;
}

long next_block_rounds(const std::vector<double>& ratios, long done, long rounds, long sample_every) {
    const double block = next_block_strain(static_cast<double>(done), ratios, static_cast<double>(rounds));
    if (!(block > 0)) return 0;
    return std::max(static_cast<long>(std::ceil(block)), std::max(sample_every, 1L));
}

ExchangeTargetOutcome exchange_target_outcome(const ExchangeTarget& t, const ExchangeResult& r,
                                              const ExchangeAnalysis& a, const std::vector<CompactivityEstimate>& x) {
    ExchangeTargetOutcome o;
    o.target = t;
    for (const CompactivityEstimate& e : x)
        if (e.measure == "flat") o.rel_error_X_E = std::max(o.rel_error_X_E, method_rel_error(e));
    for (const ColumnEstimate& col : a.columns) o.prediction_ok = o.prediction_ok && prediction_ratio(col, a) <= 1.0;
    std::vector<double> ratios = exchange_target_ratios(t, a, x);
    o.met = std::all_of(ratios.begin(), ratios.end(), [](double q) { return q <= 1.0; });
    o.stopped_by = o.met ? "target" : "max_rounds";
    o.blocks = r.extension_blocks;
    o.production_rounds = r.rounds_done - r.params.equilibration_rounds;
    o.max_rounds = std::max(r.params.rounds, r.params.max_rounds);
    o.cost.steps = r.rounds_done * r.params.steps_per_round * static_cast<long>(r.params.ladder.rungs());
    o.cost.atom_steps = static_cast<long>(r.atom_steps);
    o.cost.wall_seconds = r.wall_seconds;
    return o;
}

nlohmann::json exchange_target_json(const ExchangeTargetOutcome& o) {
    return {{"target_rel_error_X_E", o.target.rel_error_X_E > 0 ? nlohmann::json(o.target.rel_error_X_E) : nullptr},
            {"target_prediction", o.target.prediction},
            {"rel_error_X_E", finite_or_null(o.rel_error_X_E)},
            {"prediction_ok", o.prediction_ok},
            {"target_met", o.met},
            {"stopped_by", o.stopped_by},
            {"blocks", o.blocks},
            {"production_rounds", o.production_rounds},
            {"max_rounds", o.max_rounds},
            {"cost", cost_json(o.cost)},
            {"cost_definition", "steps: MD steps of every replica, equilibration included (the count and the starts' "
                                "quenches not counted); atom_steps: steps x N; wall_seconds: the exchange run's, its "
                                "looks at the errors included"}};
}

void annotate_estimates(nlohmann::json& json, const std::vector<CompactivityEstimate>& estimates,
                        const ExchangeTargetOutcome& o) {
    if (!(o.target.rel_error_X_E > 0)) return;
    for (std::size_t k = 0; k < estimates.size() && k < json.size(); ++k) {
        if (estimates[k].measure != "flat") continue;
        const double rel = method_rel_error(estimates[k]);
        nlohmann::json& e = json[k];
        e["target_rel_error"] = o.target.rel_error_X_E;
        e["rel_error"] = finite_or_null(rel);
        e["target_met"] = rel <= o.target.rel_error_X_E;
        e["cost"] = cost_json(o.cost);
    }
}

std::string exchange_target_table(const ExchangeTargetOutcome& o) {
    std::string what;
    if (o.target.rel_error_X_E > 0)
        what += fmt::format("X_E (flat, the sampler's error) to {:.3g} relative: reached {:.3g}; ", o.target.rel_error_X_E,
                            o.rel_error_X_E);
    if (o.target.prediction) what += fmt::format("prediction check {}; ", o.prediction_ok ? "passed" : "FAILED");
    return fmt::format("target {}: {}{} production rounds after {} block(s) (budget {}), stopped by {}; cost {} steps, "
                       "{:.3g} atom-steps, {:.1f} s\n",
                       o.met ? "met" : "NOT met", what, o.production_rounds, o.blocks, o.max_rounds, o.stopped_by,
                       o.cost.steps, static_cast<double>(o.cost.atom_steps), o.cost.wall_seconds);
}

}  // namespace edwards
