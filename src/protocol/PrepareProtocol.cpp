// Prepare protocol: the replicas on threads, their packings into run.h5 and packings/, the printed table.
#include "edwards/protocol/PrepareProtocol.hpp"

#include <atomic>
#include <cstdio>
#include <functional>

#include <fmt/format.h>

#include "edwards/core/Parallel.hpp"
#include "edwards/core/Progress.hpp"

namespace edwards {

namespace {

std::string packing_name(const std::string& model, double P_Pa) {
    return fmt::format("{}_{}MPa", model, fmt::format("{:g}", P_Pa / 1e6));
}

}  // namespace

PrepareSummary prepare_packings(const PrepareScene& cfg, bool quiet) {
    struct Job { std::string model; int replica; std::vector<PreparedPacking> result; };
    std::vector<Job> jobs;
    for (const auto& m : cfg.models)
        for (int r = 0; r < cfg.replicas; ++r) jobs.push_back({m, r, {}});

    // Replicas are independent (seed + replica), so the results do not depend on the thread count.
    std::atomic<long> done{0};
    Progress progress("prepare", static_cast<long>(jobs.size()), !quiet);
    run_parallel(
        jobs.size(), cfg.threads,
        [&](std::size_t k) {
            PrepareConfig c = cfg.base;
            c.frictional = jobs[k].model == "frictional";
            c.seed = cfg.base.seed + static_cast<std::uint64_t>(jobs[k].replica);
            jobs[k].result = run_prepare(c);
            ++done;
        },
        progress.enabled() ? std::function<void()>([&] { progress.update(done.load(), "packings"); })
                           : nullptr);
    progress.finish();

    PrepareSummary out;
    out.material = cfg.base.material;
    for (const auto& model : cfg.models)
        for (std::size_t ip = 0; ip < cfg.base.pressures_Pa.size(); ++ip) {
            PrepareSummary::Group g{model, cfg.base.pressures_Pa[ip], {}};
            for (const auto& job : jobs)
                if (job.model == model)
                    g.replicas.push_back({fmt::format("{}_r{}", packing_name(model, g.pressure_Pa), job.replica),
                                          cfg.base.seed + job.replica, job.result[ip]});
            out.groups.push_back(std::move(g));
        }
    return out;
}

PrepareSummary run_prepare_protocol(const PrepareScene& cfg, RunContext& ctx) {
    PrepareSummary out = prepare_packings(cfg, ctx.quiet);
    out.write_h5(ctx.h5);
    if (cfg.write_packings) out.write_packings(ctx.out_dir);
    std::fputs(out.table().c_str(), stdout);
    std::fputs("errors are standard errors over replicas (independent random starts); residual = max |F_i| / mean "
               "contact force\n", stdout);
    return out;
}

}  // namespace edwards
