// Test support for the enumeration: brute-force Hertz sums over every periodic image, quenched states.
#pragma once
#include <cmath>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"

namespace edwards::test {

/// E and F by direct summation over images n in [-3, 3]^3 of every pair (i < j, and i with its
/// own images once), independent of the neighbour list.
struct BruteForce {
    double E = 0;
    std::vector<Vec3> F;
};
inline BruteForce brute_force(const Particles& p, double L, const HertzNormal& law) {
    BruteForce b;
    b.F.assign(p.size(), Vec3::Zero());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i; j < p.size(); ++j)
            for (int nx = -3; nx <= 3; ++nx)
                for (int ny = -3; ny <= 3; ++ny)
                    for (int nz = -3; nz <= 3; ++nz) {
                        if (i == j && (nx == 0 && ny == 0 && nz == 0)) continue;
                        const Vec3 dr = p.x[i] - p.x[j] - L * Vec3(nx, ny, nz);
                        const double sigma = p.radius[i] + p.radius[j], r = dr.norm();
                        if (r >= sigma) continue;
                        const auto h = law.evaluate(sigma - r, p.radius[i] * p.radius[j] / sigma);
                        const double half = i == j ? 0.5 : 1.0;  // a self pair is met at n and -n
                        b.E += half * h.energy;
                        b.F[i] += half * h.force * dr / r;
                        b.F[j] -= half * h.force * dr / r;
                    }
    return b;
}

inline HertzNormal test_law() { return HertzNormal{1.0 / (1.0 - 0.2)}; }

/// A quenched state of n spheres at phi from stream k of `seed`.
inline Particles quenched(std::size_t n, double phi, std::uint64_t seed, std::uint64_t k, QuenchResult* res = nullptr,
                          QuenchParams prm = {}) {
    const double L = enumeration_box_length(n, 0.818, phi);
    Random rng(quench_seed(seed, k));
    Particles p = enumeration_start(n, 0.818, L, rng);
    const QuenchResult r = quench_to_balance(p, PeriodicBox(L), test_law(), prm);
    if (res) *res = r;
    return p;
}

}  // namespace edwards::test
