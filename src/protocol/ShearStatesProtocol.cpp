// The shear_states protocol: the shear protocol's sweep once per state, then T_eff and T_k against phi.
#include "edwards/protocol/ShearStatesProtocol.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "edwards/core/Ranks.hpp"

namespace edwards {

namespace {

/// The trends of one (model, rate) across the states that ran it.
ShearStatesSummary::PhiTrend phi_trend(const std::vector<std::vector<ShearTrendPoint>>& states, const std::string& model,
                                       double I) {
    ShearStatesSummary::PhiTrend t;
    t.model = model;
    t.inertial_number = I;
    std::vector<double> rates;
    for (const std::vector<ShearTrendPoint>& points : states)
        for (const ShearTrendPoint& p : points)
            if (p.model == model && p.inertial_number == I) {
                t.phi.push_back(p.phi_mean);
                t.T_eff.push_back(p.T_eff);
                t.T_eff_err.push_back(p.T_eff_err);
                t.T_k.push_back(p.T_k);
                t.T_k_err.push_back(p.T_k_err);
                rates.push_back(p.shear_rate);
            }
    t.one_shear_rate = std::all_of(rates.begin(), rates.end(), [&](double g) { return g == rates.front(); });
    t.T_eff_trend = log_trend(t.phi, t.T_eff, t.T_eff_err);
    t.T_k_trend = log_trend(t.phi, t.T_k, t.T_k_err);
    return t;
}

}  // namespace

ShearStatesSummary measure_shear_states(const ShearStatesScene& cfg, bool quiet, const CheckpointOptions* checkpoint) {
    ShearStatesSummary out;
    std::vector<std::vector<ShearTrendPoint>> points;
    for (const ShearState& st : cfg.states) {
        if (!cfg.only_state.empty() && st.name != cfg.only_state) continue;
        out.states.push_back(st);
        if (st.loaded) {
            out.summaries.emplace_back();
            points.push_back(st.loaded->points);
            continue;
        }
        if (!quiet && is_root_rank()) std::fprintf(stderr, "shear_states: state %s\n", st.name.c_str());
        ShearSummary s = measure_shear(cfg.state_scene(st), quiet, checkpoint, st.name + "_");
        s.label = st.name;
        points.push_back(trend_points(s));
        out.summaries.emplace_back(std::move(s));
    }
    if (out.states.size() >= 2)
        for (const std::string& model : cfg.shear.models)
            for (double I : cfg.shear.inertial_numbers) out.trends.push_back(phi_trend(points, model, I));
    return out;
}

ShearStatesSummary run_shear_states_protocol(const ShearStatesScene& cfg, RunContext& ctx) {
    std::optional<CheckpointOptions> ck;
    if (ctx.checkpoint) {
        ck = *ctx.checkpoint;
        ck->interval_seconds = cfg.shear.checkpoint_seconds;
    }
    ShearStatesSummary s = measure_shear_states(cfg, ctx.quiet, ck ? &*ck : nullptr);
    for (const std::optional<ShearSummary>& st : s.summaries)
        if (st) st->write_outputs(ctx.h5, ctx.out_dir);  // a loaded state's series stay in its own run
    std::fputs(s.table().c_str(), stdout);
    return s;
}

}  // namespace edwards
