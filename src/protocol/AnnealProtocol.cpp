// Anneal protocol: run, run.h5 series and end states, results json.
#include "edwards/protocol/AnnealProtocol.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "edwards/core/Progress.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

namespace {

const char* descent_name(const AnnealBranchResult& b) {
    if (!b.descended) return "none";
    return b.descent.quenched ? "E_jammed + energy quench" : "E_jammed";
}

}  // namespace

nlohmann::json run_anneal_protocol(const AnnealScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                   bool quiet, const CheckpointOptions* checkpoint) {
    (void)out_dir;  // everything goes to run.h5 and summary.json
    const AnnealConfig& a = cfg.config;
    const Units u(a.prepare.material);
    Progress progress("anneal", 0, !quiet);
    std::optional<CheckpointOptions> ck;
    if (checkpoint) {
        ck = *checkpoint;
        ck->interval_seconds = cfg.checkpoint_seconds;
    }
    const AnnealResult res = run_anneal(
        a, [&](long done, long total) { progress.update(done, fmt::format("of {} MD steps", total)); },
        ck ? &*ck : nullptr);
    progress.finish();

    const double unit_G = res.energy_unit;      // one scene unit in G d^3
    const double unit_J = unit_G * u.energy();  // ... in J
    const std::string uname = to_string(a.energy_unit);
    auto in_unit = [&](double reduced) { return reduced / unit_G; };
    const std::size_t n = res.packing.particles.size();

    // run.h5: the prepared packing, series per (replica, branch) in SI, end states.
    {
        const auto& pk = res.packing;
        std::vector<double> radii, species;
        for (std::size_t k = 0; k < n; ++k) {
            radii.push_back(pk.particles.radius[k]);
            species.push_back(pk.particles.species[k]);
        }
        std::vector<Vec3> xs;
        for (const Vec3& x0 : pk.particles.x) {
            Vec3 x = x0;
            Eigen::Vector3i img = Eigen::Vector3i::Zero();
            pk.box.wrap(x, img);
            xs.push_back(x);
        }
        h5.trajectory("anneal_prepared").append(0, 0.0, xs, nullptr, pk.box.matrix().transpose());
        h5.write_series("particles/anneal_prepared", "radius", radii, "d_L");
        h5.write_series("particles/anneal_prepared", "species", species, "1");
    }
    h5.write_attribute("observables/anneal", "energy_unit", uname);
    h5.write_attribute("observables/anneal", "energy_unit_in_J", unit_J);
    h5.write_attribute(
        "observables/anneal", "note",
        "energies and temperatures in J (k_B = 1, T as an energy); divide by energy_unit_in_J for "
        "the scene's unit; time and dt in s; particle order = the prepared packing's");
    auto write_series = [&](const std::string& group, const std::vector<SamplerSample>& ss) {
        // Column, SI unit, its factor from reduced units, and the member.
        const double J = u.energy(), s = u.time();
        const std::vector<std::tuple<const char*, const char*, double, double SamplerSample::*>> columns{
            {"time", "s", s, &SamplerSample::time},          {"T_star", "J", J, &SamplerSample::T_star},
            {"T_aux", "J", J, &SamplerSample::T_aux},        {"E", "J", J, &SamplerSample::E},
            {"E_jammed", "J", J, &SamplerSample::E_jammed},  {"U", "J", J, &SamplerSample::U},
            {"T_kin", "J", J, &SamplerSample::T_kin},        {"T_conf", "J", J, &SamplerSample::T_conf},
            {"moving_fraction", "1", 1.0, &SamplerSample::moving_fraction},
            {"Z", "1", 1.0, &SamplerSample::Z},              {"residual_force", "1", 1.0, &SamplerSample::residual},
            {"dt", "s", s, &SamplerSample::dt}};
        std::vector<double> step;
        for (const auto& o : ss) step.push_back(double(o.step));
        h5.write_series(group, "step", step, "1");
        for (const auto& [name, unit, factor, member] : columns) {
            std::vector<double> v;
            v.reserve(ss.size());
            for (const auto& o : ss) v.push_back(o.*member * factor);
            h5.write_series(group, name, v, unit);
        }
    };
    for (const auto& rr : res.replicas) {
        const std::string base = fmt::format("observables/anneal/r{}", rr.replica);
        write_series(base + "/trunk", rr.trunk);
        const long trunk_steps = res.schedule.trunk.total_steps();
        h5.trajectory(fmt::format("anneal_r{}_trunk_end", rr.replica))
            .append(trunk_steps, rr.trunk.empty() ? 0.0 : rr.trunk.back().time, rr.trunk_positions, nullptr,
                    res.packing.box.matrix().transpose());
        for (const auto& b : rr.branches) {
            write_series(base + "/" + b.name, b.series);
            h5.trajectory(fmt::format("anneal_r{}_{}", rr.replica, b.name))
                .append(trunk_steps + (b.series.empty() ? 0 : b.series.back().step),
                        b.series.empty() ? 0.0 : b.series.back().time, b.positions, nullptr,
                        res.packing.box.matrix().transpose());
        }
    }

    // Results.
    const double E_prep = res.E_prepared;
    nlohmann::json paths = nlohmann::json::array();
    std::string table =
        fmt::format("{:<10} {:>12} {:>9} {:>24} {:>10} {:>24} {:>14} {:>10} {:>10} {:>9}\n", "path",
                    fmt::format("T* [{}]", uname), "T*/T_eff", fmt::format("final E [{}]", uname), "E/E_prep",
                    fmt::format("annealed E [{}]", uname), "negative eig.", "quenched", "unjammed", "vs shear");
    for (std::size_t b = 0; b < a.branches.size(); ++b) {
        std::vector<double> Ef, Ea, Etail;
        nlohmann::json reps = nlohmann::json::array();
        std::vector<int> negatives;
        int quenched = 0, unjammed = 0;
        for (const auto& rr : res.replicas) {
            const AnnealBranchResult& br = rr.branches[b];
            const double E_end = br.descended ? br.descent.E : br.E_annealed;
            Ef.push_back(in_unit(E_end));
            Ea.push_back(in_unit(br.E_annealed));
            Etail.push_back(in_unit(br.E_tail.mean));
            negatives.push_back(br.hessian.negative);
            quenched += br.descended && br.descent.quenched;
            // No backbone left: every particle a rattler (Z = 0 at the end: no contact at all, E = 0).
            unjammed += br.hessian.dof == 0;
            nlohmann::json d = nullptr;
            if (br.descended)
                d = {{"method", descent_name(br)},
                     {"E_jammed_start", value_with_unit(br.descent.E_jammed_start * u.energy(), "J")},
                     {"residual_start", br.descent.residual_start},
                     {"E_jammed_end", value_with_unit(br.descent.E_jammed * u.energy(), "J")},
                     {"round_off_floor", value_with_unit(br.descent.floor * u.energy(), "J")},
                     {"at_round_off_floor", br.descent.at_floor},
                     {"residual_end", br.descent.residual},
                     {"quenched", br.descent.quenched},
                     {"E_jammed_before_quench",
                      value_with_unit(br.descent.E_jammed_before_quench * u.energy(), "J")},
                     {"residual_before_quench", br.descent.residual_before_quench},
                     {"lm_iterations", br.descent.newton_iterations},
                     {"fire_iterations", br.descent.fire_iterations},
                     {"quench_iterations", br.descent.quench_iterations}};
            reps.push_back(
                {{"replica", rr.replica},
                 {"noise_seed", rr.noise_seed},
                 {"E_final", value_with_unit(in_unit(E_end), uname)},
                 {"E_final_J", value_with_unit(E_end * u.energy(), "J")},
                 {"E_annealed", value_with_unit(in_unit(br.E_annealed), uname)},
                 {"E_tail", value_with_error(in_unit(br.E_tail.mean), in_unit(br.E_tail.error), uname)},
                 {"descent", d},
                 {"hessian",
                  {{"negative_eigenvalues", br.hessian.negative},
                   {"zero_modes", br.hessian.zero},
                   {"zero_modes_expected", 3},
                   {"zero_tolerance_relative", br.hessian.zero_tol},
                   {"rattlers", br.hessian.rattlers},
                   {"dof", br.hessian.dof},
                   {"lambda_max", value_with_unit(br.hessian.lambda_max * u.stress * u.length, "N/m")},
                   {"lowest_eigenvalues", {{"value", br.hessian.lowest}, {"unit", "G d_L"}}},
                   {"Z_without_rattlers", br.hessian.Z_without_rattlers},
                   {"mean_log_lambda", br.hessian.mean_log_lambda},
                   {"mean_log_lambda_minus_prepared",
                    br.hessian.mean_log_lambda - res.prepared_hessian.mean_log_lambda},
                   {"nonzero_modes", br.hessian.nonzero}}},
                 {"residual_annealed", br.series.empty() ? NAN : br.series.back().residual},
                 {"wall_seconds", br.wall_seconds}});
        }
        const auto [ef, efe] = mean_and_error(Ef);
        const auto [ea, eae] = mean_and_error(Ea);
        const auto [et, ete] = mean_and_error(Etail);
        const TemperaturePoint end = res.schedule.branches[b].path.end();
        nlohmann::json vs = nullptr;
        std::string verdict = "-";
        if (cfg.sheared_mean_energy) {
            const double m = *cfg.sheared_mean_energy;
            vs = {{"sheared_mean_energy", value_with_unit(m, uname)}, {"relative_difference", (ef - m) / m}};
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
        paths.push_back({{"name", a.branches[b].name},
                         {"T_star_final", value_with_unit(in_unit(end.T_star), uname)},
                         {"T_star_final_over_T_eff", in_unit(end.T_star) / cfg.T_eff},
                         {"T_aux_final", value_with_unit(in_unit(end.T_aux), uname)},
                         {"descent", a.branches[b].descent},
                         {"E_final", value_with_error(ef, efe, uname)},
                         {"E_final_J", value_with_error(ef * unit_J, efe * unit_J, "J")},
                         {"E_final_over_E_prepared", ef * unit_G / E_prep},
                         {"E_annealed", value_with_error(ea, eae, uname)},
                         {"E_tail", value_with_error(et, ete, uname)},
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
                         {"vs_shear", vs},
                         {"replicas", reps}});
        std::string neg;
        for (int x : negatives) {
            if (!neg.empty()) neg += ',';
            neg += std::to_string(x);
        }
        table += fmt::format(
            "{:<10} {:>12.4g} {:>9.3g} {:>13.5g} +- {:<8.2g} {:>10.5f} {:>13.5g} +- {:<8.2g} {:>14} "
            "{:>6}/{:<3} {:>6}/{:<3} {:>9}\n",
            a.branches[b].name, in_unit(end.T_star), in_unit(end.T_star) / cfg.T_eff, ef,
            std::isnan(efe) ? 0.0 : efe, ef * unit_G / E_prep, ea, std::isnan(eae) ? 0.0 : eae, neg, quenched,
            res.replicas.size(), unjammed, res.replicas.size(), verdict);
    }

    double dt_min = INFINITY, dt_max = 0;
    for (const auto& rr : res.replicas) {
        for (const auto& o : rr.trunk) dt_min = std::min(dt_min, o.dt), dt_max = std::max(dt_max, o.dt);
        for (const auto& b : rr.branches)
            for (const auto& o : b.series) dt_min = std::min(dt_min, o.dt), dt_max = std::max(dt_max, o.dt);
    }
    const Units& U0 = u;
    std::string definition;
    switch (a.energy_unit) {
        case EnergyUnit::seed:
            definition = fmt::format(
                "the seed's unitless numbers: 1 unit = E_prepared / seed_mean_energy = {:.6g} G d^3 / "
                "{:g}; i.e. the prepared packing's Hertz energy is the seed's sheared <E>",
                E_prep, a.seed_mean_energy);
            break;
        case EnergyUnit::G_d3:
            definition = "the engine's reduced energy G d_L^3";
            break;
        case EnergyUnit::J:
            definition = "joule";
            break;
    }
    const double k_ref = a.c_factor / res.c;
    nlohmann::json out = {
        {"energy_unit", {{"name", uname}, {"in_J", unit_J}, {"in_G_d3", unit_G}, {"definition", definition}}},
        {"T_eff", value_with_unit(cfg.T_eff, uname)},
        {"steps_scale", cfg.steps_scale},
        {"prepared",
         {{"N", n},
          {"phi", res.packing.report.phi},
          {"pressure", value_with_unit(res.packing.report.pressure * U0.stress, "Pa")},
          {"E", value_with_unit(in_unit(E_prep), uname)},
          {"E_J", value_with_unit(E_prep * U0.energy(), "J")},
          {"Z", res.packing.report.Z},
          {"residual_force", res.packing.report.residual},
          {"hessian",
           {{"negative_eigenvalues", res.prepared_hessian.negative},
            {"rattlers", res.prepared_hessian.rattlers},
            {"mean_log_lambda", res.prepared_hessian.mean_log_lambda},
            {"nonzero_modes", res.prepared_hessian.nonzero},
            {"note",
             "mean_log_lambda: mean ln|lambda| (lambda in G d_L) over the non-zero modes of H; the "
             "T_aux -> 0 limit of exp(-E_jammed/T_aux) weighs a balanced state by 1/|det' H|, so an end "
             "state with mean_log_lambda lower by d over n modes is favoured by exp(n d)"}}}}},
        {"jammed_energy_constant",
         {{"c", value_with_unit(res.c / (U0.stress * U0.length), "m/N")},
          {"k_ref", value_with_unit(k_ref * U0.stress * U0.length, "N/m")},
          {"definition",
           "E_jammed = c sum_a |F_a|^2, c = c_factor / k_ref, k_ref the Hertz stiffness of a large-large "
           "contact carrying P d_L^2"}}},
        {"contact_time", value_with_unit(res.contact_time * U0.time(), "s")},
        {"friction", value_with_unit(res.friction / U0.time(), "1/s")},
        {"time_step", {{"min", dt_min * U0.time()}, {"max", dt_max * U0.time()}, {"unit", "s"}}},
        {"moving_fraction_definition",
         fmt::format(
             "fraction of particles displaced by more than {} d_L between consecutive samples (every {} "
             "steps)",
             a.sampler.moving_threshold, a.sampler.sample_interval)},
        {"paths", paths},
        {"md_steps", res.total_steps},
        {"atom_steps_per_second", double(res.total_steps) * double(n) / res.wall_seconds},
        {"wall_seconds", res.wall_seconds},
        {"table", table}};
    std::fputs(table.c_str(), stdout);
    std::fputs(
        fmt::format(
            "final E after T_aux -> 0 (descent); +- standard error over {} replicas; E_prep = prepared "
            "packing = {:.6g} {}; negative eig. = negative eigenvalues of the Hessian per replica "
            "(rattlers and translations discounted); unjammed = end states without a force-bearing "
            "network (every particle a rattler)\n",
            res.replicas.size(), in_unit(E_prep), uname)
            .c_str(),
        stdout);
    return out;
}

}  // namespace edwards
