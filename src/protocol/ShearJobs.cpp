// The shear protocol's jobs run: the packings (one per model and replica, shared by the rates), the
// common-phi pre-shears, and every (model, rate, replica) shear (see ShearJobs.hpp).
#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "edwards/core/Distributed.hpp"
#include "edwards/core/Progress.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "ShearCheckpoint.hpp"
#include "ShearJobs.hpp"
#include "ShearRecordArchive.hpp"

namespace edwards::shear_jobs {

namespace {

/// The packing of one (model, replica), prepared at the shear's pressure.
PreparedPacking prepare_packing(const ShearScene& cfg, const std::string& model, int replica) {
    PrepareConfig pc;
    pc.material = cfg.base.material;
    pc.n = cfg.n;
    pc.pressures_Pa = {cfg.base.pressure_Pa};
    pc.frictional = model == "frictional";
    pc.mu = cfg.base.mu;
    pc.restitution = cfg.base.restitution;
    pc.skin = cfg.base.skin;
    pc.seed = cfg.base.seed + static_cast<std::uint64_t>(replica);
    pc.from = cfg.base.from;
    return run_prepare(pc)[0];
}

/// The packings of the jobs, one per (model, replica), prepared once (on the worker threads, by the
/// first job to ask) and shared by its `uses` jobs: each gets a copy but the last, which takes the
/// stored packing (at N = 10^6 a packing is 0.11 GB; a copy nobody will use again is that much peak).
class PackingCache {
public:
    /// `uses`: how often this process takes each (model, replica)'s packing (the last take gets the stored
    /// copy itself).
    PackingCache(const ShearScene& cfg, std::map<std::pair<std::string, int>, std::size_t> uses)
        : m_cfg(cfg), m_uses(std::move(uses)) {}

    PreparedPacking take(const std::string& model, int replica) {
        const std::pair<std::string, int> key{model, replica};
        {
            std::lock_guard<std::mutex> lk(m_mutex);
            auto it = m_slots.find(key);
            if (it != m_slots.end()) return hand_out(key, it->second);
        }
        PreparedPacking pk = prepare_packing(m_cfg, model, replica);
        std::lock_guard<std::mutex> lk(m_mutex);
        // Another job may have prepared it meanwhile: then its packing (the same bits) is the one kept.
        return hand_out(key, m_slots.emplace(key, Slot{std::move(pk), 0}).first->second);
    }

private:
    struct Slot {
        PreparedPacking packing;
        std::size_t taken = 0;
    };
    PreparedPacking hand_out(const std::pair<std::string, int>& key, Slot& s) {
        const auto it = m_uses.find(key);
        const std::size_t uses = it == m_uses.end() ? 0 : it->second;
        if (++s.taken < uses) return s.packing;
        if (s.taken > uses) throw std::logic_error("PackingCache: a packing taken more often than its uses");
        return std::move(s.packing);
    }

    const ShearScene& m_cfg;
    const std::map<std::pair<std::string, int>, std::size_t> m_uses;
    std::mutex m_mutex;
    std::map<std::pair<std::string, int>, Slot> m_slots;
};

/// The shear configuration of one job: its model, rate (shear_rate_of), seed and tracer forces; P the
/// reduced pressure.
ShearConfig job_config(const ShearScene& cfg, const Job& j, double P) {
    ShearConfig sc = cfg.base;
    sc.frictional = j.model == "frictional";
    sc.shear_rate = shear_rate_of(cfg, j.I, P);
    sc.seed = cfg.base.seed + static_cast<std::uint64_t>(j.replica);
    for (std::size_t t = 0; t < sc.tracers.size(); ++t) sc.tracers[t].force = cfg.tracer_force_over_Pd2[t] * P;
    return sc;
}

}  // namespace

double shear_rate_of(const ShearScene& cfg, double I, double P) {
    const double P_I = cfg.rate_pressure_Pa > 0 ? cfg.rate_pressure_Pa / Units(cfg.base.material).stress : P;
    return I * std::sqrt(P_I);
}

std::vector<Job> run_jobs(const ShearScene& cfg, bool common_phi, bool quiet, const CheckpointOptions* ck,
                          const std::string& prefix) {
    const double P = cfg.base.pressure_Pa / Units(cfg.base.material).stress;
    std::vector<Job> jobs;
    for (const auto& m : cfg.models)
        for (double I : cfg.inertial_numbers)
            for (int r = 0; r < cfg.replicas; ++r) jobs.push_back({m, I, r, {}, 0.0, nullptr});
    auto name = [&](const Job& j) { return job_checkpoint_name(prefix, j); };
    auto phi_name = [&](const Job& j) { return name(j) + "_preshear"; };

    // Packings: one per (model, replica), shared by the rates (prepared once, on the worker threads).
    // Each is used by this rank's jobs of it (twice each with common_phi: the pre-shear, then the run),
    // but for the stages a resume loads from their checkpoints.
    std::map<std::pair<std::string, int>, std::size_t> uses;
    for (std::size_t k = 0; k < jobs.size(); ++k)
        if (job_rank(k) == rank_index())
            uses[{jobs[k].model, jobs[k].replica}] +=
                (common_phi && !will_load(ck, phi_name(jobs[k]))) + !will_load(ck, name(jobs[k]));
    PackingCache packings(cfg, std::move(uses));
    auto packing = [&](const Job& j) { return packings.take(j.model, j.replica); };
    RunControl stop_only;
    if (ck) stop_only.stop = ck->stop;

    // With checkpoints, each pre-shear's volume fraction is kept (a resume does not repeat the stage).
    std::map<std::pair<std::string, double>, double> group_phi;
    if (common_phi) {
        run_distributed(
            jobs.size(), cfg.threads,
            [&](std::size_t k) {
                const JobCheckpoint c(ck, phi_name(jobs[k]));
                if (load_phi(c, jobs[k].preshear_phi)) return;
                if (c.stop_requested()) throw Interrupted("stopped before a job started");
                PreparedPacking pk = packing(jobs[k]);
                jobs[k].preshear_phi =
                    run_preshear(job_config(cfg, jobs[k], P), std::move(pk.particles), pk.box, &stop_only).phi;
                save_phi(c, jobs[k].preshear_phi);
            },
            [&](std::size_t k) { return sealed_bytes("phi", [&](ArchiveWriter& a) { a.put(jobs[k].preshear_phi); }); },
            [&](std::size_t k, const std::string& b) {
                read_sealed(b, "phi", [&](ArchiveReader& a) { jobs[k].preshear_phi = a.get_double(); });
            });
        std::map<std::pair<std::string, double>, int> group_size;
        for (const Job& j : jobs) group_phi[{j.model, j.I}] += j.preshear_phi, ++group_size[{j.model, j.I}];
        for (auto& [key, phi] : group_phi) phi /= group_size.at(key);
    }

    std::atomic<long> done{0};
    Progress progress("shear", static_cast<long>(jobs.size()), !quiet);
    // Each job on its rank; the others receive its record (a run to a target error stays on its rank).
    // A job is resumed from its checkpoint (its record, or its run between two samples) or started; its
    // measurement checkpoints every ck->interval_seconds and on a stop request; a finished job keeps its
    // record (with a target: its run, which the extensions continue).
    run_distributed(
        jobs.size(), cfg.threads,
        [&](std::size_t k) {
            Job& j = jobs[k];
            ShearConfig sc = job_config(cfg, j, P);
            if (common_phi) sc.phi = group_phi.at({j.model, j.I});
            const JobCheckpoint c(ck, name(j));
            bool ran = false;
            if (load_job(c, sc, j)) {
                if (cfg.target.active() && !j.run)  // a finished record cannot be extended
                    throw InputError(fmt::format("--resume: checkpoint '{}.ckpt' holds a finished record where a run "
                                                 "to a target error was expected",
                                                 name(j)));
            } else {
                if (c.stop_requested()) throw Interrupted("stopped before a job started");
                PreparedPacking pk = packing(j);
                j.run = std::make_unique<ShearRun>(sc, std::move(pk.particles), pk.box, stop_only);
                ran = true;
            }
            if (j.run) {
                ran = ran || j.run->samples_due() > 0;
                if (!j.run->finish(c.control([&] { save_run(c, *j.run); }))) interrupt_run(c, *j.run);
                if (!cfg.target.active()) {
                    j.rec = j.run->take_record();
                    j.run.reset();
                    save_record(c, j.rec);
                } else if (ran) {
                    save_run(c, *j.run);  // kept for its extensions (ShearTargetLoop.cpp)
                }
            }
            ++done;
        },
        [&](std::size_t k) { return shear_record_bytes(jobs[k].record()); },
        [&](std::size_t k, const std::string& b) { jobs[k].rec = shear_record_from_bytes(b); },
        progress.enabled() ? std::function<void()>([&] { progress.update(done.load(), "shear runs"); })
                           : nullptr);
    progress.finish();
    return jobs;
}

}  // namespace edwards::shear_jobs
