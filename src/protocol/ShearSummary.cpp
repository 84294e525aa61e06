// The shear protocol's result as JSON (summary.json), as run.h5 series and as the printed table.
#include "edwards/protocol/ShearSummary.hpp"

#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "edwards/io/H5Output.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/io/XyzTrajectory.hpp"
#include "edwards/protocol/PackingExport.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

namespace {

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

nlohmann::json flat_estimate(const ResponseEstimate& r) {
    return {{"D", r.D.value}, {"D_err", r.D.error}, {"chi", r.chi.value}, {"chi_err", r.chi.error},
            {"T_eff", r.T_eff.value}, {"T_eff_err", r.T_eff.error}, {"T_eff_parametric", r.T_eff_parametric.value},
            {"T_eff_parametric_err", r.T_eff_parametric.error}, {"n_tracers", r.n_tracers}};
}

/// null without inherent structures.
nlohmann::json inherent_structures_json(const std::optional<ShearSummary::InherentStructures>& is, const Units& u) {
    if (!is) return nullptr;
    return {{"count", is->count},
            {"converged", is->converged},
            {"E_mean", is->energy.mean},
            {"E_mean_err", is->energy.standard_error},
            {"E_std", std::sqrt(is->energy.variance)},
            {"E_min", is->E_min},
            {"E_max", is->E_max},
            {"pressure", is->pressure.mean * u.stress},
            {"pressure_err", is->pressure.standard_error * u.stress},
            {"shear_stress", is->shear_stress.mean * u.stress},
            {"shear_stress_err", is->shear_stress.standard_error * u.stress},
            {"units",
             {{"E_mean", "G d_L^3"}, {"E_std", "G d_L^3"}, {"E_min", "G d_L^3"}, {"E_max", "G d_L^3"},
              {"pressure", "Pa"}, {"shear_stress", "Pa"}}},
            {"definition",
             is->cubic ? "copies of sheared states taken once per strain unit, at the first sample after the "
                         "Lees-Edwards offset passes through 0, unstrained affinely by the residual offset and "
                         "quenched by FIRE on the frictionless Hertz energy in the cubic box, without tracer "
                         "forces: states of the box the count and the exchange sampler use"
                       : "copies of sheared states quenched by FIRE on the frictionless Hertz energy at their box and "
                         "strain, without tracer forces: the force-balanced states next to the sheared ones"}};
}

nlohmann::json species_json(const ShearSummary::Species& s) {
    nlohmann::json e = nlohmann::json::object();
    if (s.estimate) e = flat_estimate(*s.estimate);
    if (s.T_k) {
        e["T_k"] = s.T_k->mean;
        e["T_k_err"] = s.T_k->standard_error;
    }
    return e;
}

/// The run's T_k as summary.json and the table have always shown it: at float precision (it was read
/// back from JSON with nlohmann's value("T_k", NAN), whose float default NAN made the result a float).
/// Kept so that the outputs stay bitwise the same; the typed summary holds the double.
double as_written(double T_k) { return static_cast<float>(T_k); }

/// A result's target beside its value and error: the target, the relative error reached, whether it met it.
nlohmann::json target_json(const std::optional<TargetResult>& t) {
    if (!t) return nullptr;
    return {{"target_rel_error", t->target_rel_error}, {"rel_error", t->rel_error}, {"target_met", t->met()}};
}

/// ShearTargetOutcome into the run's keys: target_met and cost beside T_eff and T_eff_err, and what
/// the measurement did to get there.
void add_target(const ShearTargetOutcome& o, nlohmann::json& run) {
    run["target_met"] = o.met();
    run["cost"] = cost_json(o.cost);
    run["target"] = {{"T_eff", target_json(o.T_eff)},
                     {"E_mean", target_json(o.E_mean)},
                     {"measure_strain", o.measure_strain},
                     {"blocks", o.blocks},
                     {"fit_max_lag_samples", o.max_lag},
                     {"stopped_by", o.stopped_by},
                     {"cost_definition", "steps: MD steps of the shear stages (pre-shear, transient, measurement) "
                                         "summed over replicas, preparation not counted; atom_steps: steps x N; "
                                         "wall_seconds: those stages' seconds summed over replicas, plus the "
                                         "stopping rule's estimates"}};
}

/// The table's line for a run with a target.
std::string target_line(const ShearTargetOutcome& o) {
    std::string what;
    auto result = [&](const char* name, const std::optional<TargetResult>& t) {
        if (t) what += fmt::format("{} rel. error {:.3g} {} {:.3g}; ", name, t->rel_error, t->met() ? "<=" : ">",
                                   t->target_rel_error);
    };
    result("T_eff", o.T_eff);
    result("<E>", o.E_mean);
    return fmt::format("  target {}: {}strain {:.4g} per replica after {} block(s), stopped by {}; cost {} steps, "
                       "{:.3g} atom-steps, {:.3g} s\n",
                       o.met() ? "met" : "NOT met", what, o.measure_strain, o.blocks, o.stopped_by, o.cost.steps,
                       static_cast<double>(o.cost.atom_steps), o.cost.wall_seconds);
}

}  // namespace

double ShearSummary::Run::T_k_large() const { return species[0].T_k ? species[0].T_k->mean : NAN; }
double ShearSummary::Run::T_k_large_err() const { return species[0].T_k ? species[0].T_k->standard_error : NAN; }

std::string ShearSummary::run_name(const Run& r) const {
    const std::string name = fmt::format("{}_I{:g}", r.model, r.inertial_number);
    return label.empty() ? name : label + "_" + name;
}

nlohmann::json ShearSummary::run_json(const Run& r) const {
    const Units u(material);
    const ResponseUnits ru = reduced_units();
    const ResponseEstimate& all = r.estimate;
    nlohmann::json sets = nlohmann::json::object();
    for (const auto& [name, e] : r.tracer_sets) sets[name] = edwards::to_json(e, ru);
    nlohmann::json run = flat_estimate(all);
    run["model"] = r.model;
    run["inertial_number"] = r.inertial_number;
    run["shear_rate"] = value_with_unit(r.shear_rate, "1/t0");
    run["shear_rate_SI"] = value_with_unit(r.shear_rate / u.time(), "1/s");
    run["T_k"] = as_written(r.T_k_large());
    run["T_k_err"] = as_written(r.T_k_large_err());
    run["E_mean"] = r.energy.mean;
    run["E_mean_err"] = r.energy.standard_error;
    run["E_std"] = std::sqrt(r.energy.variance);
    run["pressure"] = r.pressure.mean * u.stress;
    run["pressure_err"] = r.pressure.standard_error * u.stress;
    run["shear_stress"] = r.shear_stress.mean * u.stress;
    run["shear_stress_err"] = r.shear_stress.standard_error * u.stress;
    run["Z"] = r.Z.mean;
    run["Z_err"] = r.Z.standard_error;
    run["inherent_structures"] = inherent_structures_json(r.inherent_structures, u);
    run["phi"] = r.phi;
    run["phi_mean"] = r.phi_mean;
    run["phi_replicas"] = r.phi_replicas;
    run["common_phi"] = r.common_phi;
    if (r.common_phi) {
        run["phi_after_preshear"] = r.phi_after_preshear;
        // The shared volume is itself a mean of R pre-shears: its run-to-run error, which no error above
        // includes (they are conditional on it).
        run["phi_common_err"] = mean_and_error(r.phi_after_preshear).second;
        run["errors_condition"] =
            "conditional on the shared volume fraction phi (common_phi): the errors leave out the run-to-run "
            "variation of phi (phi_common_err), which moves <E> and P by about 3 times their errors at N = 200 "
            "(README, 'Error bars'); for errors at the pressure, shear without common_phi";
    }
    run["phi_before_preshear"] = r.phi_before_preshear;
    run["strain"] = r.strain;
    run["replicas"] = r.replicas;
    run["species"] = {{"large", species_json(r.species[0])}, {"small", species_json(r.species[1])}};
    run["tracer_sets"] = sets;
    run["estimate"] = edwards::to_json(all, ru);
    run["units"] = {{"T_eff", "G d_L^3"}, {"D", "d_L^2/t0"}, {"chi", "t0/(rho d_L^3)"}, {"T_k", "G d_L^3"},
                    {"E_mean", "G d_L^3"}, {"E_std", "G d_L^3"}, {"pressure", "Pa"}, {"shear_stress", "Pa"},
                    {"strain", "1"}};
    run["SI"] = {{"T_eff", value_with_error(all.T_eff.value * u.energy(), all.T_eff.error * u.energy(), "J")},
                 {"D", value_with_error(all.D.value * u.length * u.length / u.time(),
                                        all.D.error * u.length * u.length / u.time(), "m^2/s")},
                 {"chi", value_with_error(all.chi.value * u.time() / u.mass(), all.chi.error * u.time() / u.mass(),
                                          "s/kg")},
                 {"E_mean", value_with_error(r.energy.mean * u.energy(), r.energy.standard_error * u.energy(), "J")}};
    run["wall_seconds_cpu"] = r.wall_seconds_cpu;
    if (r.target) add_target(*r.target, run);
    return run;
}

nlohmann::json ShearSummary::to_json() const {
    nlohmann::json runs_json = nlohmann::json::array();
    for (const Run& r : runs) runs_json.push_back(run_json(r));
    nlohmann::json sweep = nlohmann::json::object();
    for (const RateSweep& s : rate_sweep) {
        const Consistency& c = s.test;
        sweep[s.model] = {{"T_eff_weighted_mean", c.mean}, {"T_eff_weighted_mean_err", c.error}, {"chi2", c.chi2},
                          {"dof", c.dof}, {"p_value", c.p_value},
                          {"rate_independent", c.p_value > 0.05},
                          {"verdict", c.p_value > 0.05 ? "T_eff is rate-independent within errors over the rates run"
                                                       : "T_eff depends on the shear rate beyond its errors"}};
    }
    nlohmann::json results = runs_json.front();  // the first run's keys at the top level
    results["runs"] = runs_json;
    results["rate_sweep"] = sweep;
    results["table"] = table();
    return results;
}

void ShearSummary::write_h5(H5Output& h5) const {
    const Units u(material);
    h5.set_reduced_units(u.length, u.time(), u.stress);
    for (const Run& r : runs) {
        const ShearRecord& r0 = r.first_replica;
        const std::string name = run_name(r);
        const std::string g = "shear/" + name;
        // H5MD trajectory of the first replica, only when the scene asks (output.trajectory_every),
        // with the images that unwrap it continuously through the sheared lattice (LeesEdwardsImages).
        if (!r0.frame_x.empty()) {
            H5mdTrajectory& tr = h5.trajectory(name);
            for (std::size_t f = 0; f < r0.frame_x.size(); ++f)
                tr.append(r0.frame_step[f], r0.frame_step[f] * r0.dt, r0.frame_x[f], &r0.frame_v[f], r0.frame_box[f],
                          &r0.frame_image[f]);
            tr.set_particles(r0.species, r0.radius);
        }
        h5.write_series(g, "energy_histogram_density", r.energy_histogram_density, "1/(G d_L^3)");
        h5.write_series(g, "energy_histogram_edges", r.energy_histogram_edges, "G d_L^3");
        // The sample series as H5MD observables: sample k at step k * dt_sample / dt of the measurement.
        std::vector<std::int64_t> step;
        for (double t : r0.t) step.push_back(std::llround(t / r0.dt));
        const std::string o = "shear_" + name + "_";
        h5.write_observable(o + "energy", step, r0.t, r0.energy, "G d_L^3");
        h5.write_observable(o + "pressure", step, r0.t, r0.pressure, "G");
        h5.write_observable(o + "shear_stress", step, r0.t, r0.shear_stress, "G");
        h5.write_observable(o + "Z", step, r0.t, r0.Z, "1");
        if (!r0.quenched_energy.empty()) {  // the inherent structures of the first replica
            std::vector<double> at(r0.quenched_sample.begin(), r0.quenched_sample.end());
            h5.write_series(g, "inherent_structure_sample", at, "1");
            h5.write_series(g, "inherent_structure_energy", r0.quenched_energy, "G d_L^3");
            h5.write_series(g, "inherent_structure_pressure", r0.quenched_pressure, "G");
        }
        if (r.inherent_structures)  // every replica's, pooled: the quenched distribution of summary.json
            h5.write_series(g, "inherent_structure_energy_all_replicas", r.inherent_structures->energies, "G d_L^3");
        const auto& c = r.estimate.curves;
        h5.write_series(g, "lag_time", c.t, "t0");
        h5.write_series(g, "mean_dz", c.mean, "d_L");
        h5.write_series(g, "mean_dz_err", c.mean_err, "d_L");
        h5.write_series(g, "msd_dz", c.msd, "d_L^2");
        h5.write_series(g, "msd_dz_err", c.msd_err, "d_L^2");
        h5.write_series(g, "msd_connected_dz", c.msd_connected, "d_L^2");
        h5.write_series(g, "msd_connected_dz_err", c.msd_connected_err, "d_L^2");
    }
}

void ShearSummary::write_outputs(H5Output& h5, const std::filesystem::path& dir) const {
    write_h5(h5);
    write_end_states(dir);
    write_xyz_trajectories(dir);
}

void ShearSummary::write_end_states(const std::filesystem::path& dir) const {
    const Units u(material);
    for (const Run& r : runs) {
        const ShearRecord& r0 = r.first_replica;
        write_packing_files(dir / "end_states", "shear_" + run_name(r),
                            si_configuration(r0.end_x, r0.radius, r0.species, &r0.end_v, r0.end_box, u));
    }
}

void ShearSummary::write_xyz_trajectories(const std::filesystem::path& dir) const {
    const Units u(material);
    for (const Run& r : runs) {
        const ShearRecord& r0 = r.first_replica;
        if (r0.xyz_x.empty()) continue;
        std::vector<XyzFrame> frames;
        for (std::size_t f = 0; f < r0.xyz_x.size(); ++f)
            frames.push_back({si_configuration(r0.xyz_x[f], r0.radius, r0.species, &r0.xyz_v[f],
                                               r0.xyz_box[f], u),
                              r0.xyz_step[f], r0.xyz_step[f] * r0.dt * u.time()});
        std::filesystem::create_directories(dir / "trajectories");
        TempPath out(dir / "trajectories" / ("shear_" + run_name(r) + ".xyz"));
        write_xyz_trajectory(out.temp(), frames);
        out.commit();
    }
}

std::string ShearSummary::table() const {
    const Units u(material);
    std::string table = fmt::format("{:<13} {:>9} {:>11} {:>22} {:>22} {:>22} {:>11} {:>11} {:>8}\n", "model", "I",
                                    "rate [1/t0]", "T_eff [G d^3]", "T_eff param. [G d^3]", "<E> [G d^3]", "T_k large",
                                    "P [MPa]", "phi");
    for (const Run& r : runs) {
        const ResponseEstimate& all = r.estimate;
        table += fmt::format("{:<13} {:>9.3g} {:>11.4g} {:>10.4g} +- {:<9.2g} {:>10.4g} +- {:<9.2g} {:>10.4g} +- {:<9.2g} "
                             "{:>11.4g} {:>11.4g} {:>8.4f}\n",
                             r.model, r.inertial_number, r.shear_rate, all.T_eff.value, all.T_eff.error,
                             all.T_eff_parametric.value, all.T_eff_parametric.error, r.energy.mean,
                             r.energy.standard_error, as_written(r.T_k_large()), r.pressure.mean * u.stress / 1e6, r.phi);
        if (r.target) table += target_line(*r.target);
    }
    return table;
}

}  // namespace edwards
