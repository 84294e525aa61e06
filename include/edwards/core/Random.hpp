// The engine's random number generator: reproducible across runs and platforms.
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace edwards {

/// 64-bit Mersenne Twister with portable uniform and normal draws (the
/// standard distributions are implementation-defined; these are not), so the
/// same seed gives the same numbers on any compiler.
class Random {
public:
    explicit Random(std::uint64_t seed) : m_engine(seed) {}
    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    /// Standard normal (Box-Muller, both values used).
    double normal() {
        if (m_has_spare) {
            m_has_spare = false;
            return m_spare;
        }
        double u1 = uniform();
        while (u1 <= 0.0) u1 = uniform();
        const double u2 = uniform();
        const double rad = std::sqrt(-2.0 * std::log(u1));
        m_spare = rad * std::sin(2.0 * std::numbers::pi * u2);
        m_has_spare = true;
        return rad * std::cos(2.0 * std::numbers::pi * u2);
    }
    std::uint64_t bits() { return m_engine(); }
    std::mt19937_64& engine() { return m_engine; }

private:
    std::mt19937_64 m_engine;
    bool m_has_spare = false;
    double m_spare = 0.0;
};

}  // namespace edwards
