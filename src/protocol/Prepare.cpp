// The prepare protocol: random start, pressure-controlled compression, packing analysis.
#include "edwards/protocol/Prepare.hpp"

#include <chrono>
#include <type_traits>

#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/box/AffineScaling.hpp"
#include "edwards/contact/WithContactModel.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/integrate/Compression.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/protocol/PackingFile.hpp"

namespace edwards {

namespace {

/// The packing's state at its box: phi, stress and pressure, contact statistics (rattlers: fewer
/// than min_contacts), energy, overlap and the force residual; the compression history is left alone.
void measure_state(PackingReport& r, const Particles& p, const PeriodicBox& box, const ForceTotals& totals,
                   const NeighborList& list, int min_contacts, double residual, bool converged) {
    r.phi = solid_volume(p) / box.volume();
    r.stress = totals.virial / box.volume();
    r.pressure = static_pressure(totals, box.volume());
    const ContactStatistics cs = contact_statistics(p, list, min_contacts);
    r.Z = cs.Z;
    r.Z_without_rattlers = cs.Z_without_rattlers;
    r.rattler_fraction = cs.rattler_fraction;
    r.energy_per_particle = totals.energy / p.size();
    r.max_overlap_ratio = totals.max_overlap_ratio;
    r.residual = residual;
    r.box_length = box.lengths().x();
    r.converged = converged;
}

template <class Model>
PackingReport compress(Particles& p, PeriodicBox& box, const Model& model, const PrepareConfig& cfg,
                       double P_target, int min_contacts) {
    const auto t0 = std::chrono::steady_clock::now();
    ForceField<Model, PeriodicBox> ff(model, cfg.skin);
    ff.set_overlap_limit(2.0);  // the random start may overlap; compression keeps overlaps small
    const ReducedElastic el(cfg.material.poisson_ratio);
    CompressionParams cp;
    cp.pressure = P_target;
    cp.pressure_tol = cfg.pressure_tol;
    cp.fire = fire_params_for_pressure(P_target, el.E_star, cfg.force_tol);
    const CompressionResult cr = compress_to_pressure(p, box, ff, cp);

    PackingReport r;
    measure_state(r, p, box, cr.totals, ff.list(), min_contacts, cr.residual, cr.converged);
    r.pressure = cr.pressure;
    r.cycles = cr.cycles;
    r.fire_iterations = cr.fire_iterations;
    r.phi_history = cr.phi_history;
    r.pressure_history = cr.pressure_history;
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

}  // namespace

PreparedPacking rescale_to_phi(const PreparedPacking& packing, double phi, const PrepareConfig& cfg) {
    if (cfg.frictional) throw InputError("rescale_to_phi: only frictionless packings are rescaled");
    if (!(phi > 0 && phi < 1)) throw InputError(fmt::format("rescale_to_phi: phi must be in (0, 1), got {}", phi));
    const auto t0 = std::chrono::steady_clock::now();
    PreparedPacking out = packing;
    Particles& p = out.particles;
    scale_affinely(p, out.box, std::cbrt(solid_volume(p) / out.box.volume() / phi));
    const ReducedElastic el(cfg.material.poisson_ratio);
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{HertzNormal{el.E_star}}, cfg.skin);
    const double P0 = packing.report.pressure > 0 ? packing.report.pressure : 1e-4;
    const FireResult fr = fire_minimize(p, out.box, ff, fire_params_for_pressure(P0, el.E_star, cfg.force_tol));
    measure_state(out.report, p, out.box, fr.totals, ff.list(), 4, fr.residual, fr.converged);
    out.report.fire_iterations += fr.iterations;
    out.report.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

std::vector<PreparedPacking> run_prepare(const PrepareConfig& cfg) {
    cfg.material.validate();
    const Units units(cfg.material);
    const ReducedElastic el(cfg.material.poisson_ratio);
    RandomPackingSpec spec;
    spec.n = cfg.n;
    spec.small_fraction = cfg.small_fraction;
    spec.radius_ratio = cfg.material.radius_ratio;
    spec.phi = cfg.phi_start;
    spec.seed = cfg.seed;

    ContactModelParams model;
    model.E_star = el.E_star;
    model.G_star = el.G_star;
    model.mu = cfg.mu;
    if (cfg.frictional) model.gamma = damping_from_restitution(cfg.restitution);

    std::vector<PreparedPacking> out;
    Particles p;
    PeriodicBox box{1.0};
    if (cfg.from.empty()) {
        box = make_random_packing(spec, p);
    } else {
        PackingFile file = read_packing_file(cfg.from, cfg.material, cfg.n, "PrepareConfig::n");
        p = std::move(file.particles);
        box = file.box;
    }
    const Particles start = p;
    const PeriodicBox start_box = box;
    if (cfg.frictional) {
        p.enable_rotation();
    }
    for (double P_Pa : cfg.pressures_Pa) {
        if (cfg.route == "independent") {
            p = start;
            box = start_box;
            if (cfg.frictional) p.enable_rotation();
        }
        const double P = P_Pa / units.stress;
        // Frictional packings count rattlers with fewer than 2 contacts, frictionless ones with fewer than 4.
        const char* name = cfg.frictional ? "frictional" : "frictionless";
        PackingReport r = with_contact_model(name, model, [&](const auto& m) {
            return compress(p, box, m, cfg, P, std::decay_t<decltype(m)>::needs_history ? 2 : 4);
        });
        r.target_pressure_Pa = P_Pa;
        out.push_back({r, p, box});
    }
    return out;
}

}  // namespace edwards
