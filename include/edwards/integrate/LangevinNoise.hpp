// Standard normal numbers for the Langevin thermostat: a ziggurat over a portable xoshiro256++ generator.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Exact standard normal draws by the ziggurat method (128 layers; Marsaglia and
/// Tsang, J. Stat. Softw. 5(8) (2000), in the ZIGNOR form of Doornik (2005), which
/// takes the layer index and the uniform from disjoint bits of one 64-bit word).
///
/// Why not Random::normal(): Box-Muller costs a log, a sqrt, a sin and a cos per
/// pair, and a BAOAB step needs 3N normals per force evaluation; at N = 200 that
/// was comparable to the whole Hertz force pass. The ziggurat returns 98.8% of
/// its draws after one table look-up and one multiply. Why not std::mt19937_64
/// underneath: on this machine one of its words cost 7 times a xoshiro256++ word
/// (D. Blackman and S. Vigna, ACM TOMS 47, 36 (2021)), which passes the same
/// statistical batteries. The stream is a fixed function of the seed (integer
/// arithmetic only); the tables are computed once with std::exp/std::log, so two
/// platforms agree to the last bit when their libm does (glibc on any compiler does).
class NormalGenerator {
public:
    /// The 256-bit state is filled from `seed` by splitmix64 (as the xoshiro authors advise).
    explicit NormalGenerator(std::uint64_t seed) {
        std::uint64_t z = seed;
        for (auto& w : m_s) w = splitmix64(z);
        init_tables();
    }

    double operator()() {
        for (;;) {
            const std::uint64_t b = bits();
            const int i = static_cast<int>(b & 0x7Fu);
            const double u = 2.0 * (static_cast<double>(b >> 11) * 0x1.0p-53) - 1.0;  // [-1, 1)
            if (std::abs(u) < m_ratio[i]) return u * m_x[i];
            if (i == 0) return tail(u < 0);
            const double x = u * m_x[i];
            const double f0 = std::exp(-0.5 * (m_x[i] * m_x[i] - x * x));
            const double f1 = std::exp(-0.5 * (m_x[i + 1] * m_x[i + 1] - x * x));
            if (f1 + uniform() * (f0 - f1) < 1.0) return x;
        }
    }
    void fill3(Vec3& v) {
        v.x() = (*this)();
        v.y() = (*this)();
        v.z() = (*this)();
    }
    /// out[0..count) = `count` successive draws of operator() (the same stream, bit for bit), with the
    /// generator state in locals for the fast path (operator() keeps it in the members, a store and a
    /// reload per word); a draw that misses the fast path hands the state back and finishes as operator().
    void fill(double* out, std::size_t count) {
        std::uint64_t s0 = m_s[0], s1 = m_s[1], s2 = m_s[2], s3 = m_s[3];
        for (std::size_t k = 0; k < count; ++k) {
            const std::uint64_t b = rotl(s0 + s3, 23) + s0;  // bits(), on the locals
            const std::uint64_t t = s1 << 17;
            s2 ^= s0;
            s3 ^= s1;
            s1 ^= s2;
            s0 ^= s3;
            s2 ^= t;
            s3 = rotl(s3, 45);
            const int i = static_cast<int>(b & 0x7Fu);
            const double u = 2.0 * (static_cast<double>(b >> 11) * 0x1.0p-53) - 1.0;  // [-1, 1)
            if (std::abs(u) < m_ratio[i]) {
                out[k] = u * m_x[i];
                continue;
            }
            m_s = {s0, s1, s2, s3};
            out[k] = rejected(u, i);
            s0 = m_s[0];
            s1 = m_s[1];
            s2 = m_s[2];
            s3 = m_s[3];
        }
        m_s = {s0, s1, s2, s3};
    }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(bits() >> 11) * 0x1.0p-53; }
    /// One 64-bit word of xoshiro256++.
    std::uint64_t bits() {
        const std::uint64_t r = rotl(m_s[0] + m_s[3], 23) + m_s[0];
        const std::uint64_t t = m_s[1] << 17;
        m_s[2] ^= m_s[0];
        m_s[3] ^= m_s[1];
        m_s[1] ^= m_s[2];
        m_s[0] ^= m_s[3];
        m_s[2] ^= t;
        m_s[3] = rotl(m_s[3], 45);
        return r;
    }
    /// The generator state (for checkpoints): the stream continues bitwise from it.
    const std::array<std::uint64_t, 4>& state() const { return m_s; }
    void set_state(const std::array<std::uint64_t, 4>& s) { m_s = s; }

private:
    static constexpr int layers = 128;
    static constexpr double R = 3.442619855899;       // start of the tail
    static constexpr double V = 9.91256303526217e-3;  // area of each layer

    /// The rest of operator() after a word (layer i, uniform u) that missed the fast path.
    [[gnu::noinline]] double rejected(double u, int i) {
        if (i == 0) return tail(u < 0);
        const double x = u * m_x[i];
        const double f0 = std::exp(-0.5 * (m_x[i] * m_x[i] - x * x));
        const double f1 = std::exp(-0.5 * (m_x[i + 1] * m_x[i + 1] - x * x));
        if (f1 + uniform() * (f0 - f1) < 1.0) return x;
        return (*this)();  // rejected: operator()'s loop starts a fresh draw
    }
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    static std::uint64_t splitmix64(std::uint64_t& z) {
        std::uint64_t r = (z += 0x9E3779B97F4A7C15ull);
        r = (r ^ (r >> 30)) * 0xBF58476D1CE4E5B9ull;
        r = (r ^ (r >> 27)) * 0x94D049BB133111EBull;
        return r ^ (r >> 31);
    }
    void init_tables() {
        double f = std::exp(-0.5 * R * R);
        m_x[0] = V / f;
        m_x[1] = R;
        m_x[layers] = 0.0;
        for (int i = 2; i < layers; ++i) {
            m_x[i] = std::sqrt(-2.0 * std::log(V / m_x[i - 1] + f));
            f = std::exp(-0.5 * m_x[i] * m_x[i]);
        }
        for (int i = 0; i < layers; ++i) m_ratio[i] = m_x[i + 1] / m_x[i];
    }
    double tail(bool negative) {
        double x, y;
        do {
            double u1 = uniform();
            while (u1 <= 0.0) u1 = uniform();
            double u2 = uniform();
            while (u2 <= 0.0) u2 = uniform();
            x = std::log(u1) / R;
            y = std::log(u2);
        } while (-2.0 * y < x * x);
        return negative ? x - R : R - x;
    }

    std::array<std::uint64_t, 4> m_s{};
    std::array<double, layers + 1> m_x{};
    std::array<double, layers> m_ratio{};
};

}  // namespace edwards
