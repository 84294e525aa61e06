// Test helpers for the analysis tests: synthetic tracer trajectories with known D and drift, temp dirs, CSV
// files.
#pragma once
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "edwards/analysis/Displacement.hpp"
#include "edwards/core/Random.hpp"
#include "support/TempDir.hpp"  // TempDir

namespace edwards::test {

/// Parameters of z(t + dt) = z(t) + v dt + sqrt(2 D dt) xi, optionally plus a "cage" (an
/// Ornstein-Uhlenbeck displacement of variance cage_variance relaxing in cage_time) and white
/// position noise (a tracking camera).
struct WalkParams {
    std::size_t n_tracers = 20;
    std::size_t n_samples = 2000;
    double dt = 1.0;
    double D = 0.5;
    double v = 0.05;  ///< drift velocity chi F
    double cage_variance = 0.0;
    double cage_time = 1.0;       ///< [time]
    double position_noise = 0.0;  ///< standard deviation
    double length_spread = 0.0;   ///< tracer i has n_samples * (1 - spread * u_i) samples, u_i uniform
};

inline TrajectorySet drift_diffusion(const WalkParams& p, std::uint64_t seed) {
    Random rng(seed);
    TrajectorySet set;
    set.dt = p.dt;
    const double a = std::exp(-p.dt / p.cage_time);
    const double cage_kick = std::sqrt(p.cage_variance * (1 - a * a));
    for (std::size_t i = 0; i < p.n_tracers; ++i) {
        const auto n = static_cast<std::size_t>(static_cast<double>(p.n_samples) *
                                                (1.0 - p.length_spread * rng.uniform()));
        std::vector<double> z(n);
        double x = 10.0 * rng.normal(), y = std::sqrt(p.cage_variance) * rng.normal();
        for (std::size_t k = 0; k < n; ++k) {
            z[k] = x + y + p.position_noise * rng.normal();
            x += p.v * p.dt + std::sqrt(2 * p.D * p.dt) * rng.normal();
            y = a * y + cage_kick * rng.normal();
        }
        set.z.push_back(std::move(z));
    }
    return set;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace edwards::test
