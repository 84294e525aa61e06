// The verification's X_E from counted or sampled states (measure "count" or "exchange") of the sheared system.
#include "edwards/protocol/VerifyStates.hpp"

#include <fmt/format.h>

#include "edwards/enumerate/CanonicalAverage.hpp"
#include "edwards/enumerate/CountInverse.hpp"
#include "edwards/enumerate/EnumerateSummary.hpp"
#include "edwards/protocol/CountStage.hpp"

namespace edwards {

namespace {


/// Diagnostics of a count: it passes when Chao1 expects fewer than one state unfound, or at most 2% of
/// them (each counts once in the flat measure, however small its basin).
std::pair<bool, std::string> count_diagnostics(const RichnessEstimate& r) {
    const double unfound = r.chao1 - double(r.observed);
    const double missing = r.chao1 > 0 ? unfound / r.chao1 : 1.0;
    const bool pass = r.observed > 0 && (unfound < 1 || missing <= 0.02);
    return {pass, fmt::format("count {}: {} states found, Chao1 {:.1f} [{:.1f}, {:.1f}] ({:.1f} states, {:.1f}% "
                              "unfound; fewer than 1 or at most 2% passes), coverage 1 - n1/K = {:.6f}",
                              pass ? "complete" : "incomplete", r.observed, r.chao1, r.chao1_lo, r.chao1_hi, unfound,
                              100 * missing, r.coverage)};
}

/// The chi-squared test of the quenched copies' state frequencies at each measure's quenched X_E.
void canonical_fits(const EnumerationResult& r, VerifySummary& out, const std::vector<CompactivityEstimate>& est) {
    const auto& is = out.shear.first().inherent_structures;
    if (!is) return;
    for (const CompactivityEstimate& e : est) {
        if (e.target != "quenched" || !e.found()) continue;
        const std::vector<double> lw = measure_log_weights(r, e.measure);
        out.canonical_fits.push_back({e.measure, e.X, canonical_fit_test(r, lw, e.X, is->energies)});
    }
}

void on_count(const VerifyScene& cfg, double T_eff, const std::vector<EnergyTarget>& targets, RunContext& ctx,
              VerifySummary& out) {
    const EnumerationConfig& sys = cfg.states.system;
    EnumerationResult r = count_states(sys, "count", ctx.quiet);
    write_counted_states(ctx.out_dir / "states.xyz", r, cfg.states.material);
    EnsembleParams ep;
    ep.n_bootstrap = cfg.count_bootstrap;
    const EnumerateSummary s = summarise_enumeration(std::move(r), ep);
    out.estimates = invert_count(s.result, targets, cfg.search_min_over_T_eff * T_eff,
                                 cfg.search_max_over_T_eff * T_eff, cfg.count_bootstrap, count_inverse_seed);
    canonical_fits(s.result, out, out.estimates);
    std::tie(out.diagnostics_pass, out.diagnostics) = count_diagnostics(s.richness);
    out.states_results = s.json();
    out.states_results["states_xyz"] = "states.xyz";
}

void on_exchange(const VerifyScene& cfg, double T_eff, const std::vector<EnergyTarget>& targets, RunContext& ctx,
                 VerifySummary& out) {
    ExchangeScene x = cfg.states;
    std::vector<double> T_star;
    for (double f : cfg.T_star_over_T_eff) T_star.push_back(f * T_eff);
    x.exchange.ladder = x.ladder_for(T_star);
    const ExchangeOutcome o = run_exchange_stage(x, ctx, targets);
    out.estimates = o.estimates;
    if (o.reference) {
        out.reference_estimates = invert_count(*o.reference, targets, T_star.front(), T_star.back(),
                                               cfg.count_bootstrap, count_inverse_seed);
        canonical_fits(*o.reference, out, out.reference_estimates);
    }
    out.diagnostics_pass = o.analysis.equilibrated;
    out.diagnostics = o.analysis.verdict;
    if (o.reference && !o.analysis.exact_passed)
        out.caveats.push_back("the sampler's own exact test against the reference count failed in some column "
                              "(exchange.exact_test)");
    if (o.target && !o.target->met)
        out.caveats.push_back(fmt::format("the exchange's target was not met in its budget of {} rounds "
                                          "(exchange.target)", o.target->max_rounds));
    out.states_results = exchange_stage_json(o);
}

}  // namespace

void verify_on_states(const VerifyScene& cfg, double T_eff, RunContext& ctx, VerifySummary& out) {
    const ShearSummary::Run& sh = out.shear.first();
    std::vector<EnergyTarget> targets;
    if (const auto& is = sh.inherent_structures)
        targets.push_back({"quenched", is->energy.mean, is->energy.standard_error});
    targets.push_back({"sheared", sh.energy.mean, sh.energy.standard_error});
    if (cfg.measure == "count")
        on_count(cfg, T_eff, targets, ctx, out);
    else
        on_exchange(cfg, T_eff, targets, ctx, out);
}

}  // namespace edwards
