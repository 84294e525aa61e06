// MBAR reweighting of the solved samples to a target measure: weights, expectations, the overlap matrix.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/analysis/Mbar.hpp"

namespace edwards {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

}  // namespace

double MbarReweighting::expectation(std::span<const double> observable) const {
    if (observable.size() != weights.size())
        throw InputError(
            fmt::format("MbarReweighting::expectation: the observable has {} values, expected {} "
                        "(one per sample)",
                        observable.size(), weights.size()));
    double sum = 0.0;
    for (std::size_t n = 0; n < weights.size(); ++n)
        if (weights[n] != 0.0) sum += weights[n] * observable[n];
    return sum;
}

Eigen::MatrixXd Mbar::overlap_matrix() const {
    const auto K = static_cast<Eigen::Index>(n_states());
    Eigen::MatrixXd overlap = Eigen::MatrixXd::Zero(K, K);
    Eigen::VectorXd w(K), count(K);
    for (Eigen::Index k = 0; k < K; ++k) count[k] = m_state_count[static_cast<std::size_t>(k)];
    for (std::size_t n = 0; n < n_samples(); ++n) {
        if (m_count[n] == 0) continue;
        for (Eigen::Index k = 0; k < K; ++k)
            w[k] = std::exp(m_f[static_cast<std::size_t>(k)] - (*m_u)(k, static_cast<Eigen::Index>(n)) -
                            m_log_denominator[n]);
        overlap.noalias() += static_cast<double>(m_count[n]) * w * w.cwiseProduct(count).transpose();
    }
    return overlap;
}

MbarReweighting Mbar::reweight(std::span<const double> u_target, std::span<const double> log_g) const {
    const std::size_t N = n_samples();
    if (u_target.size() != N)
        throw InputError(fmt::format("Mbar::reweight: u_target has {} values, expected {} (one per sample)",
                                     u_target.size(), N));
    if (!log_g.empty() && log_g.size() != N)
        throw InputError(fmt::format(
            "Mbar::reweight: log_g has {} values, expected {} (one per sample) or none", log_g.size(), N));
    MbarReweighting r;
    r.log_weights.assign(N, -inf);
    r.weights.assign(N, 0.0);
    double largest = -inf;
    for (std::size_t n = 0; n < N; ++n) {
        const double g = log_g.empty() ? 0.0 : log_g[n];
        if (std::isnan(u_target[n]) || u_target[n] == -inf)
            throw InputError(
                fmt::format("Mbar::reweight: u_target[{}] = {}; must be finite or +inf", n, u_target[n]));
        if (std::isnan(g) || g == inf)
            throw InputError(fmt::format("Mbar::reweight: log_g[{}] = {}; must be finite or -inf", n, g));
        if (m_count[n] == 0 || u_target[n] == inf || g == -inf) continue;
        const double log_c = m_count[n] == 1 ? 0.0 : std::log(static_cast<double>(m_count[n]));
        r.log_weights[n] = log_c - u_target[n] + g - m_log_denominator[n];
        largest = std::max(largest, r.log_weights[n]);
    }
    if (largest == -inf) throw InputError("Mbar::reweight: every sample has weight zero in the target");
    double sum = 0.0;
    for (std::size_t n = 0; n < N; ++n)
        if (r.log_weights[n] != -inf) sum += r.weights[n] = std::exp(r.log_weights[n] - largest);
    const double log_z = largest + std::log(sum);
    r.free_energy = -log_z;
    double sum_w2 = 0.0;
    for (std::size_t n = 0; n < N; ++n) {
        if (r.log_weights[n] == -inf) continue;
        r.log_weights[n] -= log_z;
        r.weights[n] /= sum;
        sum_w2 += r.weights[n] * r.weights[n] / static_cast<double>(m_count[n]);
    }
    r.effective_samples = 1.0 / sum_w2;
    return r;
}

MbarReweighting Mbar::reweight_state(std::size_t k, std::span<const double> log_g) const {
    if (k >= n_states())
        throw InputError(fmt::format("Mbar::reweight_state: state {} out of range (K = {})", k, n_states()));
    std::vector<double> row(n_samples());
    for (std::size_t n = 0; n < row.size(); ++n)
        row[n] = (*m_u)(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n));
    return reweight(row, log_g);
}

double Mbar::expectation(std::span<const double> u_target, std::span<const double> observable,
                         std::span<const double> log_g) const {
    // reweight(...).expectation(observable) without its two vectors of N (a bootstrap calls this
    // once per target and replicate): one pass, the sums rescaled whenever the largest log-weight grows.
    const std::size_t N = n_samples();
    if (u_target.size() != N || (!log_g.empty() && log_g.size() != N) || observable.size() != N)
        throw InputError(
            fmt::format("Mbar::expectation: u_target, observable and log_g have {}, {} and {} values, "
                        "expected {} each (one per sample; log_g may be empty)",
                        u_target.size(), observable.size(), log_g.size(), N));
    const auto log_weight = [&](std::size_t n) {
        const double g = log_g.empty() ? 0.0 : log_g[n];
        if (std::isnan(u_target[n]) || u_target[n] == -inf || std::isnan(g) || g == inf)
            throw InputError(
                fmt::format("Mbar::expectation: u_target[{}] = {} (must be finite or +inf), log_g[{}] "
                            "= {} (must be finite or -inf)",
                            n, u_target[n], n, g));
        if (m_count[n] == 0 || u_target[n] == inf || g == -inf) return -inf;
        const double log_c = m_count[n] == 1 ? 0.0 : std::log(static_cast<double>(m_count[n]));
        return log_c - u_target[n] + g - m_log_denominator[n];
    };
    double largest = -inf, sum_w = 0.0, sum_wa = 0.0;  // sums of w exp(-largest), rescaled as it grows
    for (std::size_t n = 0; n < N; ++n) {
        const double lw = log_weight(n);
        if (lw == -inf) continue;
        if (lw > largest) {
            const double scale = largest == -inf ? 0.0 : std::exp(largest - lw);
            sum_w *= scale;
            sum_wa *= scale;
            largest = lw;
        }
        const double w = lw - largest < -745.2 ? 0.0 : std::exp(lw - largest);
        if (w == 0.0) continue;
        sum_w += w;
        sum_wa += w * observable[n];
    }
    if (largest == -inf) throw InputError("Mbar::expectation: every sample has weight zero in the target");
    return sum_wa / sum_w;
}

}  // namespace edwards
