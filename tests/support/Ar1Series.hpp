// Stationary AR(1) series of unit variance, and the exact variance of their mean: known-answer input
// for the error estimators (blocking, replica errors, MBAR's block bootstrap).
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edwards/core/Random.hpp"

namespace edwards::test {

/// n samples of the stationary unit-variance AR(1) x_{k+1} = a x_k + sqrt(1 - a^2) e_k (|a| < 1),
/// started from its stationary law, plus a constant `offset`; draws from `rng`.
inline std::vector<double> ar1(std::size_t n, double a, Random& rng, double offset = 0.0) {
    std::vector<double> x(n);
    double v = rng.normal();
    const double s = std::sqrt(1 - a * a);
    for (auto& xi : x) {
        xi = offset + v;
        v = a * v + s * rng.normal();
    }
    return x;
}

/// The same series from a generator of its own, seeded with `seed`.
inline std::vector<double> ar1(std::size_t n, double a, std::uint64_t seed, double offset = 0.0) {
    Random rng(seed);
    return ar1(n, a, rng, offset);
}

/// Exact variance of the mean of n samples of unit-variance stationary AR(1).
inline double ar1_var_mean(std::size_t n, double a) {
    const double N = static_cast<double>(n);
    return ((1 + a) / (1 - a) - 2 * a * (1 - std::pow(a, N)) / (N * (1 - a) * (1 - a))) / N;
}

}  // namespace edwards::test
