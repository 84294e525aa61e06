// The shear protocol's measurement to a target error: looks at the errors, blocks, budget (see ShearJobs.hpp).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>

#include <fmt/format.h>

#include "ShearCheckpoint.hpp"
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

/// One run of a block: the job, and the samples its record holds when the block is done.
struct BlockRun {
    std::size_t job = 0;
    long samples = 0;
};

/// The run of `j` brought to `samples` samples (finishing first a measurement a stop interrupted),
/// checkpointed within (c.control) and at its end; a stop request saves it and throws Interrupted.
void extend_run(Job& j, long samples, const JobCheckpoint& c) {
    ShearRun& run = *j.run;
    const RunControl ctl = c.control([&] { save_run(c, run); });
    if (!run.finish(ctl)) interrupt_run(c, run);
    const long have = static_cast<long>(run.record().t.size());
    if (have > samples)
        throw InputError(fmt::format("--resume: shear job '{} I = {} replica {}' has {} samples, more than the {} of the "
                                     "block in progress: its checkpoint does not belong with the target loop's",
                                     j.model, j.I, j.replica, have, samples));
    if (have == samples) return;
    if (c.stop_requested()) interrupt_run(c, run);
    if (!run.extend(samples - have, ctl)) interrupt_run(c, run);
    save_run(c, run);
}

/// The loop's state: each group's outcome so far (blocks, pinned lag, why it stopped), the seconds
/// of its looks and its last error ratio, whether it is still open; the block in progress.
void save_loop(const JobCheckpoint& c, const std::vector<TargetGroup>& groups, const std::vector<TargetGroup*>& open,
               const std::vector<BlockRun>& block) {
    const std::vector<SamplerSample> none;
    c.save(ShearArchived{[&](ArchiveWriter& a) {
                             a.put(std::string("shear-target-loop"));
                             a.put(static_cast<std::int64_t>(groups.size()));
                             for (const TargetGroup& g : groups) {
                                 a.put(static_cast<std::int64_t>(g.out.blocks));
                                 a.put(static_cast<std::uint64_t>(g.out.max_lag));
                                 a.put(g.out.stopped_by);
                                 a.put(g.look_seconds);
                                 a.put(g.worst);
                                 a.put(std::find(open.begin(), open.end(), &g) != open.end());
                             }
                             a.put(static_cast<std::int64_t>(block.size()));
                             for (const BlockRun& b : block) {
                                 a.put(static_cast<std::int64_t>(b.job));
                                 a.put(static_cast<std::int64_t>(b.samples));
                             }
                         },
                         nullptr},
           none);
}

/// save_loop's state, if the run resumes and has one (false: none).
bool load_loop(const JobCheckpoint& c, std::vector<TargetGroup>& groups, std::vector<TargetGroup*>& open,
               std::vector<BlockRun>& block) {
    std::vector<SamplerSample> none;
    ShearArchived in{nullptr, [&](ArchiveReader& a) {
                         expect_tag(a, "shear-target-loop");
                         const std::string file = a.path().string();
                         if (a.get_int() != static_cast<std::int64_t>(groups.size()))
                             throw InputError(fmt::format("checkpoint '{}': target loop: another number of (model, rate) "
                                                          "groups", file));
                         open.clear();
                         for (TargetGroup& g : groups) {
                             g.out.blocks = static_cast<int>(a.get_int());
                             g.out.max_lag = static_cast<std::size_t>(a.get_uint());
                             g.out.stopped_by = a.get_string();
                             g.look_seconds = a.get_double();
                             g.worst = a.get_double();
                             if (a.get_bool()) open.push_back(&g);
                         }
                         const std::int64_t n = a.get_int();
                         std::size_t jobs = 0;
                         for (const TargetGroup& g : groups) jobs += g.index.size();
                         if (n < 0 || n > static_cast<std::int64_t>(jobs))
                             throw InputError(fmt::format("checkpoint '{}': target loop: a block of {} runs", file, n));
                         block.assign(static_cast<std::size_t>(n), {});
                         for (BlockRun& b : block) {
                             const std::int64_t k = a.get_int();
                             b.samples = a.get_int();
                             if (k < 0 || k >= static_cast<std::int64_t>(jobs) || b.samples < 1)
                                 throw InputError(fmt::format("checkpoint '{}': target loop: block entry (job {}, {} "
                                                              "samples) out of range", file, k, b.samples));
                             b.job = static_cast<std::size_t>(k);
                         }
                     }};
    return c.load(in, none);
}

}  // namespace

std::map<std::pair<std::string, double>, ShearTargetOutcome> extend_to_target(const ShearScene& cfg, double P,
                                                                             std::vector<Job>& jobs, bool quiet,
                                                                             const CheckpointOptions* ck,
                                                                             const std::string& prefix) {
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
    const JobCheckpoint loop_ck(ck, prefix + "shear_target_loop");
    std::vector<BlockRun> block;
    // A resume continues the block in progress (its runs finish it from their own checkpoints).
    bool resumed = load_loop(loop_ck, groups, open, block);
    while (resumed || !open.empty()) {
        if (!resumed) {
            block.clear();
            std::vector<TargetGroup*> still;
            for (TargetGroup* g : open) {
                const long n = next_samples(cfg, P, *g);
                if (n == 0) continue;
                for (std::size_t k : g->index)
                    block.push_back({k, static_cast<long>(jobs[k].record().t.size()) + n});
                ++g->out.blocks;
                still.push_back(g);
                if (!quiet)
                    std::fprintf(stderr, "shear: %s I = %g: error %.3g times the target after strain %.4g; extending "
                                 "by %ld samples (block %d)\n", g->js.front()->model.c_str(), g->js.front()->I, g->worst,
                                 g->js.front()->record().strain.back(), n, g->out.blocks);
            }
            open = std::move(still);
            save_loop(loop_ck, groups, open, block);
        }
        resumed = false;
        // Each run is extended on the rank that holds it; the others receive its record.
        run_distributed(
            block.size(), cfg.threads,
            [&](std::size_t b) { extend_run(jobs[block[b].job], block[b].samples, JobCheckpoint(ck, job_checkpoint_name(prefix, jobs[block[b].job]))); },
            [&](std::size_t b) { return shear_record_bytes(jobs[block[b].job].record()); },
            [&](std::size_t b, const std::string& bytes) { jobs[block[b].job].rec = shear_record_from_bytes(bytes); },
            nullptr, [&](std::size_t b) { return job_rank(block[b].job); });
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
