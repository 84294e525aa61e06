// An exchange run extended until its target (see ExchangeTarget.hpp).
#include "edwards/protocol/ExchangeTarget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace edwards {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// X_E_err / |X_E| of a flat-measure estimate (inf without a root).
double flat_rel_error(const TargetCompactivity& t) {
    return t.sampler.found() ? relative_error(t.sampler.X, t.sampler.X_err) : inf;
}

/// |z| / threshold of a column's prediction check; inf without a z (no error yet: nothing to claim).
double prediction_ratio(const ColumnEstimate& col, const ExchangeAnalysis& a) {
    const double q = std::abs(col.E_raw_predicted_z) / a.prediction_sigma;
    return std::isfinite(q) ? q : inf;
}

}  // namespace

std::vector<double> exchange_target_ratios(const ExchangeTarget& t, const ExchangeAnalysis& a,
                                           const std::vector<TargetCompactivity>& c) {
    std::vector<double> ratios;
    if (t.rel_error_X_E > 0)
        for (const TargetCompactivity& x : c)
            if (x.sampler.measure == "flat") ratios.push_back(flat_rel_error(x) / t.rel_error_X_E);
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
                                              const ExchangeAnalysis& a, const std::vector<TargetCompactivity>& c) {
    ExchangeTargetOutcome o;
    o.target = t;
    for (const TargetCompactivity& x : c)
        if (x.sampler.measure == "flat") o.rel_error_X_E = std::max(o.rel_error_X_E, flat_rel_error(x));
    for (const ColumnEstimate& col : a.columns) o.prediction_ok = o.prediction_ok && prediction_ratio(col, a) <= 1.0;
    std::vector<double> ratios = exchange_target_ratios(t, a, c);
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
    nlohmann::json j;
    j["target_rel_error_X_E"] = o.target.rel_error_X_E > 0 ? nlohmann::json(o.target.rel_error_X_E) : nlohmann::json(nullptr);
    j["target_prediction"] = o.target.prediction;
    j["rel_error_X_E"] = std::isfinite(o.rel_error_X_E) ? nlohmann::json(o.rel_error_X_E) : nlohmann::json(nullptr);
    j["prediction_ok"] = o.prediction_ok;
    j["target_met"] = o.met;
    j["stopped_by"] = o.stopped_by;
    j["blocks"] = o.blocks;
    j["production_rounds"] = o.production_rounds;
    j["max_rounds"] = o.max_rounds;
    j["cost"] = {{"steps", o.cost.steps}, {"atom_steps", o.cost.atom_steps}, {"wall_seconds", o.cost.wall_seconds}};
    j["cost_definition"] = "steps: MD steps of every replica, equilibration included (the count and the starts' quenches "
                           "not counted); atom_steps: steps x N; wall_seconds: the exchange run's, its looks at the "
                           "errors included";
    return j;
}

void annotate_compactivity(nlohmann::json& compactivity, const ExchangeTargetOutcome& o) {
    if (!(o.target.rel_error_X_E > 0)) return;
    for (nlohmann::json& e : compactivity) {
        if (e.value("measure", "") != "flat") continue;
        const double X = e["X_E"].is_number() ? e["X_E"].get<double>() : NAN;
        const double err = e["X_E_err"].is_number() ? e["X_E_err"].get<double>() : NAN;
        const double rel = relative_error(X, err);
        e["target_rel_error"] = o.target.rel_error_X_E;
        e["rel_error"] = std::isfinite(rel) ? nlohmann::json(rel) : nlohmann::json(nullptr);
        e["target_met"] = rel <= o.target.rel_error_X_E;
        e["cost"] = {{"steps", o.cost.steps}, {"atom_steps", o.cost.atom_steps}, {"wall_seconds", o.cost.wall_seconds}};
    }
}

std::string exchange_target_table(const ExchangeTargetOutcome& o) {
    std::string what;
    if (o.target.rel_error_X_E > 0)
        what += fmt::format("X_E (flat) to {:.3g} relative: reached {:.3g}; ", o.target.rel_error_X_E, o.rel_error_X_E);
    if (o.target.prediction) what += fmt::format("prediction check {}; ", o.prediction_ok ? "passed" : "FAILED");
    return fmt::format("target {}: {}{} production rounds after {} block(s) (budget {}), stopped by {}; cost {} steps, "
                       "{:.3g} atom-steps, {:.1f} s\n",
                       o.met ? "met" : "NOT met", what, o.production_rounds, o.blocks, o.max_rounds, o.stopped_by,
                       o.cost.steps, static_cast<double>(o.cost.atom_steps), o.cost.wall_seconds);
}

}  // namespace edwards
