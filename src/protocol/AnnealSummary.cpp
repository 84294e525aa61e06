// The anneal protocol's result as JSON (summary.json), as run.h5 series and end states, and as the table.
#include "edwards/protocol/AnnealSummary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "edwards/io/H5Output.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Run.hpp"
#include "edwards/sampler/FlatCorrection.hpp"

namespace edwards {

namespace {

const char* descent_name(const AnnealBranchResult& b) {
    if (!b.descended) return "none";
    return b.descent.quenched ? "E_jammed + energy quench" : "E_jammed";
}

using SceneEnergyUnit = AnnealSummary::EnergyScale;

/// The prepared packing, the series of every (replica, branch) in SI, and their end states.
void write_anneal_h5(H5Output& h5, const AnnealResult& res, const Units& u, const SceneEnergyUnit& unit) {
    h5.set_reduced_units(u.length, u.time(), u.stress);
    const auto& pk = res.packing;
    const std::size_t n = pk.particles.size();
    const Eigen::Matrix3d edges = pk.box.matrix().transpose();
    const std::vector<int> species(pk.particles.species.begin(), pk.particles.species.end());
    {
        std::vector<Vec3> xs;
        std::vector<Eigen::Vector3i> images;
        for (std::size_t k = 0; k < n; ++k) {
            Vec3 x = pk.particles.x[k];
            Eigen::Vector3i img = pk.particles.image[k];
            pk.box.wrap(x, img);
            xs.push_back(x);
            images.push_back(img);
        }
        H5mdTrajectory& tr = h5.trajectory("anneal_prepared");
        tr.append(0, 0.0, xs, nullptr, edges, &images);
        tr.set_particles(species, pk.particles.radius);
    }
    h5.write_attribute("parameters/anneal", "energy_unit", unit.name);
    h5.write_attribute("parameters/anneal", "energy_unit_in_J", unit.in_J);
    h5.write_attribute(
        "parameters/anneal", "note",
        "observables anneal_r<replica>_<path>_<column>: energies and temperatures in J (k_B = 1, T as an "
        "energy); divide by energy_unit_in_J for the scene's unit; time and dt in s; particle order = the "
        "prepared packing's");
    auto write_series = [&](const std::string& prefix, const std::vector<SamplerSample>& ss) {
        // Column, its unit (reduced, converted to SI by the writer), and the member.
        const std::vector<std::tuple<const char*, const char*, double SamplerSample::*>> columns{
            {"T_star", "G d_L^3", &SamplerSample::T_star},  {"T_aux", "G d_L^3", &SamplerSample::T_aux},
            {"E", "G d_L^3", &SamplerSample::E},            {"E_jammed", "G d_L^3", &SamplerSample::E_jammed},
            {"U", "G d_L^3", &SamplerSample::U},            {"T_kin", "G d_L^3", &SamplerSample::T_kin},
            {"T_conf", "G d_L^3", &SamplerSample::T_conf},  {"moving_fraction", "1", &SamplerSample::moving_fraction},
            {"Z", "1", &SamplerSample::Z},                  {"residual_force", "1", &SamplerSample::residual},
            {"dt", "t0", &SamplerSample::dt}};
        std::vector<std::int64_t> step;
        std::vector<double> time;
        for (const auto& o : ss) {
            step.push_back(o.step);
            time.push_back(o.time);
        }
        for (const auto& [name, col_unit, member] : columns) {
            std::vector<double> v;
            v.reserve(ss.size());
            for (const auto& o : ss) v.push_back(o.*member);
            h5.write_observable(prefix + name, step, time, v, col_unit);
        }
    };
    const long trunk_steps = res.schedule.trunk.total_steps();
    for (const auto& rr : res.replicas) {
        const std::string base = fmt::format("anneal_r{}_", rr.replica);
        write_series(base + "trunk_", rr.trunk);
        h5.trajectory(fmt::format("anneal_r{}_trunk_end", rr.replica))
            .append(trunk_steps, rr.trunk.empty() ? 0.0 : rr.trunk.back().time, rr.trunk_positions, nullptr, edges);
        h5.trajectory(fmt::format("anneal_r{}_trunk_end", rr.replica)).set_particles(species, pk.particles.radius);
        for (const auto& b : rr.branches) {
            write_series(base + b.name + "_", b.series);
            H5mdTrajectory& tr = h5.trajectory(fmt::format("anneal_r{}_{}", rr.replica, b.name));
            tr.append(trunk_steps + (b.series.empty() ? 0 : b.series.back().step),
                      b.series.empty() ? 0.0 : b.series.back().time, b.positions, nullptr, edges);
            tr.set_particles(species, pk.particles.radius);
        }
    }
}

/// The Hessian report of an end state, relative to the prepared packing's.
nlohmann::json hessian_json(const HessianReport& h, const HessianReport& prepared, const Units& u) {
    return {{"negative_eigenvalues", h.negative},
            {"zero_modes", h.zero},
            {"zero_modes_expected", 3},
            {"zero_tolerance_relative", h.zero_tol},
            {"rattlers", h.rattlers},
            {"dof", h.dof},
            {"lambda_max", value_with_unit(h.lambda_max * u.stress * u.length, "N/m")},
            {"lowest_eigenvalues", {{"value", h.lowest}, {"unit", "G d_L"}}},
            {"Z_without_rattlers", h.Z_without_rattlers},
            {"mean_log_lambda", h.mean_log_lambda},
            {"mean_log_lambda_minus_prepared", h.mean_log_lambda - prepared.mean_log_lambda},
            {"nonzero_modes", h.nonzero}};
}

/// How the T_aux -> 0 descent of one end state went (null without a descent).
nlohmann::json descent_json(const AnnealBranchResult& br, const Units& u) {
    if (!br.descended) return nullptr;
    const DescentResult& d = br.descent;
    auto joule = [&](double reduced) { return value_with_unit(reduced * u.energy(), "J"); };
    return {{"method", descent_name(br)},
            {"E_jammed_start", joule(d.E_jammed_start)},
            {"residual_start", d.residual_start},
            {"E_jammed_end", joule(d.E_jammed)},
            {"round_off_floor", joule(d.floor)},
            {"at_round_off_floor", d.at_floor},
            {"residual_end", d.residual},
            {"quenched", d.quenched},
            {"E_jammed_before_quench", joule(d.E_jammed_before_quench)},
            {"residual_before_quench", d.residual_before_quench},
            {"lm_iterations", d.newton_iterations},
            {"fire_iterations", d.fire_iterations},
            {"quench_iterations", d.quench_iterations}};
}

/// <E> over the rigid end states only (the flat measure restricted to jammed states); null if none.
nlohmann::json rigid_energy(const std::vector<double>& E, const std::string& unit) {
    if (E.empty()) return nullptr;
    const auto [m, e] = mean_and_error(E);
    nlohmann::json j = value_with_error(m, e, unit);
    j["replicas"] = E.size();
    return j;
}

/// The rigid, rattler-free end states on the flat measure (flat_corrected_mean).
nlohmann::json flat_corrected_energy(const std::vector<double>& E, const std::vector<double>& ln_det,
                                     const std::string& unit) {
    if (E.empty()) return nullptr;
    const WeightedMean w = flat_corrected_mean(E, ln_det);
    nlohmann::json j = value_with_error(w.mean, w.error, unit);
    j["replicas"] = E.size();
    j["effective_replicas"] = w.effective;
    j["definition"] =
        "mean end energy of the rigid end states without rattlers, each weighed by |det' H| (the flat "
        "measure; the raw T_aux -> 0 measure weighs them by 1/|det' H|, E_final_rigid by 1)";
    return j;
}

double end_energy(const AnnealBranchResult& br) { return br.descended ? br.descent.E : br.E_annealed; }

/// One replica's end state on path `br` (path_json's "replicas" entries).
nlohmann::json replica_json(const AnnealReplicaResult& rr, const AnnealBranchResult& br, const AnnealResult& res,
                            const Units& u, const SceneEnergyUnit& unit) {
    const double E_end = end_energy(br);
    return {{"replica", rr.replica},
            {"noise_seed", rr.noise_seed},
            {"E_final", value_with_unit(unit(E_end), unit.name)},
            {"E_final_J", value_with_unit(E_end * u.energy(), "J")},
            {"E_annealed", value_with_unit(unit(br.E_annealed), unit.name)},
            {"E_tail", value_with_error(unit(br.E_tail.mean), unit(br.E_tail.error), unit.name)},
            {"descent", descent_json(br, u)},
            {"hessian", hessian_json(br.hessian, res.prepared_hessian, u)},
            {"rigid", br.hessian.rigid()},
            {"residual_annealed", br.series.empty() ? NAN : br.series.back().residual},
            {"wall_seconds", br.wall_seconds}};
}

/// The path's mean final energy ef against the sheared distribution (null without one); `verdict` is
/// the table's "vs shear" column.
nlohmann::json vs_shear_json(const AnnealSummary& cfg, double ef, const SceneEnergyUnit& unit, std::string& verdict) {
    nlohmann::json vs = nullptr;
    verdict = "-";
    if (cfg.sheared_mean_energy) {
        const double m = *cfg.sheared_mean_energy;
        vs = {{"sheared_mean_energy", value_with_unit(m, unit.name)}, {"relative_difference", (ef - m) / m}};
        if (cfg.sheared_energy_std) {
            const double z = (ef - m) / *cfg.sheared_energy_std;
            vs["z_score"] = z;
            vs["inside_sheared_distribution"] = std::abs(z) <= 2.0;
            verdict = std::abs(z) <= 2.0 ? "inside" : "outside";
        } else {
            vs["inside_sheared_distribution"] = nullptr;
            vs["note"] =
                "the width of the sheared E distribution is not given (anneal.sheared_energy_std, "
                "from the shear module); only the relative difference is reported";
            verdict = fmt::format("{:+.1f}%", 100 * (ef - m) / m);
        }
    }
    return vs;
}

/// The paths' table: header line, then one row per path (path_row).
std::string path_table_header(const std::string& uname) {
    return fmt::format("{:<10} {:>12} {:>9} {:>24} {:>10} {:>24} {:>14} {:>10} {:>10} {:>10} {:>9}\n", "path",
                       fmt::format("T* [{}]", uname), "T*/T_eff", fmt::format("final E [{}]", uname), "E/E_prep",
                       fmt::format("annealed E [{}]", uname), "negative eig.", "quenched", "unjammed", "rigid",
                       "vs shear");
}

/// Path b over the replicas: the results json, with its row of the table in `row`.
nlohmann::json path_json(const AnnealSummary& cfg, const AnnealResult& res, std::size_t b, const Units& u,
                         const SceneEnergyUnit& unit, std::string& row) {
    const AnnealConfig& a = cfg.config;
    std::vector<double> Ef, Ea, Etail, Ef_rigid, Ef_flat, ln_det;
    nlohmann::json reps = nlohmann::json::array();
    std::vector<int> negatives;
    int quenched = 0, unjammed = 0, rigid = 0;
    for (const auto& rr : res.replicas) {
        const AnnealBranchResult& br = rr.branches[b];
        const double E_end = end_energy(br);
        Ef.push_back(unit(E_end));
        Ea.push_back(unit(br.E_annealed));
        Etail.push_back(unit(br.E_tail.mean));
        negatives.push_back(br.hessian.negative);
        quenched += br.descended && br.descent.quenched;
        // No backbone left: every particle a rattler (Z = 0 at the end: no contact at all, E = 0).
        unjammed += br.hessian.dof == 0;
        if (br.hessian.rigid()) {
            ++rigid;
            Ef_rigid.push_back(unit(E_end));
            if (br.hessian.rattlers == 0) {
                Ef_flat.push_back(unit(E_end));
                ln_det.push_back(double(br.hessian.nonzero) * br.hessian.mean_log_lambda);
            }
        }
        reps.push_back(replica_json(rr, br, res, u, unit));
    }
    const auto [ef, efe] = mean_and_error(Ef);
    const auto [ea, eae] = mean_and_error(Ea);
    const auto [et, ete] = mean_and_error(Etail);
    const TemperaturePoint end = res.schedule.branches[b].path.end();
    std::string verdict;
    const nlohmann::json vs = vs_shear_json(cfg, ef, unit, verdict);
    std::string neg;
    for (int x : negatives) neg += (neg.empty() ? "" : ",") + std::to_string(x);
    const std::size_t R = res.replicas.size();
    row = fmt::format(
        "{:<10} {:>12.4g} {:>9.3g} {:>13.5g} +- {:<8.2g} {:>10.5f} {:>13.5g} +- {:<8.2g} {:>14} "
        "{:>6}/{:<3} {:>6}/{:<3} {:>6}/{:<3} {:>9}\n",
        a.branches[b].name, unit(end.T_star), unit(end.T_star) / cfg.T_eff, ef, std::isnan(efe) ? 0.0 : efe,
        ef * unit.in_G / res.E_prepared, ea, std::isnan(eae) ? 0.0 : eae, neg, quenched, R, unjammed, R, rigid, R,
        verdict);
    return {{"name", a.branches[b].name},
            {"T_star_final", value_with_unit(unit(end.T_star), unit.name)},
            {"T_star_final_over_T_eff", unit(end.T_star) / cfg.T_eff},
            {"T_aux_final", value_with_unit(unit(end.T_aux), unit.name)},
            {"descent", a.branches[b].descent},
            {"E_final", value_with_error(ef, efe, unit.name)},
            {"E_final_J", value_with_error(ef * unit.in_J, efe * unit.in_J, "J")},
            {"E_final_over_E_prepared", ef * unit.in_G / res.E_prepared},
            {"E_annealed", value_with_error(ea, eae, unit.name)},
            {"E_tail", value_with_error(et, ete, unit.name)},
            {"error_note",
             "errors: standard error over replicas (independent noise streams from the "
             "same packing; null for one replica); E_tail: mean over the last tail_fraction "
             "of the path, before the descent"},
            {"negative_eigenvalues", negatives},
            {"quenched_replicas", quenched},
            {"unjammed_replicas", unjammed},
            {"unjammed_definition",
             "end states without a backbone (every particle a rattler: no force-bearing network); "
             "they are force balanced (E_jammed = 0) but not jammed"},
            {"rigid_replicas", rigid},
            {"rigid_definition",
             "mechanically stable end states: a backbone exists and its Hessian has no negative mode and no "
             "zero mode besides the 3 translations"},
            {"E_final_rigid", rigid_energy(Ef_rigid, unit.name)},
            {"E_final_flat", flat_corrected_energy(Ef_flat, ln_det, unit.name)},
            {"vs_shear", vs},
            {"replicas", reps}};
}

std::string unit_definition(const AnnealConfig& a, double E_prep) {
    switch (a.energy_unit) {
        case EnergyUnit::seed:
            return fmt::format(
                "the seed's unitless numbers: 1 unit = E_prepared / seed_mean_energy = {:.6g} G d^3 / "
                "{:g}; i.e. the prepared packing's Hertz energy is the seed's sheared <E>",
                E_prep, a.seed_mean_energy);
        case EnergyUnit::G_d3:
            return "the engine's reduced energy G d_L^3";
        case EnergyUnit::J:
            return "joule";
    }
    return "?";
}

/// The prepared packing: its state and Hessian (the reference of the end states' mean_log_lambda).
nlohmann::json prepared_json(const AnnealConfig& a, const AnnealResult& res, const Units& u,
                             const SceneEnergyUnit& unit) {
    const auto& rep = res.packing.report;
    const HessianReport& h = res.prepared_hessian;
    return {{"N", res.packing.particles.size()},
            {"phi", rep.phi},
            {"rescaled_to_phi", a.target_phi > 0},  // prepare.phi: compressed to the pressure, then rescaled
            {"pressure", value_with_unit(rep.pressure * u.stress, "Pa")},
            {"E", value_with_unit(unit(res.E_prepared), unit.name)},
            {"E_J", value_with_unit(res.E_prepared * u.energy(), "J")},
            {"Z", rep.Z},
            {"residual_force", rep.residual},
            {"hessian",
             {{"negative_eigenvalues", h.negative},
              {"rattlers", h.rattlers},
              {"mean_log_lambda", h.mean_log_lambda},
              {"nonzero_modes", h.nonzero},
              {"note",
               "mean_log_lambda: mean ln|lambda| (lambda in G d_L) over the non-zero modes of H; the "
               "T_aux -> 0 limit of exp(-E_jammed/T_aux) weighs a balanced state by 1/|det' H|, so an end "
               "state with mean_log_lambda lower by d over n modes is favoured by exp(n d)"}}}};
}

/// Smallest and largest time step over every series.
std::pair<double, double> time_step_range(const AnnealResult& res) {
    double lo = INFINITY, hi = 0;
    auto scan = [&](const std::vector<SamplerSample>& ss) {
        for (const auto& o : ss) lo = std::min(lo, o.dt), hi = std::max(hi, o.dt);
    };
    for (const auto& rr : res.replicas) {
        scan(rr.trunk);
        for (const auto& b : rr.branches) scan(b.series);
    }
    return {lo, hi};
}

}  // namespace

void AnnealSummary::write_h5(H5Output& h5) const { write_anneal_h5(h5, result, Units(config.prepare.material), unit); }

std::string AnnealSummary::table() const {
    const Units u(config.prepare.material);
    const AnnealResult& res = result;
    std::string table = path_table_header(unit.name);
    for (std::size_t b = 0; b < config.branches.size(); ++b) {
        std::string row;
        path_json(*this, res, b, u, unit, row);
        table += row;
    }
    return table;
}

nlohmann::json AnnealSummary::to_json() const {
    const AnnealConfig& a = config;
    const AnnealResult& res = result;
    const Units u(a.prepare.material);
    nlohmann::json paths = nlohmann::json::array();
    for (std::size_t b = 0; b < a.branches.size(); ++b) {
        std::string row;
        paths.push_back(path_json(*this, res, b, u, unit, row));
    }
    const auto [dt_min, dt_max] = time_step_range(res);
    const std::size_t n = res.packing.particles.size();
    return {
        {"energy_unit",
         {{"name", unit.name},
          {"in_J", unit.in_J},
          {"in_G_d3", unit.in_G},
          {"definition", unit_definition(a, res.E_prepared)}}},
        {"T_eff", value_with_unit(T_eff, unit.name)},
        {"steps_scale", steps_scale},
        {"prepared", prepared_json(a, res, u, unit)},
        {"jammed_energy_constant",
         {{"c", value_with_unit(res.c / (u.stress * u.length), "m/N")},
          {"k_ref", value_with_unit(a.c_factor / res.c * u.stress * u.length, "N/m")},
          {"definition",
           "E_jammed = c sum_a |F_a|^2, c = c_factor / k_ref, k_ref the Hertz stiffness of a large-large "
           "contact carrying P d_L^2"}}},
        {"contact_time", value_with_unit(res.contact_time * u.time(), "s")},
        {"friction", value_with_unit(res.friction / u.time(), "1/s")},
        {"time_step", {{"min", dt_min * u.time()}, {"max", dt_max * u.time()}, {"unit", "s"}}},
        {"moving_fraction_definition",
         fmt::format(
             "fraction of particles displaced by more than {} d_L between consecutive samples (every {} "
             "steps)",
             a.sampler.moving_threshold, a.sampler.sample_interval)},
        {"paths", paths},
        {"md_steps", res.total_steps},
        {"md_steps_resumed", res.steps_resumed},
        {"atom_steps_per_second", double(res.total_steps - res.steps_resumed) * double(n) / res.wall_seconds},
        {"wall_seconds", res.wall_seconds},
        {"table", table()}};
}

}  // namespace edwards
