// Shear protocol: prepare, shear each (model, rate, replica), estimate D, chi, T_eff; sweep report.
#include "edwards/protocol/ShearProtocol.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>

#include <fmt/format.h>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/core/Parallel.hpp"
#include "edwards/core/Progress.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

namespace {

/// Statistics of the quenched copies of the sheared states (ShearConfig::quench_every), pooled over
/// replicas; blocking errors (consecutive quenches of one replica may be correlated). null if none.
template <class Jobs>
nlohmann::json inherent_structures_json(const Jobs& js, const Units& u) {
    std::vector<double> E, P, tau;
    int converged = 0;
    for (const auto* j : js) {
        E.insert(E.end(), j->rec.quenched_energy.begin(), j->rec.quenched_energy.end());
        P.insert(P.end(), j->rec.quenched_pressure.begin(), j->rec.quenched_pressure.end());
        tau.insert(tau.end(), j->rec.quenched_shear_stress.begin(), j->rec.quenched_shear_stress.end());
        for (int c : j->rec.quenched_converged) converged += c;
    }
    if (E.size() < 2) return nullptr;
    const BlockingResult bE = blocking_analysis(E), bP = blocking_analysis(P), bt = blocking_analysis(tau);
    return {{"count", E.size()},
            {"converged", converged},
            {"E_mean", bE.mean},
            {"E_mean_err", bE.standard_error},
            {"E_std", std::sqrt(bE.variance)},
            {"E_min", *std::min_element(E.begin(), E.end())},
            {"E_max", *std::max_element(E.begin(), E.end())},
            {"pressure", bP.mean * u.stress},
            {"pressure_err", bP.standard_error * u.stress},
            {"shear_stress", bt.mean * u.stress},
            {"shear_stress_err", bt.standard_error * u.stress},
            {"units",
             {{"E_mean", "G d_L^3"}, {"E_std", "G d_L^3"}, {"E_min", "G d_L^3"}, {"E_max", "G d_L^3"},
              {"pressure", "Pa"}, {"shear_stress", "Pa"}}},
            {"definition",
             "copies of sheared states quenched by FIRE on the frictionless Hertz energy at their box and "
             "strain, without tracer forces: the force-balanced states next to the sheared ones"}};
}

struct Job {
    std::string model;
    double I = 0;
    int replica = 0;
    ShearRecord rec;
    double preshear_phi = 0;  ///< the volume fraction its pre-shear reached (common_phi)
};

ResponseUnits reduced_units() {
    ResponseUnits u;
    u.length = "d_L";
    u.time = "t0";
    u.force = "G d_L^2";
    u.diffusion = "d_L^2/t0";
    u.velocity = "d_L/t0";
    u.mobility = "t0/(rho d_L^3)";
    u.energy = "G d_L^3";
    return u;
}

/// Pool the z trajectories of the selected particles over the replicas of one (model, rate).
/// The tracers of one box are not independent of each other, so the bootstrap unit is the
/// replica (ts.unit), cut into `time_blocks` stretches of time (response_options()).
TrajectorySet pool(const std::vector<const Job*>& jobs, const std::function<bool(const ShearRecord&, std::size_t)>& pick) {
    TrajectorySet ts;
    ts.dt = jobs.front()->rec.dt_sample;
    std::size_t unit = 0;
    for (const Job* j : jobs) {
        bool any = false;
        for (std::size_t id = 0; id < j->rec.z.size(); ++id)
            if (pick(j->rec, id)) {
                ts.z.push_back(j->rec.z[id]);
                ts.unit.push_back(unit);
                any = true;
            }
        unit += any;
    }
    return ts;
}

/// Bootstrap units: each replica's run cut into 10 stretches of time.
ResponseOptions response_options() {
    ResponseOptions o;
    o.time_blocks = 10;
    return o;
}

nlohmann::json flat_estimate(const ResponseEstimate& r) {
    return {{"D", r.D.value}, {"D_err", r.D.error}, {"chi", r.chi.value}, {"chi_err", r.chi.error},
            {"T_eff", r.T_eff.value}, {"T_eff_err", r.T_eff.error}, {"T_eff_parametric", r.T_eff_parametric.value},
            {"T_eff_parametric_err", r.T_eff_parametric.error}, {"n_tracers", r.n_tracers}};
}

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
    return run_prepare(pc)[0];
}

/// The shear configuration of one job: its model, rate (I = gamma_dot d sqrt(rho/P), d = rho = 1),
/// seed and tracer forces; P the reduced pressure.
ShearConfig job_config(const ShearScene& cfg, const Job& j, double P) {
    ShearConfig sc = cfg.base;
    sc.frictional = j.model == "frictional";
    sc.shear_rate = j.I * std::sqrt(P);
    sc.seed = cfg.base.seed + static_cast<std::uint64_t>(j.replica);
    for (std::size_t t = 0; t < sc.tracers.size(); ++t) sc.tracers[t].force = cfg.tracer_force_over_Pd2[t] * P;
    return sc;
}

/// Every (model, rate, replica) job sheared, on cfg.threads. With common_phi every job's pre-shear
/// runs alone first (the stage its full run repeats bitwise), and every job of a (model, rate) then
/// shears at the mean volume fraction of its group.
std::vector<Job> run_jobs(const ShearScene& cfg, bool common_phi, bool quiet) {
    const double P = cfg.base.pressure_Pa / Units(cfg.base.material).stress;
    std::vector<Job> jobs;
    for (const auto& m : cfg.models)
        for (double I : cfg.inertial_numbers)
            for (int r = 0; r < cfg.replicas; ++r) jobs.push_back({m, I, r, {}});

    // Packings: one per (model, replica), shared by the rates (prepared once, on the worker threads).
    std::map<std::pair<std::string, int>, PreparedPacking> packings;
    std::mutex pk_mutex;
    auto packing = [&](const Job& j) {
        {
            std::lock_guard<std::mutex> lk(pk_mutex);
            auto it = packings.find({j.model, j.replica});
            if (it != packings.end()) return it->second;
        }
        PreparedPacking pk = prepare_packing(cfg, j.model, j.replica);
        std::lock_guard<std::mutex> lk(pk_mutex);
        return packings.emplace(std::make_pair(j.model, j.replica), pk).first->second;
    };

    std::map<std::pair<std::string, double>, double> group_phi;
    if (common_phi) {
        run_parallel(jobs.size(), cfg.threads, [&](std::size_t k) {
            const PreparedPacking pk = packing(jobs[k]);
            jobs[k].preshear_phi = run_preshear(job_config(cfg, jobs[k], P), pk.particles, pk.box).phi;
        });
        std::map<std::pair<std::string, double>, int> group_size;
        for (const Job& j : jobs) group_phi[{j.model, j.I}] += j.preshear_phi, ++group_size[{j.model, j.I}];
        for (auto& [key, phi] : group_phi) phi /= group_size.at(key);
    }

    std::atomic<long> done{0};
    Progress progress("shear", static_cast<long>(jobs.size()), !quiet);
    run_parallel(
        jobs.size(), cfg.threads,
        [&](std::size_t k) {
            Job& j = jobs[k];
            const PreparedPacking pk = packing(j);
            ShearConfig sc = job_config(cfg, j, P);
            if (common_phi) sc.phi = group_phi.at({j.model, j.I});
            j.rec = run_shear(sc, pk.particles, pk.box);
            ++done;
        },
        progress.enabled() ? std::function<void()>([&] { progress.update(done.load(), "shear runs"); })
                           : nullptr);
    progress.finish();
    return jobs;
}

/// The volume keys of one (model, rate): each replica's phi, their mean, and with common_phi the
/// volumes their pre-shears reached before the ramp to the mean.
nlohmann::json volume_json(const std::vector<const Job*>& js, bool common_phi) {
    std::vector<double> phi, pre;
    for (const Job* j : js) phi.push_back(j->rec.phi), pre.push_back(j->preshear_phi);
    nlohmann::json v = {{"phi_mean", mean_and_error(phi).first}, {"phi_replicas", phi}, {"common_phi", common_phi}};
    if (common_phi) v["phi_after_preshear"] = pre;
    return v;
}

}  // namespace

nlohmann::json run_shear_protocol(const ShearScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                  bool quiet) {
    (void)out_dir;
    const Units u(cfg.base.material);
    const double P = cfg.base.pressure_Pa / u.stress;
    for (double I : cfg.inertial_numbers)
        if (I > cfg.quasi_static_max_I)
            std::fprintf(stderr, "edwards run: warning: inertial number %g is above the quasi-static range the "
                         "scene declares (shear.quasi_static_max_I = %g)\n", I, cfg.quasi_static_max_I);
    const bool common_phi = cfg.common_phi && cfg.replicas > 1;  // one replica keeps its own volume
    const std::vector<Job> jobs = run_jobs(cfg, common_phi, quiet);

    const ResponseUnits ru = reduced_units();
    nlohmann::json runs = nlohmann::json::array();
    std::string table = fmt::format("{:<13} {:>9} {:>11} {:>22} {:>22} {:>22} {:>11} {:>11} {:>8}\n", "model", "I",
                                    "rate [1/t0]", "T_eff [G d^3]", "T_eff param. [G d^3]", "<E> [G d^3]", "T_k large",
                                    "P [MPa]", "phi");
    for (const auto& model : cfg.models)
        for (double I : cfg.inertial_numbers) {
            std::vector<const Job*> js;
            for (const Job& j : jobs)
                if (j.model == model && j.I == I) js.push_back(&j);
            const ShearRecord& r0 = js.front()->rec;
            // Overall estimate: tracers of every set sharing the first set's force.
            const double F0 = cfg.tracer_force_over_Pd2.front() * P;
            auto forced_like_first = [&](const ShearRecord& r, std::size_t id) {
                return r.tracer_set[id] >= 0 && cfg.tracer_force_over_Pd2[r.tracer_set[id]] * P == F0;
            };
            const ResponseEstimate all = estimate_response(pool(js, forced_like_first), F0, response_options());
            nlohmann::json sets = nlohmann::json::object();
            std::vector<ResponseEstimate> by_set;
            for (std::size_t t = 0; t < cfg.base.tracers.size(); ++t) {
                const double F = cfg.tracer_force_over_Pd2[t] * P;
                by_set.push_back(estimate_response(
                    pool(js, [&](const ShearRecord& r, std::size_t id) { return r.tracer_set[id] == int(t); }), F,
                    response_options()));
                sets[cfg.base.tracers[t].name] = to_json(by_set.back(), ru);
            }
            nlohmann::json species = nlohmann::json::object();
            const char* names[] = {"large", "small"};
            for (int sp = 0; sp < 2; ++sp) {
                auto pick = [&](const ShearRecord& r, std::size_t id) {
                    return forced_like_first(r, id) && r.species[id] == sp;
                };
                std::size_t count = 0;
                for (const Job* j : js)
                    for (std::size_t id = 0; id < j->rec.z.size(); ++id) count += pick(j->rec, id);
                nlohmann::json e = nlohmann::json::object();
                if (count >= 2) e = flat_estimate(estimate_response(pool(js, pick), F0, response_options()));
                std::vector<double> tk;
                for (const Job* j : js)
                    if (sp < static_cast<int>(j->rec.T_k.size())) tk.insert(tk.end(), j->rec.T_k[sp].begin(), j->rec.T_k[sp].end());
                if (!tk.empty()) {
                    const BlockingResult b = blocking_analysis(tk);
                    e["T_k"] = b.mean;
                    e["T_k_err"] = b.standard_error;
                }
                species[names[sp]] = e;
            }
            // Energy, pressure, stress: blocking over time within each replica, pooled.
            std::vector<double> E, Pt, tau, Z, strain_total;
            for (const Job* j : js) {
                E.insert(E.end(), j->rec.energy.begin(), j->rec.energy.end());
                Pt.insert(Pt.end(), j->rec.pressure.begin(), j->rec.pressure.end());
                tau.insert(tau.end(), j->rec.shear_stress.begin(), j->rec.shear_stress.end());
                Z.insert(Z.end(), j->rec.Z.begin(), j->rec.Z.end());
            }
            const BlockingResult bE = blocking_analysis(E), bP = blocking_analysis(Pt), bt = blocking_analysis(tau),
                                 bZ = blocking_analysis(Z);
            double Estd = std::sqrt(bE.variance);
            const auto [Emin, Emax] = std::minmax_element(E.begin(), E.end());
            std::vector<double> hist(cfg.energy_bins, 0.0), edges(cfg.energy_bins + 1);
            const double w = (*Emax - *Emin) / cfg.energy_bins;
            for (int b = 0; b <= cfg.energy_bins; ++b) edges[b] = *Emin + b * w;
            for (double e : E) hist[std::min(cfg.energy_bins - 1, static_cast<int>((e - *Emin) / std::max(w, 1e-300)))] += 1.0;
            for (double& h : hist) h /= (E.size() * std::max(w, 1e-300));  // probability density
            const std::string g = fmt::format("shear/{}_I{:g}", model, I);
            // H5MD trajectory of the first replica, only when the scene asks (output.trajectory_every).
            if (!r0.frame_x.empty()) {
                H5mdTrajectory& tr = h5.trajectory(fmt::format("{}_I{:g}", model, I));
                for (std::size_t f = 0; f < r0.frame_x.size(); ++f)
                    tr.append(r0.frame_step[f], r0.frame_step[f] * r0.dt, r0.frame_x[f], &r0.frame_v[f], r0.frame_box[f]);
            }
            h5.write_series(g, "energy_histogram_density", hist, "1/(G d_L^3)");
            h5.write_series(g, "energy_histogram_edges", edges, "G d_L^3");
            h5.write_series(g, "time", r0.t, "t0");
            h5.write_series(g, "energy", r0.energy, "G d_L^3");
            h5.write_series(g, "pressure", r0.pressure, "G");
            h5.write_series(g, "shear_stress", r0.shear_stress, "G");
            h5.write_series(g, "Z", r0.Z, "1");
            if (!r0.quenched_energy.empty()) {  // the inherent structures of the first replica
                std::vector<double> at(r0.quenched_sample.begin(), r0.quenched_sample.end());
                h5.write_series(g, "inherent_structure_sample", at, "1");
                h5.write_series(g, "inherent_structure_energy", r0.quenched_energy, "G d_L^3");
                h5.write_series(g, "inherent_structure_pressure", r0.quenched_pressure, "G");
            }
            h5.write_series(g, "lag_time", all.curves.t, "t0");
            h5.write_series(g, "mean_dz", all.curves.mean, "d_L");
            h5.write_series(g, "mean_dz_err", all.curves.mean_err, "d_L");
            nlohmann::json run = flat_estimate(all);
            run["model"] = model;
            run["inertial_number"] = I;
            run["shear_rate"] = value_with_unit(I * std::sqrt(P), "1/t0");
            run["shear_rate_SI"] = value_with_unit(I * std::sqrt(P) / u.time(), "1/s");
            run["T_k"] = species["large"].value("T_k", NAN);
            run["T_k_err"] = species["large"].value("T_k_err", NAN);
            run["E_mean"] = bE.mean;
            run["E_mean_err"] = bE.standard_error;
            run["E_std"] = Estd;
            run["pressure"] = bP.mean * u.stress;
            run["pressure_err"] = bP.standard_error * u.stress;
            run["shear_stress"] = bt.mean * u.stress;
            run["shear_stress_err"] = bt.standard_error * u.stress;
            run["Z"] = bZ.mean;
            run["Z_err"] = bZ.standard_error;
            run["inherent_structures"] = inherent_structures_json(js, u);
            run["phi"] = r0.phi;
            run.update(volume_json(js, common_phi));
            run["phi_before_preshear"] = r0.preshear_phi_start;
            run["strain"] = r0.strain.empty() ? 0.0 : r0.strain.back();
            run["replicas"] = js.size();
            run["species"] = species;
            run["tracer_sets"] = sets;
            run["estimate"] = to_json(all, ru);
            run["units"] = {{"T_eff", "G d_L^3"}, {"D", "d_L^2/t0"}, {"chi", "t0/(rho d_L^3)"}, {"T_k", "G d_L^3"},
                            {"E_mean", "G d_L^3"}, {"E_std", "G d_L^3"}, {"pressure", "Pa"}, {"shear_stress", "Pa"},
                            {"strain", "1"}};
            run["SI"] = {{"T_eff", value_with_error(all.T_eff.value * u.energy(), all.T_eff.error * u.energy(), "J")},
                         {"D", value_with_error(all.D.value * u.length * u.length / u.time(),
                                                all.D.error * u.length * u.length / u.time(), "m^2/s")},
                         {"chi", value_with_error(all.chi.value * u.time() / u.mass(), all.chi.error * u.time() / u.mass(),
                                                  "s/kg")},
                         {"E_mean", value_with_error(bE.mean * u.energy(), bE.standard_error * u.energy(), "J")}};
            double wall = 0;
            for (const Job* j : js) wall += j->rec.wall_seconds;
            run["wall_seconds_cpu"] = wall;
            runs.push_back(run);
            table += fmt::format("{:<13} {:>9.3g} {:>11.4g} {:>10.4g} +- {:<9.2g} {:>10.4g} +- {:<9.2g} {:>10.4g} +- {:<9.2g} "
                                 "{:>11.4g} {:>11.4g} {:>8.4f}\n",
                                 model, I, I * std::sqrt(P), all.T_eff.value, all.T_eff.error, all.T_eff_parametric.value,
                                 all.T_eff_parametric.error, bE.mean, bE.standard_error, run["T_k"].get<double>(),
                                 bP.mean * u.stress / 1e6, r0.phi);
        }
    // Rate independence of T_eff per model (chi-square consistency over the rates).
    nlohmann::json sweep = nlohmann::json::object();
    for (const auto& model : cfg.models) {
        std::vector<double> v, e;
        for (const auto& r : runs)
            if (r["model"] == model && r["T_eff"].is_number() && r["T_eff_err"].is_number()) {
                v.push_back(r["T_eff"]);
                e.push_back(r["T_eff_err"]);
            }
        if (v.size() >= 2) {
            const Consistency c = consistency(v, e);
            sweep[model] = {{"T_eff_weighted_mean", c.mean}, {"T_eff_weighted_mean_err", c.error}, {"chi2", c.chi2},
                            {"dof", c.dof}, {"p_value", c.p_value},
                            {"rate_independent", c.p_value > 0.05},
                            {"verdict", c.p_value > 0.05 ? "T_eff is rate-independent within errors over the rates run"
                                                         : "T_eff depends on the shear rate beyond its errors"}};
        }
    }
    std::fputs(table.c_str(), stdout);
    nlohmann::json results = runs.front();  // the first run's keys at the top level
    results["runs"] = runs;
    results["rate_sweep"] = sweep;
    results["table"] = table;
    return results;
}

}  // namespace edwards
