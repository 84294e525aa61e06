// BAOAB Langevin integrator (Leimkuhler-Matthews) at temperature T with friction gamma, for any force
// callback.
#pragma once
#include <fmt/format.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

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
        return step_kicking(p, dt, temperature, [&](Particles& q, const auto& kick) {
            auto result = force(q);
            for (std::size_t i = 0; i < q.size(); ++i) kick(i);
            return result;
        });
    }

    /// step() with the last half kick left to the force pass: `force(p, kick)` computes p.f for p.x
    /// and calls kick(i) once for every particle i as soon as p.f[i] is final (kick(i) is
    /// v_i += (dt/2) f_i / m_i, the expression of step(), so the same bits), which saves a pass
    /// over v and f when the force's last pass runs over the particles anyway.
    template <class Force>
    auto step_kicking(Particles& p, double dt, double temperature, Force&& force) {
        const std::size_t n = p.size();
        const double h = 0.5 * dt;
        const double c1 = std::exp(-m_gamma * dt);
        const double c2 = std::sqrt(std::max(0.0, -std::expm1(-2.0 * m_gamma * dt)) * temperature);
        const PerParticle& k = coefficients(p, h, c2);
        // B, A, O, A in one pass over the particles (each particle's operations in the order of the
        // splitting, so the same bits as one pass per stage, with x, v and f loaded once). The O
        // stage without noise (T = 0 or gamma = 0) is the friction alone, skipped at c1 = 1.
        const auto baoa = [&](auto with_noise) {
            for (std::size_t i = 0; i < n; ++i) {
                Vec3 v = p.v[i] + k.kick_first[i] * p.f[i];
                Vec3 x = p.x[i] + h * v;
                if constexpr (decltype(with_noise)::value) {
                    const Vec3 xi(m_xi[3 * i], m_xi[3 * i + 1], m_xi[3 * i + 2]);
                    v = c1 * v + k.noise[i] * xi;
                } else if (c1 != 1.0) {
                    v *= c1;
                }
                p.x[i] = x + h * v;
                p.v[i] = v;
            }
        };
        if (c2 > 0) {
            m_xi.resize(3 * n);
            m_noise.fill(m_xi.data(), 3 * n);  // the draws of fill3 per particle, in the same order
            baoa(std::true_type{});
        } else {
            baoa(std::false_type{});
        }
        const double* kick_last = k.kick_last.data();
        return force(p, [&p, kick_last](std::size_t i) { p.v[i] += kick_last[i] * p.f[i]; });
    }

private:
    /// The per-particle factors of a step, each with the expression the step used to evaluate per
    /// particle (so the same bits): h (1/m), h / m, c2 / sqrt(m). Kept while the masses (bitwise), h
    /// and c2 are those of the last step: a division and a square root per particle and step saved.
    struct PerParticle {
        std::vector<double> mass, kick_first, kick_last, noise;
        double h = 0, c2 = 0;
        bool kick_valid = false, noise_valid = false;
    };
    static bool same_bits(double a, double b) {
        return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
    }
    const PerParticle& coefficients(const Particles& p, double h, double c2) {
        PerParticle& k = m_coef;
        const std::size_t n = p.size();
        if (k.mass.size() != n || (n > 0 && std::memcmp(k.mass.data(), p.mass.data(), n * sizeof(double)) != 0)) {
            k.mass.assign(p.mass.begin(), p.mass.begin() + static_cast<std::ptrdiff_t>(n));
            k.kick_valid = k.noise_valid = false;
        }
        if (!k.kick_valid || !same_bits(k.h, h)) {
            k.kick_first.resize(n);
            k.kick_last.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                const double inv_m = 1.0 / k.mass[i];
                k.kick_first[i] = h * inv_m;
                k.kick_last[i] = h / k.mass[i];
            }
            k.h = h;
            k.kick_valid = true;
        }
        if (c2 > 0 && (!k.noise_valid || !same_bits(k.c2, c2))) {
            k.noise.resize(n);
            for (std::size_t i = 0; i < n; ++i) k.noise[i] = c2 / std::sqrt(k.mass[i]);
            k.c2 = c2;
            k.noise_valid = true;
        }
        return k;
    }

    double m_gamma;
    NormalGenerator m_noise;
    PerParticle m_coef;
    std::vector<double> m_xi;  ///< the step's 3N normal draws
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
