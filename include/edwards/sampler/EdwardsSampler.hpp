// The flat sampler of jammed states: Langevin MD on U = (T_aux/T*) E + E_jammed along an annealing path.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/integrate/Langevin.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/sampler/JammedEnergy.hpp"
#include "edwards/sampler/SamplerTypes.hpp"
#include "edwards/sampler/Schedule.hpp"

namespace edwards {

/// Langevin (BAOAB) MD at temperature T_aux on U = w E + E_jammed, w = T_aux / T*,
/// whose canonical weight is exp(-U/T_aux) = exp(-E/T* - E_jammed/T_aux), the flat
/// sampler of jammed states (PHYSICS.md section 4). The force is
/// -grad U = w F + 2c H F (JammedEnergy). The set-points come from a Schedule; the
/// time step from the stiffness of U (SamplerParams::dt_safety), re-chosen along
/// the path. descend() is the limit T_aux = 0 (minimise E_jammed); hessian() counts
/// the negative eigenvalues of H at an end state (is it a packing or a saddle?).
///
/// The sampler owns its state (particles, box, velocities, noise), so a branch is a
/// copy of the trunk's sampler with a new noise seed (reseed()).
template <class Box>
class EdwardsSampler {
public:
    EdwardsSampler(Particles p, Box box, HertzNormal law, double c, double skin, SamplerParams prm,
                   std::uint64_t seed)
        : m_p(std::move(p)), m_box(box), m_energy(law, c, skin), m_prm(prm), m_thermo(prm.friction, seed) {
        if (!(prm.dt_safety > 0 && prm.dt_safety < 1))
            throw InputError(
                fmt::format("EdwardsSampler: dt_safety must be in (0, 1), got {}", prm.dt_safety));
        if (prm.sample_interval < 1 || prm.dt_interval < 1)
            throw InputError("EdwardsSampler: sample_interval and dt_interval must be >= 1");
        if (m_p.size() < 2) throw InputError("EdwardsSampler: needs at least 2 particles");
        if (!(prm.overlap_limit > 0))
            throw InputError(fmt::format("EdwardsSampler: overlap_limit must be > 0, got {}", prm.overlap_limit));
        m_energy.set_overlap_limit(prm.overlap_limit);
        m_energy.update(m_p, m_box);
        m_totals = m_energy.compute(m_p, m_w);
        m_prev_x = m_p.x;
        m_mode.assign(m_p.size(), Vec3::Zero());
    }

    const Particles& particles() const { return m_p; }
    Particles& particles() { return m_p; }
    const Box& box() const { return m_box; }
    JammedEnergy<Box>& energy() { return m_energy; }
    const SamplerParams& params() const { return m_prm; }
    /// Totals at the current state with the current weight w.
    const JammedTotals& totals() const { return m_totals; }
    double time_step() const { return m_dt; }
    double time() const { return m_time; }
    /// New noise stream (for a branch that starts from this state).
    void reseed(std::uint64_t seed) { m_thermo = LangevinBAOAB(m_prm.friction, seed); }
    /// Maxwell-Boltzmann velocities at temperature T [G d^3] from the noise stream.
    void thermalize(double T) { draw_velocities(m_p, T, m_thermo.noise()); }

    /// Run `path` from step 0 to its end; a sample every sample_interval steps is appended to `out`;
    /// `progress(step)` (if set) is called at every sample.
    void run(const Schedule& path, std::vector<SamplerSample>& out,
             const std::function<void(long)>& progress = nullptr) {
        start_path();
        advance(path, out, progress);
    }

    /// Put the cursor at the start of a path (step 0, dt re-estimated at the first step).
    void start_path() {
        m_cursor = SamplerCursor{};
        m_cursor.since_dt = m_prm.dt_interval;  // estimate at the first step
        m_prev_x = m_p.x;
    }
    const SamplerCursor& cursor() const { return m_cursor; }

    /// Continue `path` from the cursor to its end (samples appended to `out`, as run()). Returns
    /// true at the end of the path, false if `ctl.stop` ended it early (the cursor then tells where).
    bool advance(const Schedule& path, std::vector<SamplerSample>& out,
                 const std::function<void(long)>& progress = nullptr, const RunControl& ctl = {}) {
        using clock = std::chrono::steady_clock;
        const long total = path.total_steps();
        auto last_checkpoint = clock::now();
        SamplerCursor& c = m_cursor;
        while (c.step < total) {
            const long s = c.step;
            const TemperaturePoint pt = path.value(s);
            set_weight(pt.T_aux / pt.T_star);
            if (c.since_dt >= m_prm.dt_interval || m_w > 1.1 * c.w_dt) {
                choose_time_step();
                c.w_dt = m_w;
                c.since_dt = 0;
            }
            ++c.since_dt;
            baoab_step(m_dt, pt.T_aux);
            c.t_path += m_dt;
            m_time += m_dt;
            c.step = s + 1;
            if (c.step % m_prm.sample_interval == 0 || c.step == total) {
                out.push_back(sample(c.step, c.t_path, pt));
                if (progress) progress(c.step);
            }
            if (ctl.stop && ctl.stop->load(std::memory_order_relaxed)) return c.step == total;
            if (ctl.checkpoint && ctl.checkpoint_seconds > 0 && (c.step & 63) == 0 &&
                std::chrono::duration<double>(clock::now() - last_checkpoint).count() >=
                    ctl.checkpoint_seconds) {
                ctl.checkpoint();
                last_checkpoint = clock::now();
            }
        }
        return true;
    }

    /// `n` BAOAB steps at the fixed set-point `pt` with the fixed time step `dt` [t0]: no samples, no
    /// re-estimate of dt, no cursor (the move of a replica-exchange rung, whose dt belongs to the rung).
    void run_at(const TemperaturePoint& pt, double dt, long n) {
        set_weight(pt.T_aux / pt.T_star);
        m_dt = dt;
        for (long s = 0; s < n; ++s) {
            baoab_step(dt, pt.T_aux);
            m_time += dt;
        }
    }
    /// v -> f v for every particle (a replica moved to a rung at another T_aux: f = sqrt(T_new / T_old)).
    void scale_velocities(double f) {
        for (auto& v : m_p.v) v *= f;
    }

    /// Write the whole dynamical state (particles, neighbour list, noise stream, weight, dt, clock,
    /// cursor, previous-sample positions, power-iteration vector) for load().
    void save(ArchiveWriter& a) const {
        static_assert(!Box::sheared, "EdwardsSampler::save: sheared boxes are not checkpointed");
        a.put(std::string("EdwardsSampler"));
        save_particles(a, m_p);
        a.put(m_box.lengths());
        m_energy.list().save(a);
        a.put(m_thermo.friction());
        a.put(m_thermo.noise_state());
        a.put(m_w);
        a.put(m_dt);
        a.put(m_time);
        a.put(static_cast<std::int64_t>(m_cursor.step));
        a.put(m_cursor.t_path);
        a.put(static_cast<std::int64_t>(m_cursor.since_dt));
        a.put(m_cursor.w_dt);
        a.put(m_prev_x);
        a.put(m_mode);
    }

    /// Restore a state written by save() into a sampler built with the same law, c, skin and
    /// parameters; the forces are recomputed from the restored list (bitwise those of the run).
    void load(ArchiveReader& a) {
        if (a.get_string() != "EdwardsSampler")
            throw InputError(fmt::format("checkpoint '{}': no sampler state where one was expected",
                                         a.path().string()));
        load_particles(a, m_p);
        const Vec3 L = a.get_vec3();
        // A sane state only: between list builds a particle moves less than the skin, so a stored
        // coordinate lies within a box length of the box (4 L leaves room; never used otherwise).
        if (!L.allFinite() || L.minCoeff() <= 0)
            throw InputError(fmt::format("checkpoint '{}': box record: lengths ({}, {}, {}) must be positive",
                                         a.path().string(), L.x(), L.y(), L.z()));
        for (std::size_t i = 0; i < m_p.size(); ++i)
            if (!(m_p.x[i].array().abs() < 4 * L.array()).all())
                throw InputError(fmt::format("checkpoint '{}': particle record: position {} ({}, {}, {}) is outside "
                                             "the box of sides ({}, {}, {})",
                                             a.path().string(), i, m_p.x[i].x(), m_p.x[i].y(), m_p.x[i].z(), L.x(),
                                             L.y(), L.z()));
        m_box.set_lengths(L);
        m_energy.list().load(a, m_p.size());
        const double gamma = a.get_double();
        std::array<std::uint64_t, 4> st{};
        a.get(st);
        m_thermo = LangevinBAOAB(gamma, 0);
        m_thermo.set_noise_state(st);
        m_w = a.get_double();
        m_dt = a.get_double();
        m_time = a.get_double();
        m_cursor.step = a.get_int();
        m_cursor.t_path = a.get_double();
        m_cursor.since_dt = a.get_int();
        m_cursor.w_dt = a.get_double();
        a.get(m_prev_x);
        a.get(m_mode);
        if (!(std::isfinite(m_dt) && m_dt > 0 && std::isfinite(m_w) && m_w >= 0 && std::isfinite(gamma) && gamma >= 0))
            throw InputError(fmt::format("checkpoint '{}': sampler record: dt {}, weight {}, friction {} out of range",
                                         a.path().string(), m_dt, m_w, gamma));
        if (m_prev_x.size() != m_p.size() || m_mode.size() != m_p.size())
            throw InputError(fmt::format("checkpoint '{}': sampler arrays do not match N = {}",
                                         a.path().string(), m_p.size()));
        m_energy.update(m_p, m_box);
        m_totals = m_energy.compute(m_p, m_w);
    }

    /// The observables now, at set-point pt (displacements since the previous sample).
    SamplerSample sample(long step, double time, const TemperaturePoint& pt) {
        SamplerSample o;
        o.step = step;
        o.time = time;
        o.T_star = pt.T_star;
        o.T_aux = pt.T_aux;
        o.E = m_totals.energy;
        o.E_jammed = m_totals.jammed_energy;
        o.U = m_totals.potential;
        o.T_kin = kinetic_temperature(m_p);
        const std::size_t n = m_p.size();
        if (m_prm.configurational_temperature) {
            const JammedLaplacian lap = m_energy.laplacian(m_p);
            double g2 = 0;
            for (std::size_t a = 0; a < n; ++a) g2 += m_p.f[a].squaredNorm();
            o.grad2 = g2;
            o.laplacian = m_w * lap.energy + lap.jammed_energy;
            o.T_conf = o.laplacian != 0 ? g2 / o.laplacian : 0.0;
        }
        std::size_t moving = 0;
        const double th2 = m_prm.moving_threshold * m_prm.moving_threshold;
        for (std::size_t a = 0; a < n; ++a) {
            if (m_box.minimum_image(m_p.x[a] - m_prev_x[a]).squaredNorm() > th2) ++moving;
        }
        m_prev_x = m_p.x;
        o.moving_fraction = double(moving) / double(n);
        o.Z = 2.0 * double(m_totals.contacts) / double(n);
        const double fbar = m_totals.mean_contact_force();
        o.residual = fbar > 0 ? m_totals.max_force / fbar : m_totals.max_force;
        o.dt = m_dt;
        return o;
    }

    /// Set w = T_aux / T* and recompose the force of the current positions for it.
    void set_weight(double w) {
        if (w == m_w) return;
        m_w = w;
        const auto& F = m_energy.hertz_forces();
        const auto& HF = m_energy.hf();
        const double two_c = 2.0 * m_energy.c();
        for (std::size_t a = 0; a < m_p.size(); ++a) m_p.f[a] = w * F[a] + two_c * HF[a];
        m_totals.potential = w * m_totals.energy + m_totals.jammed_energy;
    }

    /// omega_max^2 = largest eigenvalue of M^{-1/2} (a H + b H^2) M^{-1/2} [1/t0^2], by power
    /// iteration (warm started from the previous dominant vector) with H products over the
    /// contacts of the last force pass. U has a = w, b = 2c.
    double omega_max_squared(double a, double b, int iterations);

    /// Re-choose dt from omega_max (SamplerParams::dt_safety); returns it [t0].
    double choose_time_step();

    /// T_aux -> 0 exactly: minimise E_jammed (FIRE on E_jammed, then Levenberg-Marquardt on F = 0);
    /// with DescentMethod::automatic, a state that stays above the round-off floor (a minimum of
    /// |F|^2 with F != 0, or a basin too flat to finish) is quenched in E and polished. Velocities
    /// are zero afterwards; the weight w becomes 0.
    DescentResult descend(const DescentParams& prm);

    /// Dense Hessian of E at the current state, rattlers (fewer than 4 contacts, iteratively)
    /// removed; eigenvalues with |lambda| <= zero_tol lambda_max count as zero modes.
    HessianReport hessian(double zero_tol = 1e-9);

private:
    /// One BAOAB step of U = w E + E_jammed at the current weight (the step of advance() and run_at()).
    void baoab_step(double dt, double T_aux) {
        const double w = m_w;
        m_totals = m_thermo.step_kicking(m_p, dt, T_aux, [&](Particles& q, const auto& kick) {
            m_energy.update(q, m_box);
            return m_energy.compute(q, w, kick);
        });
    }
    double residual_of(const JammedTotals& t) const {
        const double fbar = t.mean_contact_force();
        return fbar > 0 ? t.max_force / fbar : t.max_force;
    }
    void minimise_jammed(const DescentParams& prm, DescentResult& res);
    /// minimise_jammed's stages: FIRE on E_jammed to prm.fire_force_tol, then Levenberg-Marquardt on F.
    void fire_jammed(const DescentParams& prm, DescentResult& res);
    void newton_jammed(const DescentParams& prm, DescentResult& res);
    void quench_energy(const DescentParams& prm, DescentResult& res);

    Particles m_p;
    Box m_box;
    JammedEnergy<Box> m_energy;
    SamplerParams m_prm;
    LangevinBAOAB m_thermo;
    JammedTotals m_totals;
    double m_w = 0;
    double m_dt = 0;
    double m_time = 0;
    std::vector<Vec3> m_prev_x;
    std::vector<Vec3> m_mode;  ///< power-iteration vector (mass weighted)
    SamplerCursor m_cursor;
};

}  // namespace edwards
