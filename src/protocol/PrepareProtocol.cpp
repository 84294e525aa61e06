// Prepare protocol: scene keys, replicas on threads, outputs and the printed table.
#include "edwards/protocol/PrepareProtocol.hpp"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <functional>

#include <fmt/format.h>

#include "edwards/core/Parallel.hpp"
#include "edwards/core/Progress.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/Configuration.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

double seed_phi(double pressure_MPa) {
    if (std::abs(pressure_MPa - 1) < 1e-9) return 0.6428;
    if (std::abs(pressure_MPa - 10) < 1e-9) return 0.6623;
    if (std::abs(pressure_MPa - 100) < 1e-9) return 0.7251;
    return NAN;
}

PrepareScene read_prepare_scene(Scene& s) {
    PrepareScene c;
    c.base.material = read_material(s);
    c.base.seed = static_cast<std::uint64_t>(s.get_int("seed", 1, IntRange::non_negative()));
    c.base.n = static_cast<std::size_t>(s.get_int("prepare.n", 1000, IntRange::between(2, 10'000'000)));
    c.base.small_fraction = s.get_double("prepare.small_fraction", 0.5, Range::closed(0, 1));
    const auto P = s.get_double_list("prepare.pressures_MPa", std::vector<double>{1, 10, 100}, Range::left_open(0, 1e4));
    c.base.pressures_Pa.clear();
    for (double x : P) c.base.pressures_Pa.push_back(x * 1e6);
    c.models.clear();
    const bool frictionless = s.get_bool("prepare.frictionless", true);
    const bool frictional = s.get_bool("prepare.frictional", true);
    if (frictionless) c.models.push_back("frictionless");
    if (frictional) c.models.push_back("frictional");
    if (c.models.empty())
        throw InputError(fmt::format("scene file '{}': keys 'prepare.frictionless' and 'prepare.frictional' "
                                     "are both false; at least one model is needed", s.source()));
    c.base.mu = s.get_double("prepare.mu", 0.3, Range::non_negative());
    c.base.restitution = s.get_double("prepare.restitution", 0.5, Range::left_open(0, 1));
    c.base.route = s.get_string("prepare.route", "sequential", {"sequential", "independent"});
    c.base.phi_start = s.get_double("prepare.phi_start", 0.3, Range::open(0, 0.45));
    c.base.pressure_tol = s.get_double("prepare.pressure_tol", 1e-4, Range::left_open(0, 1e-3));
    c.base.force_tol = s.get_double("prepare.force_tol", 1e-9, Range::left_open(0, 1e-2));
    c.base.skin = s.get_double("prepare.skin", 0.1, Range::left_open(0, 1));
    c.replicas = static_cast<int>(s.get_int("prepare.replicas", 3, IntRange::between(1, 1000)));
    c.threads = static_cast<int>(s.get_int("prepare.threads", 0, IntRange::between(0, 1024)));
    s.mark_execution_only("prepare.threads");
    c.write_packings = s.get_bool("output.packings", true);
    return c;
}

namespace {

Configuration to_configuration(const PreparedPacking& pk, const Units& u) {
    Configuration c;
    const Particles& p = pk.particles;
    std::vector<std::size_t> order(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) order[static_cast<std::size_t>(p.id[i])] = i;
    for (std::size_t k : order) {
        Vec3 x = p.x[k];
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        pk.box.wrap(x, img);
        c.positions.push_back(x * u.length);
        c.radii.push_back(p.radius[k] * u.length);
        c.types.push_back(p.species[k] + 1);
        c.densities.push_back(u.density);
    }
    c.box = pk.box.matrix() * u.length;
    return c;
}

std::string packing_name(const std::string& model, double P_Pa) {
    return fmt::format("{}_{}MPa", model, fmt::format("{:g}", P_Pa / 1e6));
}

nlohmann::json tensor_json(const Mat3& m) {
    nlohmann::json a = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
    return a;
}

}  // namespace

nlohmann::json run_prepare_protocol(const PrepareScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                    bool quiet) {
    const Units u(cfg.base.material);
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

    nlohmann::json packings = nlohmann::json::array();
    nlohmann::json table = nlohmann::json::array();
    if (cfg.write_packings) std::filesystem::create_directories(out_dir / "packings");
    std::string text = fmt::format("{:<13} {:>8} {:>16} {:>8} {:>14} {:>14} {:>9} {:>11} {:>10} {:>9}\n", "model",
                                   "P [MPa]", "phi", "seed phi", "Z", "Z (no ratt.)", "rattlers", "E/N [J]",
                                   "max d/R", "residual");
    for (const auto& model : cfg.models)
        for (std::size_t ip = 0; ip < cfg.base.pressures_Pa.size(); ++ip) {
            const double P_Pa = cfg.base.pressures_Pa[ip];
            std::vector<double> phi, Z, Znr, ratt, e, ov, res, press, wall;
            nlohmann::json reps = nlohmann::json::array();
            for (const auto& job : jobs) {
                if (job.model != model) continue;
                const PreparedPacking& pk = job.result[ip];
                const PackingReport& r = pk.report;
                phi.push_back(r.phi);
                Z.push_back(r.Z);
                Znr.push_back(r.Z_without_rattlers);
                ratt.push_back(r.rattler_fraction);
                e.push_back(r.energy_per_particle * u.energy());
                ov.push_back(r.max_overlap_ratio);
                res.push_back(r.residual);
                press.push_back(r.pressure * u.stress);
                wall.push_back(r.wall_seconds);
                const std::string name = fmt::format("{}_r{}", packing_name(model, P_Pa), job.replica);
                reps.push_back({{"name", name},
                                {"seed", cfg.base.seed + job.replica},
                                {"converged", r.converged},
                                {"phi", r.phi},
                                {"pressure", value_with_unit(r.pressure * u.stress, "Pa")},
                                {"stress_tensor", {{"value", tensor_json(r.stress * u.stress)}, {"unit", "Pa"}}},
                                {"Z", r.Z},
                                {"Z_without_rattlers", r.Z_without_rattlers},
                                {"rattler_fraction", r.rattler_fraction},
                                {"energy_per_particle", value_with_unit(r.energy_per_particle * u.energy(), "J")},
                                {"max_overlap_over_radius", r.max_overlap_ratio},
                                {"residual_force", r.residual},
                                {"box_length", value_with_unit(r.box_length * u.length, "m")},
                                {"compression_cycles", r.cycles},
                                {"fire_iterations", r.fire_iterations},
                                {"wall_seconds", r.wall_seconds}});
                // Positions (wrapped, file order = id order) for later stages and other codes.
                const Configuration conf = to_configuration(pk, u);
                std::vector<Vec3> xs;
                for (const auto& x : conf.positions) xs.push_back(x / u.length);
                const std::string group = "prepare/" + name;
                h5.trajectory(name).append(0, 0.0, xs, nullptr, pk.box.matrix().transpose());
                std::vector<double> radii, species;
                for (std::size_t k = 0; k < conf.radii.size(); ++k) {
                    radii.push_back(conf.radii[k] / u.length);
                    species.push_back(conf.types[k] - 1);
                }
                h5.write_series("particles/" + name, "radius", radii, "d_L");
                h5.write_series("particles/" + name, "species", species, "1");
                h5.write_series("observables/" + name, "compression_phi", r.phi_history, "1");
                std::vector<double> ph;
                for (double x : r.pressure_history) ph.push_back(x * u.stress);
                h5.write_series("observables/" + name, "compression_pressure", ph, "Pa");
                if (cfg.write_packings) {
                    TempPath xyz(out_dir / "packings" / (name + ".xyz"));
                    write_extxyz(xyz.temp(), conf);
                    xyz.commit();
                    TempPath data(out_dir / "packings" / (name + ".data"));
                    write_lammps_data(data.temp(), conf);
                    data.commit();
                }
            }
            auto stat = [](const std::vector<double>& x, const std::string& unit) {
                const auto [m, err] = mean_and_error(x);
                return unit.empty() ? nlohmann::json{{"value", m}, {"error", err}} : value_with_error(m, err, unit);
            };
            const double ref = seed_phi(P_Pa / 1e6);
            const auto [phi_m, phi_e] = mean_and_error(phi);
            const auto [Z_m, Z_e] = mean_and_error(Z);
            const auto [Znr_m, Znr_e] = mean_and_error(Znr);
            const auto [r_m, r_e] = mean_and_error(ratt);
            const auto [e_m, e_e] = mean_and_error(e);
            packings.push_back({{"model", model},
                                {"target_pressure", value_with_unit(P_Pa, "Pa")},
                                {"replicas", phi.size()},
                                {"phi", stat(phi, "")},
                                {"seed_phi", std::isnan(ref) ? nlohmann::json(nullptr) : nlohmann::json(ref)},
                                {"pressure", stat(press, "Pa")},
                                {"Z", stat(Z, "")},
                                {"Z_without_rattlers", stat(Znr, "")},
                                {"rattler_fraction", stat(ratt, "")},
                                {"energy_per_particle", stat(e, "J")},
                                {"max_overlap_over_radius", stat(ov, "")},
                                {"residual_force", {{"max", *std::max_element(res.begin(), res.end())}}},
                                {"wall_seconds", stat(wall, "s")},
                                {"packings", reps}});
            text += fmt::format("{:<13} {:>8g} {:>8.4f}+-{:<6.4f} {:>8} {:>7.3f}+-{:<5.3f} {:>7.3f}+-{:<5.3f} {:>9.3f} "
                                "{:>11.3e} {:>10.3e} {:>9.1e}\n",
                                model, P_Pa / 1e6, phi_m, std::isnan(phi_e) ? 0.0 : phi_e,
                                std::isnan(ref) ? "-" : fmt::format("{:.4f}", ref), Z_m, std::isnan(Z_e) ? 0.0 : Z_e,
                                Znr_m, std::isnan(Znr_e) ? 0.0 : Znr_e, r_m, e_m,
                                *std::max_element(ov.begin(), ov.end()), *std::max_element(res.begin(), res.end()));
            (void)r_e;
            (void)e_e;
        }
    std::fputs(text.c_str(), stdout);
    std::fputs("errors are standard errors over replicas (independent random starts); residual = max |F_i| / mean "
               "contact force\n", stdout);
    return {{"packings", packings}, {"table", text}};
}

}  // namespace edwards
