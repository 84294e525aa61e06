// Exchange protocol: the reference count, force-balanced starts, the exchange run, its analysis, outputs.
#include "edwards/protocol/ExchangeProtocol.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <functional>
#include <optional>

#include "edwards/core/Progress.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/exchange/ExchangeCompactivity.hpp"
#include "edwards/exchange/ExchangeInverse.hpp"
#include "edwards/exchange/ExchangeReport.hpp"
#include "edwards/exchange/StartMemory.hpp"
#include "edwards/protocol/CountStage.hpp"

namespace edwards {

namespace {

/// `count` random starts quenched to force balance (FIRE on E, then Newton): the replicas' first states.
std::vector<Particles> balanced_starts(const EnumerationConfig& sys, std::size_t count, const PeriodicBox& box,
                                       const HertzNormal& law) {
    std::vector<Particles> starts;
    const double L = box.lengths().x();
    for (std::size_t k = 0; k < count; ++k) {
        Random rng(quench_seed(sys.seed ^ 0x57a27ull, k));
        Particles p = enumeration_start(sys.n, sys.radius_ratio, L, rng);
        quench_to_balance(p, box, law, sys.quench);
        starts.push_back(std::move(p));
    }
    return starts;
}

}  // namespace

ExchangeOutcome run_exchange_stage(const ExchangeScene& cfg, RunContext& ctx, const std::vector<EnergyTarget>& targets) {
    const EnumerationConfig& sys = cfg.system;
    const double L = enumeration_box_length(sys.n, sys.radius_ratio, sys.phi);
    const PeriodicBox box(Vec3(L, L, L));
    const HertzNormal law{1.0 / (1.0 - sys.poisson_ratio)};

    ExchangeOutcome o;
    if (sys.quenches > 0) {
        o.reference = count_states(sys, "count", ctx.quiet);
        write_counted_states(ctx.out_dir / "states.xyz", *o.reference, cfg.material);
    }

    std::optional<CheckpointOptions> ck;
    if (ctx.checkpoint) {
        ck = *ctx.checkpoint;
        ck->interval_seconds = cfg.checkpoint_seconds;
    }
    const std::vector<Particles> starts = balanced_starts(sys, cfg.starts, box, law);
    Progress progress("exchange", cfg.exchange.equilibration_rounds + cfg.exchange.rounds, !ctx.quiet);
    std::function<long(const ExchangeResult&)> look;  // with a target: the run so far, more rounds or none
    if (cfg.target.active())
        look = [&](const ExchangeResult& sofar) {
            const ExchangeResult r = without_start_memory(sofar);
            const ExchangeAnalysis a = analyse_exchange(r, nullptr, cfg.analysis);  // never the exact values
            const std::vector<CompactivityEstimate> x =
                cfg.target.rel_error_X_E > 0 ? invert_exchange(r, a, cfg.analysis, targets)
                                             : std::vector<CompactivityEstimate>{};
            return next_block_rounds(exchange_target_ratios(cfg.target, a, x),
                                     r.rounds_done - cfg.exchange.equilibration_rounds, cfg.exchange.rounds,
                                     cfg.exchange.sample_every);
        };
    o.run = run_exchange(
        cfg.exchange, starts, box, law,
        [&](long done, long total) { progress.update(done, fmt::format("of {} rounds", total)); }, ck ? &*ck : nullptr,
        look);
    progress.finish();
    write_exchange_h5(ctx.h5, o.run);  // every sample, with each replica's first round at the top
    o.run = without_start_memory(o.run);
    o.analysis = analyse_exchange(o.run, o.reference ? &*o.reference : nullptr, cfg.analysis);
    if (!targets.empty()) o.estimates = invert_exchange(o.run, o.analysis, cfg.analysis, targets);
    if (cfg.target.active()) o.target = exchange_target_outcome(cfg.target, o.run, o.analysis, o.estimates);
    return o;
}

nlohmann::json exchange_stage_json(const ExchangeOutcome& o) {
    nlohmann::json results = exchange_json(o.run, o.analysis, o.reference ? &*o.reference : nullptr);
    if (o.reference) results["states_xyz"] = "states.xyz";
    if (o.target) results["target"] = exchange_target_json(*o.target);
    return results;
}

nlohmann::json run_exchange_protocol(const ExchangeScene& cfg, RunContext& ctx) {
    const std::vector<EnergyTarget> targets = energy_targets(cfg.E_target);
    const ExchangeOutcome o = run_exchange_stage(cfg, ctx, targets);
    std::string text = exchange_table(o.run, o.analysis);
    nlohmann::json results = exchange_stage_json(o);
    if (!targets.empty()) {
        const std::vector<TargetCompactivity> c =
            compactivity_at(o.run, o.estimates, targets, o.reference ? &*o.reference : nullptr);
        results["compactivity"] = compactivity_json(c);
        text += compactivity_table(c);
        if (o.target) annotate_estimates(results["compactivity"], o.estimates, *o.target);
    }
    if (o.target) text += exchange_target_table(*o.target);
    std::fputs(text.c_str(), stdout);
    results["table"] = text;
    return results;
}

}  // namespace edwards
