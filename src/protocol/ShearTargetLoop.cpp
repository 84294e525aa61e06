// The shear protocol's measurement to a target error: looks at the errors, blocks, budget (see ShearJobs.hpp).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "ShearJobs.hpp"
#include "ShearRecordArchive.hpp"
#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/ReplicaError.hpp"
#include "edwards/core/Distributed.hpp"

namespace edwards::shear_jobs {

namespace {

/// The achieved-to-target ratios of the errors a (model, rate) has targets for (ShearScene::target),
/// from the estimators its summary reports (overall_estimate, replica_blocking). `max_lag` 0 (the
/// first look) is set to the largest lag the estimator chose.
std::vector<double> target_ratios(const ShearScene& cfg, double P, const std::vector<const Job*>& js,
                                  std::size_t& max_lag) {
    std::vector<double> ratios;
    if (cfg.target.rel_error_T_eff > 0) {
        const ResponseEstimate est = overall_estimate(cfg, P, js, max_lag);
        if (max_lag == 0) max_lag = est.window.last_lag;
        const BootstrapValue T = est.T_eff;
        ratios.push_back(relative_error(T.value, T.error) / cfg.target.rel_error_T_eff);
    }
    if (cfg.target.rel_error_E > 0) {
        const BlockingResult E = replica_blocking(per_replica(js, &ShearRecord::energy));
        ratios.push_back(relative_error(E.mean, E.standard_error) / cfg.target.rel_error_E);
    }
    return ratios;
}

/// One (model, rate) measured to its target: its jobs, its outcome so far, the seconds of its looks.
struct TargetGroup {
    std::vector<const Job*> js;
    std::vector<std::size_t> index;  ///< into the jobs
    ShearTargetOutcome out;
    double look_seconds = 0;
    double worst = 0;  ///< the largest achieved / target error ratio at the last look
};

/// next_block_samples for `g`, timing its look at the errors.
long next_samples(const ShearScene& cfg, double P, TargetGroup& g) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<double> ratios = target_ratios(cfg, P, g.js, g.out.max_lag);
    g.worst = ratios.empty() ? 0.0 : *std::max_element(ratios.begin(), ratios.end());
    g.look_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ShearRecord& r0 = g.js.front()->record();
    double seconds = g.look_seconds;
    for (const Job* j : g.js) seconds += j->record().wall_seconds;
    seconds = root_value(seconds);  // a wall-clock budget decides alike on every rank
    return next_block_samples(cfg.target, cfg.base.measure_strain, ratios, r0.shear_rate * r0.dt_sample,
                              static_cast<long>(r0.t.size()), seconds, g.out.stopped_by);
}

}  // namespace

std::map<std::pair<std::string, double>, ShearTargetOutcome> extend_to_target(const ShearScene& cfg, double P,
                                                                             std::vector<Job>& jobs, bool quiet) {
    std::vector<TargetGroup> groups;
    for (const auto& model : cfg.models)
        for (double I : cfg.inertial_numbers) {
            TargetGroup g;
            g.js = group(jobs, model, I);
            for (const Job* j : g.js) g.index.push_back(static_cast<std::size_t>(j - jobs.data()));
            groups.push_back(std::move(g));
        }
    std::vector<TargetGroup*> open;
    for (TargetGroup& g : groups) open.push_back(&g);
    while (!open.empty()) {
        std::vector<std::pair<std::size_t, long>> block;  // (job, samples)
        std::vector<TargetGroup*> still;
        for (TargetGroup* g : open) {
            const long n = next_samples(cfg, P, *g);
            if (n == 0) continue;
            for (std::size_t k : g->index) block.emplace_back(k, n);
            ++g->out.blocks;
            still.push_back(g);
            if (!quiet)
                std::fprintf(stderr, "shear: %s I = %g: error %.3g times the target after strain %.4g; extending "
                             "by %ld samples (block %d)\n", g->js.front()->model.c_str(), g->js.front()->I, g->worst,
                             g->js.front()->record().strain.back(), n, g->out.blocks);
        }
        // Each run is extended on the rank that holds it; the others receive its record.
        run_distributed(
            block.size(), cfg.threads, [&](std::size_t b) { jobs[block[b].first].run->extend(block[b].second); },
            [&](std::size_t b) { return shear_record_bytes(jobs[block[b].first].record()); },
            [&](std::size_t b, const std::string& bytes) { jobs[block[b].first].rec = shear_record_from_bytes(bytes); },
            nullptr, [&](std::size_t b) { return job_rank(block[b].first); });
        open = std::move(still);
    }
    std::map<std::pair<std::string, double>, ShearTargetOutcome> outcomes;
    for (TargetGroup& g : groups) {
        ShearTargetOutcome& o = g.out;
        o.cost.wall_seconds = g.look_seconds;
        for (const Job* j : g.js) {
            o.cost.steps += j->record().steps;
            o.cost.atom_steps += j->record().steps * static_cast<long>(cfg.n);
            o.cost.wall_seconds += j->record().wall_seconds;
        }
        const ShearRecord& r0 = g.js.front()->record();
        o.measure_strain = r0.strain.empty() ? 0.0 : r0.strain.back();
        outcomes[{g.js.front()->model, g.js.front()->I}] = o;
    }
    for (Job& j : jobs) {
        if (!j.run) continue;  // run on another rank: its record was received
        j.rec = j.run->take_record();
        j.run.reset();
    }
    return outcomes;
}

}  // namespace edwards::shear_jobs
