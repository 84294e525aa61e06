// Shear stage: pre-shear under pressure control, constant-volume transient, measurement.
#include "edwards/protocol/Shear.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "edwards/box/AffineScaling.hpp"
#include "edwards/box/LeesEdwardsImages.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/contact/WithContactModel.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/io/Archive.hpp"
#include "ShearQuench.hpp"
#include "ShearRecordArchive.hpp"
#include "ShearSamples.hpp"
#include "ShearTracers.hpp"

namespace edwards {

/// The stages a call runs: all of them, or only the pressure-controlled pre-shear.
enum class Stages { all, preshear_only };

/// The state a ShearRun keeps between blocks (ShearState, one for each contact model). A null
/// control: none (the run goes to its end).
struct ShearRun::Impl {
    virtual ~Impl() = default;
    virtual void begin(Stages stages, const RunControl* control) = 0;
    virtual bool extend(long samples, const RunControl* control) = 0;
    virtual bool finish(const RunControl* control) = 0;
    virtual long samples_due() const = 0;
    virtual void save(ArchiveWriter& a) const = 0;
    virtual void load(ArchiveReader& a) = 0;
    ShearRecord rec;
};

namespace {

using namespace shear_samples;
using namespace shear_stages;

/// A stop request before the measurement: nothing of the job is kept (it starts again on resume).
void throw_if_stopped(const RunControl* control) {
    if (control && control->stop && control->stop->load(std::memory_order_relaxed))
        throw Interrupted("stopped in the pre-shear or transient of a shear job (not checkpointed there: the "
                          "job starts again)");
}

/// Pressure-controlled pre-shear (Berendsen-type isotropic rescaling of box and positions): brings
/// the packing to P_t in its sheared steady state before the constant-volume measurement. Returns
/// the smoothed pressure at the end.
template <class Model>
double preshear(const ShearConfig& cfg, Particles& p, LeesEdwardsBox& box, ForceField<Model, LeesEdwardsBox>& ff,
                ForceTotals& ft, long steps, double dt, double tc, double P_t, const RunControl* control) {
    auto pressure_now = [&](const ForceTotals& t) {
        return (t.virial.trace() + kinetic_tensor(p).trace()) / (3.0 * box.volume());
    };
    const double tau = cfg.barostat_time * tc;
    double P_avg = pressure_now(ft);
    for (long k = 0; k < steps; ++k) {
        throw_if_stopped(control);
        ft = sllod_step(p, box, ff, dt, true);
        const double P = pressure_now(ft);
        P_avg += (P - P_avg) * std::min(1.0, dt / (0.05 * tau));  // smooth the instantaneous pressure
        double ds = (dt / tau) * (P_avg - P_t) / (3.0 * P_t);
        ds = std::clamp(ds, -1e-5, 1e-5);
        scale_affinely(p, box, 1.0 + ds);
    }
    return P_avg;
}

/// One step of the ramp of the box to `V_target` over the `remaining` steps left of it (the last
/// step lands on it): box and positions scaled affinely, as by the barostat.
void ramp_volume(Particles& p, LeesEdwardsBox& box, double V_target, long remaining) {
    scale_affinely(p, box, std::pow(V_target / box.volume(), 1.0 / (3.0 * static_cast<double>(remaining))));
}

/// One shear run's state between its measurement blocks: the stages of run_shear, then the
/// measurement continued sample by sample (ShearRun::extend), bitwise as if it had been one loop.
template <class Model>
class ShearState final : public ShearRun::Impl {
public:
    ShearState(const ShearConfig& cfg, Particles p, const PeriodicBox& box0, const Model& model)
        : m_cfg(cfg), m_p(std::move(p)), m_box(box0.lengths(), cfg.shear_rate), m_ff(model, cfg.skin) {}

    /// The pre-shear, and unless preshear_only the transient and the first cfg.samples samples.
    void begin(Stages stages, const RunControl* control) override {
        const auto wall0 = std::chrono::steady_clock::now();
        const ShearConfig& cfg = m_cfg;
        Particles& p = m_p;
        const Units u(cfg.material);
        const ReducedElastic el(cfg.material.poisson_ratio);
        const double P_t = cfg.pressure_Pa / u.stress;
        const double tc = hertz_contact_time(P_t, 0.5, sphere_volume(0.5), el.E_star);
        m_dt = cfg.dt_fraction * tc;
        for (auto& v : p.v) v.setZero();  // start on the affine profile (peculiar velocity zero)
        for (auto& w : p.omega) w.setZero();
        rec.dt = m_dt;
        rec.shear_rate = cfg.shear_rate;
        rec.preshear_phi_start = solid_volume(p) / m_box.volume();
        apply_tracer_forces(cfg, p, rec);
        m_species = record_species(p, rec);

        m_ff.update(p, m_box);
        m_ft = m_ff.compute(p, m_box, 0.0);
        auto steps_for = [&](double strain) { return static_cast<long>(std::ceil(strain / (cfg.shear_rate * m_dt))); };

        // 1. Pre-shear at the target pressure, 2. constant-volume transient, 3. measurement.
        const long n_pre = cfg.preshear_strain > 0 ? steps_for(cfg.preshear_strain) : 0;
        rec.preshear_pressure_end = preshear(cfg, p, m_box, m_ff, m_ft, n_pre, m_dt, tc, P_t, control);
        if (stages == Stages::preshear_only) {
            rec.phi = solid_volume(p) / m_box.volume();
            rec.volume = m_box.volume();
            rec.steps = n_pre;
            rec.wall_seconds = seconds_since(wall0);
            return;
        }
        const long n_eq = steps_for(cfg.equilibration_strain);  // >= 1 when cfg.phi > 0 (run_stages)
        const long n_ramp = cfg.phi > 0 ? std::max<long>(1, n_eq / 2) : 0;  // to cfg.phi, then constant volume
        const double V_target = cfg.phi > 0 ? solid_volume(p) / cfg.phi : 0.0;
        for (long k = 0; k < n_eq; ++k) {
            throw_if_stopped(control);
            if (k < n_ramp) ramp_volume(p, m_box, V_target, n_ramp - k);
            m_ft = sllod_step(p, m_box, m_ff, m_dt, false);
        }
        const long n_meas = std::max<long>(cfg.samples, steps_for(cfg.measure_strain));
        m_every = std::max<long>(1, n_meas / cfg.samples);
        rec.dt_sample = m_every * m_dt;
        rec.phi = solid_volume(p) / m_box.volume();
        rec.volume = m_box.volume();
        rec.z.assign(p.size(), {});
        rec.T_k.assign(m_species, {});
        m_strain0 = m_box.strain();
        m_last_offset = m_box.offset();
        if (cfg.trajectory_every > 0) m_images.start(p, m_box, m_ff.list().builds());
        m_steps_before = n_pre + n_eq;
        rec.wall_seconds = seconds_since(wall0);
        plan(cfg.samples);
        if (!control) run_to_goal(nullptr);  // with one, finish() measures them
    }

    bool extend(long samples, const RunControl* control) override {
        plan(samples);
        return run_to_goal(control);
    }
    bool finish(const RunControl* control) override { return run_to_goal(control); }
    long samples_due() const override { return (m_k_goal - m_k) / m_every; }

    void save(ArchiveWriter& a) const override {
        a.put(std::string("ShearRun"));
        a.put(std::string(model_name));
        save_particles(a, m_p);
        a.put(m_box.lengths());
        a.put(m_box.shear_rate());
        a.put(m_box.strain());
        a.put(m_box.offset());
        m_ff.list().save(a);
        a.put(m_ff.history());
        a.put(m_dt);
        for (long v : {long(m_species), m_every, m_k, m_k_goal, m_steps_before}) a.put(static_cast<std::int64_t>(v));
        a.put(m_strain0);
        a.put(m_last_offset);
        m_images.save(a);
        save_shear_record(a, rec);
    }

    /// Restore save()'s state into a state built for the same cfg; the forces and torques are the
    /// saved ones (recomputing them would advance the contact histories).
    void load(ArchiveReader& a) override {
        const std::string file = a.path().string();
        if (a.get_string() != "ShearRun")
            throw InputError(fmt::format("checkpoint '{}': no shear-run state where one was expected", file));
        if (const std::string m = a.get_string(); m != model_name)
            throw InputError(fmt::format("checkpoint '{}': shear-run record: contact model '{}', expected '{}'", file, m,
                                         model_name));
        load_particles(a, m_p);
        const Vec3 L = a.get_vec3();
        const double rate = a.get_double(), strain = a.get_double(), offset = a.get_double();
        if (!L.allFinite() || L.minCoeff() <= 0 || !std::isfinite(rate) || !std::isfinite(strain) ||
            !(offset >= 0 && offset < L.x()))
            throw InputError(fmt::format("checkpoint '{}': shear-run record: box ({}, {}, {}), rate {}, strain {}, "
                                         "offset {} out of range",
                                         file, L.x(), L.y(), L.z(), rate, strain, offset));
        m_box = LeesEdwardsBox(L, rate);
        m_box.restore(strain, offset);
        m_ff.list().load(a, m_p.size());
        a.get(m_ff.history());
        const std::size_t pairs = m_ff.list().partner().size();
        if (Model::needs_history ? m_ff.history().size() != pairs : !m_ff.history().empty())
            throw InputError(fmt::format("checkpoint '{}': shear-run record: {} contact histories for {} listed pairs",
                                         file, m_ff.history().size(), pairs));
        a.get(m_dt);
        m_species = static_cast<int>(a.get_int());
        m_every = a.get_int();
        m_k = a.get_int();
        m_k_goal = a.get_int();
        m_steps_before = a.get_int();
        a.get(m_strain0);
        a.get(m_last_offset);
        if (!(std::isfinite(m_dt) && m_dt > 0) || m_every < 1 || m_k < 0 || m_k > m_k_goal || m_k % m_every != 0 ||
            m_k_goal % m_every != 0 || m_steps_before < 0 || m_species < 0)
            throw InputError(fmt::format("checkpoint '{}': shear-run record: dt {}, steps per sample {}, step {} of "
                                         "{}, {} steps before out of range",
                                         file, m_dt, m_every, m_k, m_k_goal, m_steps_before));
        m_images.load(a, m_p.size());
        load_shear_record(a, rec);
        if (rec.z.size() != m_p.size() || rec.tracer_set.size() != m_p.size() ||
            static_cast<long>(rec.t.size()) != m_k / m_every)
            throw InputError(fmt::format("checkpoint '{}': shear record: {} series and {} samples for N = {} at step {}",
                                         file, rec.z.size(), rec.t.size(), m_p.size(), m_k));
    }

private:
    static double seconds_since(std::chrono::steady_clock::time_point t0) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }

    static constexpr const char* model_name = Model::needs_history ? "frictional" : "damped";

    /// `samples` more samples due, m_every steps apart, continuing the step count k of the
    /// measurement (run_to_goal runs them).
    void plan(long samples) {
        m_k_goal = m_k + m_every * samples;
        // Every particle's z series grows by exactly `samples`: reserve that (doubling would leave up
        // to half of each series unused, ~0.4 KiB a particle at 80 samples, and holes in the heap).
        for (std::size_t id = 0; id < rec.z.size(); ++id)
            if (!m_cfg.z_tracers_only || rec.tracer_set[id] >= 0)
                rec.z[id].reserve(rec.z[id].size() + static_cast<std::size_t>(samples));
    }

    /// The measurement's steps up to m_k_goal; then the end state and the step count of the record.
    /// With a control, at each sample boundary: a checkpoint once its seconds passed, and on a stop
    /// request a return (false) with the samples left due.
    bool run_to_goal(const RunControl* control) {
        const auto wall0 = std::chrono::steady_clock::now();
        auto last_checkpoint = wall0;
        const ShearConfig& cfg = m_cfg;
        Particles& p = m_p;
        const long k_end = m_k_goal;
        for (long k = m_k + 1; k <= k_end; ++k) {
            const bool sample = (k % m_every) == 0;
            m_ft = sllod_step(p, m_box, m_ff, m_dt, sample);
            if (cfg.trajectory_every > 0) m_images.after_step(p, m_box, m_ff.list().builds());
            if (!sample) continue;
            record_sample(p, m_box, m_ft, k * m_dt, m_box.strain() - m_strain0, m_species, cfg.z_tracers_only, rec);
            if (cfg.quench_every > 0 && quench_due(cfg, rec.t.size() - 1, m_box.offset(), m_last_offset))
                quench_copy(cfg, p, m_box, rec);
            m_last_offset = m_box.offset();
            if (cfg.trajectory_every > 0 && (rec.t.size() - 1) % cfg.trajectory_every == 0)
                record_frame(p, m_box, m_images, k, rec);
            if (cfg.xyz_every > 0 && (rec.t.size() - 1) % cfg.xyz_every == 0) record_xyz_frame(p, m_box, k, rec);
            m_k = k;
            if (!control || k == k_end) continue;
            if (control->stop && control->stop->load(std::memory_order_relaxed)) {
                rec.wall_seconds += seconds_since(wall0);
                return false;
            }
            if (control->checkpoint && control->checkpoint_seconds > 0 &&
                seconds_since(last_checkpoint) >= control->checkpoint_seconds) {
                control->checkpoint();
                last_checkpoint = std::chrono::steady_clock::now();
            }
        }
        m_k = k_end;
        lab_state(p, m_box, rec.end_x, rec.end_v);
        rec.end_box = m_box.matrix();
        rec.steps = m_steps_before + m_k;
        rec.wall_seconds += seconds_since(wall0);
        return true;
    }

    const ShearConfig m_cfg;
    Particles m_p;
    LeesEdwardsBox m_box;
    ForceField<Model, LeesEdwardsBox> m_ff;
    ForceTotals m_ft;
    double m_dt = 0;
    int m_species = 0;
    long m_every = 1;       ///< steps per sample
    long m_k = 0;           ///< steps of the measurement so far
    long m_k_goal = 0;      ///< where the measurement in progress ends (m_k when none is)
    long m_steps_before = 0;  ///< of the pre-shear and the transient
    double m_strain0 = 0, m_last_offset = 0;
    LeesEdwardsImages m_images;  ///< only for the H5MD trajectory's image
};

/// The state of a run of `cfg` on `p` in `box`, typed by its contact model; nothing run yet.
std::unique_ptr<ShearRun::Impl> make_state(const ShearConfig& cfg, Particles p, const PeriodicBox& box) {
    cfg.material.validate();
    if (!(cfg.phi >= 0 && cfg.phi < 1))
        throw InputError(fmt::format("run_shear: phi must be 0 (none) or in (0, 1), got {}", cfg.phi));
    if (cfg.phi > 0 && !(cfg.equilibration_strain > 0))
        throw InputError("run_shear: a given phi needs a constant-volume transient (equilibration_strain > 0) "
                         "to ramp the volume in and relax before the measurement");
    const ReducedElastic el(cfg.material.poisson_ratio);
    ContactModelParams model;
    model.E_star = el.E_star;
    model.G_star = el.G_star;
    model.gamma = damping_from_restitution(cfg.restitution);
    model.mu = cfg.mu;
    if (cfg.frictional && !p.rotational()) p.enable_rotation();
    return with_contact_model(cfg.frictional ? "frictional" : "damped", model,
                              [&](const auto& m) -> std::unique_ptr<ShearRun::Impl> {
                                  using M = std::decay_t<decltype(m)>;
                                  return std::make_unique<ShearState<M>>(cfg, std::move(p), box, m);
                              });
}

std::unique_ptr<ShearRun::Impl> start_stages(const ShearConfig& cfg, Particles p, const PeriodicBox& box,
                                            Stages stages, const RunControl* control) {
    std::unique_ptr<ShearRun::Impl> s = make_state(cfg, std::move(p), box);
    s->begin(stages, control);
    return s;
}

}  // namespace

ShearRun::ShearRun(const ShearConfig& cfg, Particles p, const PeriodicBox& box)
    : m(start_stages(cfg, std::move(p), box, Stages::all, nullptr)) {}

ShearRun::ShearRun(const ShearConfig& cfg, Particles p, const PeriodicBox& box, const RunControl& control)
    : m(start_stages(cfg, std::move(p), box, Stages::all, &control)) {}

ShearRun::ShearRun(const ShearConfig& cfg, ArchiveReader& a) : m(make_state(cfg, Particles{}, PeriodicBox(1.0))) {
    m->load(a);
}

ShearRun::~ShearRun() = default;

void ShearRun::extend(long samples) {
    if (samples < 1) throw InputError(fmt::format("ShearRun::extend: samples must be >= 1, got {}", samples));
    m->extend(samples, nullptr);
}

bool ShearRun::extend(long samples, const RunControl& control) {
    if (samples < 1) throw InputError(fmt::format("ShearRun::extend: samples must be >= 1, got {}", samples));
    if (m->samples_due() > 0)
        throw std::logic_error("ShearRun::extend: a stopped measurement is unfinished (finish() first)");
    return m->extend(samples, &control);
}

long ShearRun::samples_due() const { return m->samples_due(); }

bool ShearRun::finish(const RunControl& control) { return m->finish(&control); }

void ShearRun::save(ArchiveWriter& a) const { m->save(a); }

const ShearRecord& ShearRun::record() const { return m->rec; }

ShearRecord ShearRun::take_record() { return std::move(m->rec); }

ShearRecord run_shear(const ShearConfig& cfg, Particles p, const PeriodicBox& box) {
    return ShearRun(cfg, std::move(p), box).take_record();
}

ShearRecord run_preshear(const ShearConfig& cfg, Particles p, const PeriodicBox& box, const RunControl* control) {
    return std::move(start_stages(cfg, std::move(p), box, Stages::preshear_only, control)->rec);
}

}  // namespace edwards
