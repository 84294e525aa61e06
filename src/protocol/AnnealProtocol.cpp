// Anneal protocol: run the schedule tree on the prepared packing; its series into run.h5, its table on stdout.
#include "edwards/protocol/AnnealProtocol.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "edwards/core/Progress.hpp"

namespace edwards {

AnnealSummary run_anneal_protocol(const AnnealScene& cfg, RunContext& ctx) {
    AnnealSummary out;
    out.config = cfg.config;
    out.steps_scale = cfg.steps_scale;
    out.T_eff = cfg.T_eff;
    out.sheared_mean_energy = cfg.sheared_mean_energy;
    out.sheared_energy_std = cfg.sheared_energy_std;
    const AnnealConfig& a = cfg.config;
    const Units u(a.prepare.material);
    Progress progress("anneal", 0, !ctx.quiet);
    std::optional<CheckpointOptions> ck;
    if (ctx.checkpoint) {
        ck = *ctx.checkpoint;
        ck->interval_seconds = cfg.checkpoint_seconds;
    }
    out.result = run_anneal(
        a, [&](long done, long total) { progress.update(done, fmt::format("of {} MD steps", total)); },
        ck ? &*ck : nullptr);
    progress.finish();
    const AnnealResult& res = out.result;
    out.unit = {to_string(a.energy_unit), res.energy_unit, res.energy_unit * u.energy()};
    out.write_h5(ctx.h5);
    out.write_end_states(ctx.out_dir);

    std::fputs(out.table().c_str(), stdout);
    std::fputs(
        fmt::format(
            "final E after T_aux -> 0 (descent); +- standard error over {} replicas; E_prep = prepared "
            "packing = {:.6g} {}; negative eig. = negative eigenvalues of the Hessian per replica "
            "(rattlers and translations discounted); unjammed = end states without a force-bearing "
            "network (every particle a rattler); rigid = mechanically stable end states (no floppy or "
            "negative mode)\n",
            res.replicas.size(), out.unit(res.E_prepared), out.unit.name)
            .c_str(),
        stdout);
    return out;
}

}  // namespace edwards
