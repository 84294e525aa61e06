// Test support for evaluate_configuration: the glass material, boxes and spheres placed by hand, and a
// random dense bidisperse packing in a tilted box.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "edwards/core/Material.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards::test {

inline Material glass() {
    Material m;
    m.shear_modulus = 29e9;
    m.poisson_ratio = 0.2;
    return m;
}

inline Configuration make_box(double Lx, double Ly, double Lz, double xy = 0) {
    Configuration c;
    c.box = Vec3(Lx, Ly, Lz).asDiagonal();
    c.box(0, 1) = xy;
    return c;
}

inline void add(Configuration& c, const Vec3& x, double R, int type = 1) {
    c.positions.push_back(x);
    c.radii.push_back(R);
    c.types.push_back(type);
}

/// Bidisperse random packing, R_L = 1e-4 m, R_S = 0.818e-4 m, overlaps up to 25% of R_S
/// (random insertion with rejection), in a box of volume fraction phi (tilt xy).
inline Configuration random_packing(std::size_t n, double phi, double xy_over_Lx, std::uint64_t seed) {
    const double RL = 1e-4, RS = 0.818e-4;
    double vol = 0;
    for (std::size_t i = 0; i < n; ++i) vol += sphere_volume(i % 2 ? RS : RL);
    const double L = std::cbrt(vol / phi);
    Configuration c = make_box(L, 1.1 * L, L / 1.1, xy_over_Lx * L);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Mat3 B = c.box;
    for (std::size_t attempt = 0; c.positions.size() < n; ++attempt) {
        if (attempt > 1000000) throw std::runtime_error("random_packing: too dense");
        const double R = c.positions.size() % 2 ? RS : RL;
        const Vec3 x = B * Vec3(u(rng), u(rng), u(rng));
        bool ok = true;
        for (std::size_t j = 0; j < c.positions.size() && ok; ++j) {
            // minimum image in the tilted cell (fractional coordinates)
            Vec3 s = B.inverse() * (x - c.positions[j]);
            for (int k = 0; k < 3; ++k) s[k] -= std::round(s[k]);
            double best = 1e300;
            for (int a = -1; a <= 1; ++a)
                for (int b = -1; b <= 1; ++b) best = std::min(best, (B * (s + Vec3(a, b, 0))).norm());
            ok = R + c.radii[j] - best < 0.25 * RS;
        }
        if (ok) add(c, x, R, c.positions.size() % 2 ? 2 : 1);
    }
    return c;
}

}  // namespace edwards::test
