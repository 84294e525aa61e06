// Test data for MBAR: 1D harmonic states with exact free energies (test_mbar.cpp, test_mbar_bootstrap.cpp).
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <vector>

#include "edwards/core/Random.hpp"

namespace edwards::test {

/// 1D harmonic states u_k(x) = beta_k (e0 + x^2 / 2) + shift_k: N_k exact Gaussian draws of
/// variance 1 / beta_k per state, stored state by state. f_k = beta_k e0 + shift_k + ln(beta_k)/2
/// up to a constant.
struct Harmonic {
    std::vector<double> beta;
    std::vector<std::size_t> n;
    double e0 = 0.0;
    std::vector<double> shift;
    std::vector<double> x;

    Harmonic(std::vector<double> beta_, std::vector<std::size_t> n_, std::uint64_t seed, double e0_ = 0.0)
        : beta(std::move(beta_)), n(std::move(n_)), e0(e0_), shift(beta.size(), 0.0) {
        edwards::Random rng(seed);
        for (std::size_t k = 0; k < beta.size(); ++k)
            for (std::size_t i = 0; i < n[k]; ++i) x.push_back(rng.normal() / std::sqrt(beta[k]));
    }
    double u(std::size_t k, double xi) const { return beta[k] * (e0 + 0.5 * xi * xi) + shift[k]; }
    Eigen::MatrixXd matrix() const {
        Eigen::MatrixXd m(beta.size(), x.size());
        for (std::size_t k = 0; k < beta.size(); ++k)
            for (std::size_t i = 0; i < x.size(); ++i) m(k, i) = u(k, x[i]);
        return m;
    }
    double exact_f(std::size_t k) const {
        const auto f = [&](std::size_t j) { return beta[j] * e0 + shift[j] + 0.5 * std::log(beta[j]); };
        return f(k) - f(0);
    }
    std::vector<double> target(double b) const {
        std::vector<double> t(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) t[i] = b * (e0 + 0.5 * x[i] * x[i]);
        return t;
    }
    std::vector<double> x2() const {
        std::vector<double> v(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) v[i] = x[i] * x[i];
        return v;
    }
};

}  // namespace edwards::test
