// BAOAB Langevin integrator (Leimkuhler-Matthews) at temperature T with friction gamma, for any force
// callback.
#pragma once
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/integrate/LangevinNoise.hpp"

namespace edwards {

/// Underdamped Langevin dynamics
///   dx = v dt,  m dv = f(x) dt - gamma m v dt + sqrt(2 gamma m T) dW
/// integrated by the BAOAB splitting (B: half kick by the force, A: half drift,
/// O: exact Ornstein-Uhlenbeck update of the velocities, A, B):
///   v += (dt/2) f / m;  x += (dt/2) v;
///   v  = e^{-gamma dt} v + sqrt((1 - e^{-2 gamma dt}) T / m) xi;
///   x += (dt/2) v;  f = f(x);  v += (dt/2) f / m.
/// It samples exp(-U/T) exp(-m v^2 / 2T) exactly as dt -> 0, with a configurational
/// error O(dt^2) of small constant (exact for harmonic U at any stable dt < 2/omega;
/// B. Leimkuhler and C. Matthews, Appl. Math. Res. Express 2013, 34; J. Chem. Phys.
/// 138, 174102 (2013)); one force evaluation per step. The kinetic temperature of
/// the full-step velocities carries an O((omega dt)^2) error (a harmonic mode of
/// frequency omega reads T (1 - (omega dt)^2 / 4)), so configurational observables
/// are the ones to trust at large steps.
///
/// Units: temperature T as an energy [G d^3] (k_B = 1), friction gamma [1/t0],
/// dt [t0], masses [rho d^3]. gamma = 0 is velocity Verlet (no noise); T = 0 is
/// damped dynamics. The thermostat acts on every particle (total momentum is not
/// conserved; all 3N velocity components are thermal).
class LangevinBAOAB {
public:
    /// `friction` gamma [1/t0] >= 0; `seed` of the noise.
    LangevinBAOAB(double friction, std::uint64_t seed) : m_gamma(friction), m_noise(seed) {
        if (!(friction >= 0) || !std::isfinite(friction))
            throw InputError(fmt::format("LangevinBAOAB: friction must be in [0, inf), got {}", friction));
    }

    double friction() const { return m_gamma; }
    void set_friction(double gamma) {
        if (!(gamma >= 0) || !std::isfinite(gamma))
            throw InputError(fmt::format("LangevinBAOAB: friction must be in [0, inf), got {}", gamma));
        m_gamma = gamma;
    }
    NormalGenerator& noise() { return m_noise; }
    /// The noise stream's state (checkpoints): the stream continues bitwise from it.
    const std::array<std::uint64_t, 4>& noise_state() const { return m_noise.state(); }
    void set_noise_state(const std::array<std::uint64_t, 4>& s) { m_noise.set_state(s); }

    /// One BAOAB step of length dt [t0] at temperature T [G d^3]. On entry p.f must
    /// hold the forces of the current positions; `force(p)` computes p.f for p.x (it
    /// may rebuild neighbour lists, i.e. wrap positions) and its result is returned.
    template <class Force>
    auto step(Particles& p, double dt, double temperature, Force&& force) -> decltype(force(p)) {
        const std::size_t n = p.size();
        const double h = 0.5 * dt;
        const double c1 = std::exp(-m_gamma * dt);
        const double c2 = std::sqrt(std::max(0.0, -std::expm1(-2.0 * m_gamma * dt)) * temperature);
        for (std::size_t i = 0; i < n; ++i) {
            const double inv_m = 1.0 / p.mass[i];
            p.v[i] += (h * inv_m) * p.f[i];
            p.x[i] += h * p.v[i];
        }
        if (c2 > 0) {
            for (std::size_t i = 0; i < n; ++i) {
                const double s = c2 / std::sqrt(p.mass[i]);
                Vec3 xi;
                m_noise.fill3(xi);
                p.v[i] = c1 * p.v[i] + s * xi;
            }
        } else if (c1 != 1.0) {
            for (std::size_t i = 0; i < n; ++i) p.v[i] *= c1;
        }
        for (std::size_t i = 0; i < n; ++i) p.x[i] += h * p.v[i];
        auto result = force(p);
        for (std::size_t i = 0; i < n; ++i) p.v[i] += (h / p.mass[i]) * p.f[i];
        return result;
    }

private:
    double m_gamma;
    NormalGenerator m_noise;
};

/// Kinetic temperature sum_i m_i |v_i|^2 / (3N) [G d^3] (all 3N components are thermostatted).
inline double kinetic_temperature(const Particles& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.v[i].squaredNorm();
    return p.size() ? s / (3.0 * p.size()) : 0.0;
}

/// Maxwell-Boltzmann velocities at temperature T [G d^3] from the generator.
inline void draw_velocities(Particles& p, double temperature, NormalGenerator& g) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 xi;
        g.fill3(xi);
        p.v[i] = std::sqrt(temperature / p.mass[i]) * xi;
    }
}

}  // namespace edwards
