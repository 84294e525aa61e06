// The prepare protocol's result as JSON (summary.json), as run.h5 packings, as packing files and as the table.
#include "edwards/protocol/PrepareSummary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/Configuration.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Run.hpp"

namespace edwards {

double seed_phi(double pressure_MPa) {
    if (std::abs(pressure_MPa - 1) < 1e-9) return 0.6428;
    if (std::abs(pressure_MPa - 10) < 1e-9) return 0.6623;
    if (std::abs(pressure_MPa - 100) < 1e-9) return 0.7251;
    return NAN;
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

nlohmann::json tensor_json(const Mat3& m) {
    nlohmann::json a = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
    return a;
}

nlohmann::json replica_json(const PrepareSummary::Replica& rep, const Units& u) {
    const PackingReport& r = rep.packing.report;
    return {{"name", rep.name},
            {"seed", rep.seed},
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
            {"wall_seconds", r.wall_seconds}};
}

/// The replicas' reports of one group, column by column (SI where a unit is stated).
struct GroupColumns {
    std::vector<double> phi, Z, Znr, ratt, e, ov, res, press, wall;
    GroupColumns(const PrepareSummary::Group& g, const Units& u) {
        for (const auto& rep : g.replicas) {
            const PackingReport& r = rep.packing.report;
            phi.push_back(r.phi);
            Z.push_back(r.Z);
            Znr.push_back(r.Z_without_rattlers);
            ratt.push_back(r.rattler_fraction);
            e.push_back(r.energy_per_particle * u.energy());
            ov.push_back(r.max_overlap_ratio);
            res.push_back(r.residual);
            press.push_back(r.pressure * u.stress);
            wall.push_back(r.wall_seconds);
        }
    }
};

nlohmann::json group_json(const PrepareSummary::Group& g, const Units& u) {
    const GroupColumns c(g, u);
    auto stat = [](const std::vector<double>& x, const std::string& unit) {
        const auto [m, err] = mean_and_error(x);
        return unit.empty() ? nlohmann::json{{"value", m}, {"error", err}} : value_with_error(m, err, unit);
    };
    const double ref = seed_phi(g.pressure_Pa / 1e6);
    nlohmann::json reps = nlohmann::json::array();
    for (const auto& rep : g.replicas) reps.push_back(replica_json(rep, u));
    return {{"model", g.model},
            {"target_pressure", value_with_unit(g.pressure_Pa, "Pa")},
            {"replicas", c.phi.size()},
            {"phi", stat(c.phi, "")},
            {"seed_phi", std::isnan(ref) ? nlohmann::json(nullptr) : nlohmann::json(ref)},
            {"pressure", stat(c.press, "Pa")},
            {"Z", stat(c.Z, "")},
            {"Z_without_rattlers", stat(c.Znr, "")},
            {"rattler_fraction", stat(c.ratt, "")},
            {"energy_per_particle", stat(c.e, "J")},
            {"max_overlap_over_radius", stat(c.ov, "")},
            {"residual_force", {{"max", *std::max_element(c.res.begin(), c.res.end())}}},
            {"wall_seconds", stat(c.wall, "s")},
            {"packings", reps}};
}

std::string group_row(const PrepareSummary::Group& g, const Units& u) {
    const GroupColumns c(g, u);
    const double ref = seed_phi(g.pressure_Pa / 1e6);
    const auto [phi_m, phi_e] = mean_and_error(c.phi);
    const auto [Z_m, Z_e] = mean_and_error(c.Z);
    const auto [Znr_m, Znr_e] = mean_and_error(c.Znr);
    const double r_m = mean_and_error(c.ratt).first, e_m = mean_and_error(c.e).first;
    return fmt::format("{:<13} {:>8g} {:>8.4f}+-{:<6.4f} {:>8} {:>7.3f}+-{:<5.3f} {:>7.3f}+-{:<5.3f} {:>9.3f} "
                       "{:>11.3e} {:>10.3e} {:>9.1e}\n",
                       g.model, g.pressure_Pa / 1e6, phi_m, std::isnan(phi_e) ? 0.0 : phi_e,
                       std::isnan(ref) ? "-" : fmt::format("{:.4f}", ref), Z_m, std::isnan(Z_e) ? 0.0 : Z_e, Znr_m,
                       std::isnan(Znr_e) ? 0.0 : Znr_e, r_m, e_m, *std::max_element(c.ov.begin(), c.ov.end()),
                       *std::max_element(c.res.begin(), c.res.end()));
}

}  // namespace

nlohmann::json PrepareSummary::to_json() const {
    const Units u(material);
    nlohmann::json packings = nlohmann::json::array();
    for (const Group& g : groups) packings.push_back(group_json(g, u));
    return {{"packings", packings}, {"table", table()}};
}

std::string PrepareSummary::table() const {
    const Units u(material);
    std::string text = fmt::format("{:<13} {:>8} {:>16} {:>8} {:>14} {:>14} {:>9} {:>11} {:>10} {:>9}\n", "model",
                                   "P [MPa]", "phi", "seed phi", "Z", "Z (no ratt.)", "rattlers", "E/N [J]",
                                   "max d/R", "residual");
    for (const Group& g : groups) text += group_row(g, u);
    return text;
}

void PrepareSummary::write_h5(H5Output& h5) const {
    const Units u(material);
    h5.set_reduced_units(u.length, u.time(), u.stress);
    for (const Group& g : groups)
        for (const Replica& rep : g.replicas) {
            const PreparedPacking& pk = rep.packing;
            const PackingReport& r = pk.report;
            const Particles& p = pk.particles;
            // Positions (wrapped, file order = id order) with their images, for later stages and other codes.
            std::vector<Vec3> xs(p.size());
            std::vector<Eigen::Vector3i> images(p.size());
            std::vector<double> radii(p.size());
            std::vector<int> species(p.size());
            for (std::size_t k = 0; k < p.size(); ++k) {
                const auto i = static_cast<std::size_t>(p.id[k]);
                xs[i] = p.x[k];
                images[i] = p.image[k];
                pk.box.wrap(xs[i], images[i]);
                radii[i] = p.radius[k];
                species[i] = p.species[k];
            }
            H5mdTrajectory& tr = h5.trajectory(rep.name);
            tr.append(0, 0.0, xs, nullptr, pk.box.matrix().transpose(), &images);
            tr.set_particles(species, radii);
            // The compression, one entry per cycle (step = cycle; not a time series: no time).
            std::vector<std::int64_t> cycle(r.phi_history.size());
            for (std::size_t k = 0; k < cycle.size(); ++k) cycle[k] = static_cast<std::int64_t>(k);
            h5.write_observable(rep.name + "_compression_phi", cycle, {}, r.phi_history, "1");
            h5.write_observable(rep.name + "_compression_pressure", cycle, {}, r.pressure_history, "G");
        }
}

void PrepareSummary::write_packings(const std::filesystem::path& dir) const {
    const Units u(material);
    std::filesystem::create_directories(dir / "packings");
    for (const Group& g : groups)
        for (const Replica& rep : g.replicas) {
            const Configuration conf = to_configuration(rep.packing, u);
            TempPath xyz(dir / "packings" / (rep.name + ".xyz"));
            write_extxyz(xyz.temp(), conf);
            xyz.commit();
            TempPath data(dir / "packings" / (rep.name + ".data"));
            write_lammps_data(data.temp(), conf);
            data.commit();
        }
}

}  // namespace edwards
