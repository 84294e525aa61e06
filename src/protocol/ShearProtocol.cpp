// Shear protocol: prepare, shear each (model, rate, replica), estimate D, chi, T_eff; sweep report.
#include "edwards/protocol/ShearProtocol.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/ReplicaError.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/core/Distributed.hpp"
#include "edwards/protocol/Run.hpp"
#include "edwards/protocol/RunContext.hpp"
#include "ShearJobs.hpp"

namespace edwards {

namespace {

using namespace shear_jobs;

/// Pool the z trajectories of the selected particles over the replicas of one (model, rate), as
/// views of the records' series (no copy: at N = 10^6 a copy is 0.64 GB). The tracers of one box are
/// not independent of each other, so the bootstrap unit is the replica (ts.unit), cut into
/// `time_blocks` stretches of time (response_options()).
using Pick = std::function<bool(const ShearRecord&, std::size_t)>;

TrajectorySet pool(const std::vector<const Job*>& jobs, const Pick& pick) {
    TrajectorySet ts;
    ts.dt = jobs.front()->record().dt_sample;
    std::size_t unit = 0;
    for (const Job* j : jobs) {
        bool any = false;
        for (std::size_t id = 0; id < j->record().z.size(); ++id)
            if (pick(j->record(), id)) {
                ts.views.emplace_back(j->record().z[id]);
                ts.unit.push_back(unit);
                any = true;
            }
        unit += any;
    }
    return ts;
}

/// Bootstrap units: each replica's run cut into 10 stretches of time. `max_lag` [samples]: the
/// largest lag of the fit (0: a tenth of the run, ResponseOptions' default).
ResponseOptions response_options(std::size_t max_lag = 0) {
    ResponseOptions o;
    o.time_blocks = 10;
    o.max_lag = max_lag;
    return o;
}

}  // namespace

namespace shear_jobs {

/// The jobs of one (model, rate).
std::vector<const Job*> group(const std::vector<Job>& jobs, const std::string& model, double I) {
    std::vector<const Job*> js;
    for (const Job& j : jobs)
        if (j.model == model && j.I == I) js.push_back(&j);
    return js;
}

/// Whether tracer `id` of `r` is forced like the first set (those make the overall estimate).
bool is_forced_like_first(const ShearScene& cfg, double P, const ShearRecord& r, std::size_t id) {
    return r.tracer_set[id] >= 0 && cfg.tracer_force_over_Pd2[r.tracer_set[id]] * P == cfg.tracer_force_over_Pd2.front() * P;
}

/// The response of the picked tracers pooled over the replicas, errors the between-replica spread where
/// an F test finds the replicas to differ, else the within error pooled with it (estimate_replica_response;
/// ReplicaError.hpp). The replicas of a scene
/// without common_phi keep the volumes their pre-shears reached, and the values follow the volume
/// (measured at N = 200: chi of a run against its phi, correlation -0.7); a bootstrap whose units are
/// time blocks of 2 replicas does not see that spread (chi: reported/actual 0.59 over 40 reruns).
/// `max_lag` [samples]: the fit's largest lag (0: the estimator's default).
ResponseEstimate pooled_response(const std::vector<const Job*>& js, const Pick& pick, double F, std::size_t max_lag) {
    std::vector<TrajectorySet> replicas;
    for (const Job* j : js) {
        replicas.push_back(pool({j}, pick));
        if (replicas.back().size() == 0) replicas.pop_back();  // a replica without such tracers
    }
    return estimate_replica_response(replicas, F, response_options(max_lag));
}

/// The overall response estimate of one (model, rate): its T_eff and T_eff_err.
ResponseEstimate overall_estimate(const ShearScene& cfg, double P, const std::vector<const Job*>& js,
                                  std::size_t max_lag) {
    auto pick = [&](const ShearRecord& r, std::size_t id) { return is_forced_like_first(cfg, P, r, id); };
    return pooled_response(js, pick, cfg.tracer_force_over_Pd2.front() * P, max_lag);
}

/// One series per replica of the jobs (a member of ShearRecord).
std::vector<std::vector<double>> per_replica(const std::vector<const Job*>& js, std::vector<double> ShearRecord::*series) {
    std::vector<std::vector<double>> s;
    for (const Job* j : js) s.push_back(j->record().*series);
    return s;
}

/// One series of every replica, pooled in replica order.
std::vector<double> pooled(const std::vector<const Job*>& js, std::vector<double> ShearRecord::*series) {
    std::vector<double> v;
    for (const Job* j : js) v.insert(v.end(), (j->record().*series).begin(), (j->record().*series).end());
    return v;
}

}  // namespace shear_jobs

namespace {

using namespace shear_jobs;

/// The response estimates of one (model, rate): every tracer forced like the first set (the overall
/// estimate), each tracer set, and each species among the first kind; the species' T_k.
void estimate(const ShearScene& cfg, double P, const std::vector<const Job*>& js, std::size_t max_lag,
              ShearSummary::Run& run) {
    const double F0 = cfg.tracer_force_over_Pd2.front() * P;
    auto forced_like_first = [&](const ShearRecord& r, std::size_t id) { return is_forced_like_first(cfg, P, r, id); };
    run.estimate = overall_estimate(cfg, P, js, max_lag);
    for (std::size_t t = 0; t < cfg.base.tracers.size(); ++t) {
        const double F = cfg.tracer_force_over_Pd2[t] * P;
        run.tracer_sets.emplace_back(
            cfg.base.tracers[t].name,
            pooled_response(js, [&](const ShearRecord& r, std::size_t id) { return r.tracer_set[id] == int(t); }, F,
                            max_lag));
    }
    for (int sp = 0; sp < 2; ++sp) {
        auto pick = [&](const ShearRecord& r, std::size_t id) { return forced_like_first(r, id) && r.species[id] == sp; };
        std::size_t count = 0;
        for (const Job* j : js)
            for (std::size_t id = 0; id < j->record().z.size(); ++id) count += pick(j->record(), id);
        ShearSummary::Species& s = run.species[sp];
        if (count >= 2) s.estimate = pooled_response(js, pick, F0, max_lag);
        std::vector<std::vector<double>> tk;
        for (const Job* j : js)
            if (sp < static_cast<int>(j->record().T_k.size()) && !j->record().T_k[sp].empty())
                tk.push_back(j->record().T_k[sp]);
        if (!tk.empty()) s.T_k = replica_blocking(tk);
    }
}

/// Energy, pressure, stress, Z: blocking over time within each replica, the replicas' spread where an
/// F test finds them to differ (replica_blocking); the energy histogram of all replicas.
void state_averages(int energy_bins, const std::vector<const Job*>& js, ShearSummary::Run& run) {
    const std::vector<double> E = pooled(js, &ShearRecord::energy);
    run.energy = replica_blocking(per_replica(js, &ShearRecord::energy));
    run.pressure = replica_blocking(per_replica(js, &ShearRecord::pressure));
    run.shear_stress = replica_blocking(per_replica(js, &ShearRecord::shear_stress));
    run.Z = replica_blocking(per_replica(js, &ShearRecord::Z));
    const auto [Emin, Emax] = std::minmax_element(E.begin(), E.end());
    std::vector<double> hist(energy_bins, 0.0), edges(energy_bins + 1);
    const double w = (*Emax - *Emin) / energy_bins;
    for (int b = 0; b <= energy_bins; ++b) edges[b] = *Emin + b * w;
    for (double e : E) hist[std::min(energy_bins - 1, static_cast<int>((e - *Emin) / std::max(w, 1e-300)))] += 1.0;
    for (double& h : hist) h /= (E.size() * std::max(w, 1e-300));  // probability density
    run.energy_histogram_density = std::move(hist);
    run.energy_histogram_edges = std::move(edges);
}

/// Statistics of the quenched copies of the sheared states (ShearConfig::quench_every), pooled over
/// replicas; blocking errors (consecutive quenches of one replica may be correlated), the replicas'
/// spread where an F test finds them to differ (replica_blocking). None below 2.
std::optional<ShearSummary::InherentStructures> inherent_structures(const std::vector<const Job*>& js) {
    std::vector<double> E;
    int converged = 0;
    for (const auto* j : js) {
        E.insert(E.end(), j->record().quenched_energy.begin(), j->record().quenched_energy.end());
        for (int c : j->record().quenched_converged) converged += c;
    }
    if (E.size() < 2) return std::nullopt;
    ShearSummary::InherentStructures is;
    is.count = E.size();
    is.converged = converged;
    is.energy = replica_blocking(per_replica(js, &ShearRecord::quenched_energy));
    is.pressure = replica_blocking(per_replica(js, &ShearRecord::quenched_pressure));
    is.shear_stress = replica_blocking(per_replica(js, &ShearRecord::quenched_shear_stress));
    is.E_min = *std::min_element(E.begin(), E.end());
    is.E_max = *std::max_element(E.begin(), E.end());
    is.energies = std::move(E);
    return is;
}

/// The volumes of one (model, rate): each replica's phi, their mean, and with common_phi the volumes
/// their pre-shears reached before the ramp to the mean; the first replica's state.
void volumes(const std::vector<const Job*>& js, bool common_phi, ShearSummary::Run& run) {
    for (const Job* j : js) run.phi_replicas.push_back(j->record().phi), run.phi_after_preshear.push_back(j->preshear_phi);
    run.phi_mean = mean_and_error(run.phi_replicas).first;
    run.common_phi = common_phi;
    if (!common_phi) run.phi_after_preshear.clear();
    const ShearRecord& r0 = js.front()->record();
    run.phi = r0.phi;
    run.phi_before_preshear = r0.preshear_phi_start;
    run.strain = r0.strain.empty() ? 0.0 : r0.strain.back();
    run.replicas = js.size();
    for (const Job* j : js) run.wall_seconds_cpu += j->record().wall_seconds;
}

/// The record of `j`, moved out: the job is spent.
ShearRecord take_record(Job& j) { return j.run ? j.run->take_record() : std::move(j.rec); }

/// Rate independence of T_eff per model (chi-square consistency over the rates), for models with
/// at least two rates.
std::vector<ShearSummary::RateSweep> rate_sweep(const std::vector<std::string>& models,
                                                const std::vector<ShearSummary::Run>& runs) {
    std::vector<ShearSummary::RateSweep> sweep;
    for (const auto& model : models) {
        std::vector<double> v, e;
        for (const auto& r : runs)
            if (r.model == model) {
                v.push_back(r.estimate.T_eff.value);
                e.push_back(r.estimate.T_eff.error);
            }
        if (v.size() >= 2) sweep.push_back({model, consistency(v, e)});
    }
    return sweep;
}

}  // namespace

ShearSummary measure_shear(const ShearScene& cfg, bool quiet, const CheckpointOptions* checkpoint,
                           const std::string& name) {
    ShearSummary out;
    out.material = cfg.base.material;
    out.pressure = cfg.base.pressure_Pa / Units(cfg.base.material).stress;
    const double P = out.pressure;
    for (double I : cfg.inertial_numbers)
        if (I > cfg.quasi_static_max_I && is_root_rank())
            std::fprintf(stderr, "edwards run: warning: inertial number %g is above the quasi-static range the "
                         "scene declares (shear.quasi_static_max_I = %g)\n", I, cfg.quasi_static_max_I);
    const bool common_phi = cfg.common_phi && cfg.replicas > 1;  // one replica keeps its own volume
    std::vector<Job> jobs = run_jobs(cfg, common_phi, quiet, checkpoint, name);
    std::map<std::pair<std::string, double>, ShearTargetOutcome> outcomes;
    if (cfg.target.active()) outcomes = extend_to_target(cfg, P, jobs, quiet, checkpoint, name);
    for (const auto& model : cfg.models)
        for (double I : cfg.inertial_numbers) {
            const std::vector<const Job*> js = group(jobs, model, I);
            ShearSummary::Run run;
            run.model = model;
            run.inertial_number = I;
            run.shear_rate = shear_rate_of(cfg, I, P);
            estimate(cfg, P, js, cfg.target.active() ? outcomes.at({model, I}).max_lag : 0, run);
            state_averages(cfg.energy_bins, js, run);
            run.inherent_structures = inherent_structures(js);
            if (run.inherent_structures) run.inherent_structures->cubic = cfg.base.quench_unstrained;
            volumes(js, common_phi, run);
            if (cfg.target.active()) run.target = with_errors(cfg.target, outcomes.at({model, I}), run.estimate.T_eff.value,
                                                                run.estimate.T_eff.error, run.energy.mean,
                                                                run.energy.standard_error);
            // Its series go to run.h5; moved, not copied (the group's estimates are done with it; at
            // N = 10^6 a copy is 0.67 GB).
            run.first_replica = take_record(jobs[static_cast<std::size_t>(js.front() - jobs.data())]);
            out.runs.push_back(std::move(run));
        }
    out.rate_sweep = rate_sweep(cfg.models, out.runs);
    return out;
}

ShearSummary run_shear_protocol(const ShearScene& cfg, RunContext& ctx) {
    std::optional<CheckpointOptions> ck;
    if (ctx.checkpoint) {
        ck = *ctx.checkpoint;
        ck->interval_seconds = cfg.checkpoint_seconds;
    }
    ShearSummary s = measure_shear(cfg, ctx.quiet, ck ? &*ck : nullptr);
    s.write_outputs(ctx.h5, ctx.out_dir);
    std::fputs(s.table().c_str(), stdout);
    return s;
}

}  // namespace edwards
