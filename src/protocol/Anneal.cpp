// The anneal protocol: preparation, unit mapping, trunk and branches on threads, descent and Hessian of the
// end states.
#include "edwards/protocol/Anneal.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include "edwards/core/Error.hpp"
#include "edwards/core/Distributed.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "AnnealResultArchive.hpp"
#include "JobCheckpoint.hpp"

namespace edwards {

std::string to_string(EnergyUnit unit) {
    switch (unit) {
        case EnergyUnit::seed:
            return "seed";
        case EnergyUnit::G_d3:
            return "G_d3";
        case EnergyUnit::J:
            return "J";
    }
    return "?";
}

double energy_unit_in_reduced(EnergyUnit unit, double seed_mean_energy, double E_prepared, const Units& u) {
    switch (unit) {
        case EnergyUnit::seed:
            return E_prepared / seed_mean_energy;
        case EnergyUnit::G_d3:
            return 1.0;
        case EnergyUnit::J:
            return 1.0 / u.energy();
    }
    return NAN;
}

namespace {

/// Independent noise streams per (replica, branch): splitmix64 of the combined key.
std::uint64_t stream_seed(std::uint64_t seed, int replica, int branch) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull +
                      static_cast<std::uint64_t>(replica) * 0xD1B54A32D192ED03ull +
                      static_cast<std::uint64_t>(branch + 1) * 0x8CB92BA72F3D8DD7ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

std::vector<ScheduleSegment> scaled(std::vector<ScheduleSegment> segs, double unit) {
    for (auto& g : segs) {
        g.to.T_star *= unit;
        g.to.T_aux *= unit;
    }
    return segs;
}

std::vector<Vec3> wrapped_positions(const Particles& p, const PeriodicBox& box) {
    std::vector<Vec3> xs;
    xs.reserve(p.size());
    for (const Vec3& x0 : p.x) {
        Vec3 x = x0;
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        box.wrap(x, img);
        xs.push_back(x);
    }
    return xs;
}

/// <E> over the last `fraction` of a path's samples, blocked.
SeriesError tail_energy(const std::vector<SamplerSample>& series, double fraction) {
    const std::size_t n = series.size();
    const std::size_t first = n - std::min(n, static_cast<std::size_t>(std::ceil(fraction * double(n))));
    std::vector<double> tail;
    for (std::size_t q = first; q < n; ++q) tail.push_back(series[q].E);
    return blocked_error(tail, 8);
}

/// Everything the jobs share: the packing, units, c, the schedule in G d^3, the sampler's parameters.
struct AnnealSetup {
    SamplerParams sampler;
    HertzNormal law;
};

/// Prepare the packing and fill the run's constants in `res`; returns what every job needs.
AnnealSetup prepare_run(const AnnealConfig& cfg, AnnealResult& res) {
    if (cfg.prepare.frictional)
        throw InputError("run_anneal: the flat sampler needs a conservative (frictionless) packing");
    if (cfg.prepare.pressures_Pa.size() != 1)
        throw InputError(fmt::format("run_anneal: exactly one preparation pressure is needed, got {}",
                                     cfg.prepare.pressures_Pa.size()));
    if (cfg.replicas < 1)
        throw InputError(fmt::format("run_anneal: replicas must be >= 1, got {}", cfg.replicas));

    res.packing = run_prepare(cfg.prepare).at(0);
    if (!res.packing.report.converged)
        throw PhysicsError("run_anneal: the preparation did not converge (pressure or force tolerance)");
    if (cfg.target_phi > 0) {
        res.packing = rescale_to_phi(res.packing, cfg.target_phi, cfg.prepare);
        if (!res.packing.report.converged)
            throw PhysicsError(fmt::format("run_anneal: the packing rescaled to phi = {} did not relax to the "
                                           "force tolerance (residual {})",
                                           cfg.target_phi, res.packing.report.residual));
    }
    const Units u(cfg.prepare.material);
    const ReducedElastic el(cfg.prepare.material.poisson_ratio);
    const double P = cfg.prepare.pressures_Pa[0] / u.stress;
    const std::size_t n = res.packing.particles.size();
    res.E_prepared = res.packing.report.energy_per_particle * double(n);
    res.energy_unit = energy_unit_in_reduced(cfg.energy_unit, cfg.seed_mean_energy, res.E_prepared, u);
    res.c = cfg.c_factor * jammed_energy_constant(P, el.E_star);
    res.contact_time = hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
    res.friction = cfg.friction_per_contact_time / res.contact_time;

    const double unit = res.energy_unit;
    const Schedule trunk({cfg.trunk_start.T_star * unit, cfg.trunk_start.T_aux * unit},
                         scaled(cfg.trunk, unit));
    std::vector<ScheduleBranch> branches;
    for (const auto& b : cfg.branches)
        branches.push_back({b.name, Schedule(trunk.end(), scaled(b.segments, unit)), b.descent});
    res.schedule = ScheduleTree(trunk, branches);

    AnnealSetup setup{cfg.sampler, HertzNormal{el.E_star}};
    setup.sampler.friction = res.friction;
    // A cap on dt for states without contacts (U is flat there, omega_max = 0): the Hertz contact
    // time at the pressure. Jammed states take about 0.2 t_c from omega_max, so the cap binds only
    // when the packing unjams (found on the full-length seed path: Z -> 0 at phi = 0.6496).
    if (!std::isfinite(setup.sampler.dt_max)) setup.sampler.dt_max = res.contact_time;
    EdwardsSampler<PeriodicBox> probe(res.packing.particles, res.packing.box, setup.law, res.c, cfg.skin,
                                      setup.sampler, 0);
    res.prepared_hessian = probe.hessian(cfg.hessian_zero_tol);
    long per_replica = trunk.total_steps();
    for (const auto& b : branches) per_replica += b.path.total_steps();
    res.total_steps = per_replica * cfg.replicas;
    return setup;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The steps of every job of the run, for its progress and for steps_resumed.
struct StepCount {
    std::atomic<long> done{0}, resumed{0};
    /// A job's step reporter: its first report is where it starts (its checkpoint's step on a
    /// resume, else 0); `last` is the job's own last report.
    std::function<void(long)> job(long& last) {
        return [this, &last, first = true](long step) mutable {
            if (first) resumed += step;
            first = false;
            done += step - last;
            last = step;
        };
    }
};

using AnnealSampler = EdwardsSampler<PeriodicBox>;

/// What both phases read: the scene, the shared constants, the checkpoints, the step count.
struct AnnealPhase {
    const AnnealConfig& cfg;
    const AnnealSetup& setup;
    const CheckpointOptions* checkpoint;
    StepCount& steps;
    std::function<void()> poll;
};

/// Phase 1: the trunk of every replica into res.replicas; each replica's sampler at the trunk's end
/// into `at_trunk_end`. Each job on its rank (Distributed.hpp); the others receive its result and
/// its sampler.
void run_trunks(const AnnealPhase& ph, AnnealResult& res, std::vector<std::optional<AnnealSampler>>& at_trunk_end) {
    const AnnealConfig& cfg = ph.cfg;
    const Schedule& trunk = res.schedule.trunk;
    const std::size_t R = static_cast<std::size_t>(cfg.replicas);
    res.replicas.resize(R);
    at_trunk_end.resize(R);
    auto replica_sampler = [&](std::size_t r) {
        AnnealReplicaResult& rr = res.replicas[r];
        rr.replica = static_cast<int>(r);
        rr.noise_seed = stream_seed(cfg.prepare.seed, static_cast<int>(r), -1);
        return AnnealSampler(res.packing.particles, res.packing.box, ph.setup.law, res.c, cfg.skin,
                             ph.setup.sampler, rr.noise_seed);
    };
    run_distributed(
        R, cfg.threads,
        [&](std::size_t r) {
            const auto t0 = std::chrono::steady_clock::now();
            AnnealReplicaResult& rr = res.replicas[r];
            AnnealSampler s = replica_sampler(r);
            long last = 0;
            // The saved end state is where every branch of the replica starts.
            JobCheckpoint(ph.checkpoint, fmt::format("trunk_r{}", r))
                .run_path(s, trunk, rr.trunk, ph.steps.job(last), [&] { s.thermalize(trunk.start().T_aux); });
            rr.trunk_positions = wrapped_positions(s.particles(), s.box());
            rr.trunk_wall_seconds = seconds_since(t0);
            at_trunk_end[r].emplace(std::move(s));
        },
        [&](std::size_t r) { return anneal_trunk_bytes(res.replicas[r], *at_trunk_end[r]); },
        [&](std::size_t r, const std::string& bytes) {
            AnnealSampler s = replica_sampler(r);
            read_anneal_trunk(bytes, res.replicas[r], s);
            at_trunk_end[r].emplace(std::move(s));
        },
        ph.poll);
}

/// Phase 2: every (replica, branch) from its replica's trunk end state, with its own noise stream;
/// the descent and Hessian of its end state.
void run_branches(const AnnealPhase& ph, AnnealResult& res,
                  const std::vector<std::optional<AnnealSampler>>& at_trunk_end) {
    const AnnealConfig& cfg = ph.cfg;
    const auto& branches = res.schedule.branches;
    const std::size_t R = res.replicas.size(), B = branches.size();
    for (auto& rr : res.replicas) rr.branches.resize(B);
    run_distributed(
        R * B, cfg.threads,
        [&](std::size_t k) {
            const std::size_t r = k / B, b = k % B;
            const auto t0 = std::chrono::steady_clock::now();
            AnnealSampler s = *at_trunk_end[r];
            AnnealBranchResult& br = res.replicas[r].branches[b];
            br.name = branches[b].name;
            long last = 0;
            // Saved before the descent, which is deterministic and redone on a resume.
            JobCheckpoint(ph.checkpoint, fmt::format("r{}_{}", r, br.name))
                .run_path(s, branches[b].path, br.series, ph.steps.job(last), [&] {
                    s.reseed(stream_seed(cfg.prepare.seed, static_cast<int>(r), static_cast<int>(b)));
                });
            br.E_annealed = s.totals().energy;
            br.E_tail = tail_energy(br.series, cfg.tail_fraction);
            if (branches[b].descent) {
                br.descent = s.descend(cfg.descent);
                br.descended = true;
            }
            br.hessian = s.hessian(cfg.hessian_zero_tol);
            br.positions = wrapped_positions(s.particles(), s.box());
            br.wall_seconds = seconds_since(t0);
        },
        [&](std::size_t k) { return anneal_branch_bytes(res.replicas[k / B].branches[k % B]); },
        [&](std::size_t k, const std::string& bytes) {
            res.replicas[k / B].branches[k % B] = anneal_branch_from_bytes(bytes);
        },
        ph.poll);
}

}  // namespace

AnnealResult run_anneal(const AnnealConfig& cfg, const std::function<void(long, long)>& progress,
                        const CheckpointOptions* checkpoint) {
    const auto t_start = std::chrono::steady_clock::now();
    AnnealResult res;
    const AnnealSetup setup = prepare_run(cfg, res);
    StepCount steps;
    const AnnealPhase phase{cfg, setup, checkpoint, steps, [&] {
                                if (progress) progress(steps.done.load(), res.total_steps);
                            }};
    std::vector<std::optional<AnnealSampler>> at_trunk_end;
    run_trunks(phase, res, at_trunk_end);
    run_branches(phase, res, at_trunk_end);
    phase.poll();
    res.steps_resumed = steps.resumed.load();
    res.wall_seconds = seconds_since(t_start);
    return res;
}

}  // namespace edwards
