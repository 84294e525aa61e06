// MBAR free energies (self-consistent warm-up, Newton with an exact line search); the reweighting of
// the solved samples is in MbarReweight.cpp.
#include "edwards/analysis/Mbar.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace edwards {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// Running log-sum-exp: add(v) accumulates exp(v) with the largest v factored out.
class LogSumExp {
public:
    void add(double v) {
        if (v == -inf) return;
        if (m_max == -inf) {
            m_max = v;
            m_sum = 1.0;
        } else if (v > m_max) {
            m_sum = m_sum * std::exp(m_max - v) + 1.0;
            m_max = v;
        } else {
            m_sum += std::exp(v - m_max);
        }
    }
    double value() const { return m_max == -inf ? -inf : m_sum == 1.0 ? m_max : m_max + std::log(m_sum); }

private:
    double m_max = -inf;
    double m_sum = 0.0;
};

/// Samples per chunk of the vectorised passes (an S x 256 block of doubles stays in cache).
constexpr Eigen::Index chunk_size = 256;

/// The sampled states of a (possibly resampled) data set. Passes run over every sample in chunks
/// and give those of multiplicity 0 (a third of a bootstrap replicate) weight 0: cheaper than a
/// compacted copy, whose memory every replicate would fault in again.
struct Problem {
    const Eigen::MatrixXd& u;
    const std::vector<std::size_t>& multiplicity;  ///< c_n of every sample
    std::vector<Eigen::Index> rows;                ///< the sampled states (weighted count > 0), ascending
    Eigen::VectorXd count;                         ///< weighted count N_s of each sampled state
    Eigen::VectorXd log_count;                     ///< ln N_s
    Eigen::Index size() const { return u.cols(); }
    double c(Eigen::Index n) const { return static_cast<double>(multiplicity[static_cast<std::size_t>(n)]); }
};

/// For samples [n0, n0 + B): ld_n = ln sum_s exp(a_s - u(k_s, n)) and the posteriors
/// P(s, j) = exp(a_s - u(k_s, n0 + j) - ld_{n0+j}) (columns sum to 1; a sample impossible in every
/// sampled state gets ld = -inf and P = 0). a = ln N + f over the sampled states.
void posteriors(const Problem& p, const Eigen::VectorXd& a, Eigen::Index n0, Eigen::Index B,
                Eigen::ArrayXXd& P, Eigen::Ref<Eigen::ArrayXd> ld) {
    if (a.size() == 1) {  // one sampled state: ld = a - u, P = 1, no exponential
        for (Eigen::Index j = 0; j < B; ++j) {
            ld[j] = a[0] - p.u(p.rows[0], n0 + j);
            P(0, j) = ld[j] == -inf ? 0.0 : 1.0;
        }
        return;
    }
    P.leftCols(B) = (-p.u(p.rows, Eigen::seqN(n0, B)).array()).colwise() + a.array();
    Eigen::Array<double, 1, Eigen::Dynamic> largest = P.leftCols(B).colwise().maxCoeff();
    const Eigen::Array<bool, 1, Eigen::Dynamic> impossible = largest == -inf;
    largest = impossible.select(0.0, largest);
    // std::exp, not Eigen's packet exp: glibc's (FMA) is faster than Eigen's SSE2 one (3.2 against
    // 4.7 ns per value measured here) and every pass is bound by these exponentials; arguments
    // below -745 (most of them between distant states) are 0 without glibc's slow underflow path.
    P.leftCols(B) = (P.leftCols(B).rowwise() - largest).unaryExpr([](double v) {
        return v < -745.2 ? 0.0 : std::exp(v);
    });
    const Eigen::Array<double, 1, Eigen::Dynamic> sum = P.leftCols(B).colwise().sum();
    for (Eigen::Index j = 0; j < B; ++j) {
        if (impossible[j]) {
            ld[j] = -inf;
            P.col(j).setZero();
        } else {
            ld[j] = sum[j] == 1.0 ? largest[j] : largest[j] + std::log(sum[j]);
            P.col(j) /= sum[j];
        }
    }
}

/// One pass over the samples at a = ln N + f: ld_n of every sample, the gradient of F and (if
/// hessian) its Hessian. gradient + N = sum_n c_n P_sn is what the self-consistent step uses.
void evaluate(const Problem& p, const Eigen::VectorXd& a, std::vector<double>& ld, Eigen::VectorXd& gradient,
              Eigen::MatrixXd* hessian) {
    const Eigen::Index S = a.size();
    Eigen::ArrayXXd P(S, chunk_size);
    Eigen::VectorXd c(chunk_size);
    Eigen::Map<Eigen::ArrayXd> ld_all(ld.data(), p.size());
    gradient = -p.count;
    if (hessian) hessian->setZero(S, S);
    for (Eigen::Index n0 = 0; n0 < p.size(); n0 += chunk_size) {
        const Eigen::Index B = std::min(chunk_size, p.size() - n0);
        posteriors(p, a, n0, B, P, ld_all.segment(n0, B));
        for (Eigen::Index j = 0; j < B; ++j) c[j] = p.c(n0 + j);
        gradient.noalias() += P.leftCols(B).matrix() * c.head(B);
        if (hessian) {
            P.leftCols(B).rowwise() *= c.head(B).cwiseSqrt().transpose().array();
            hessian->selfadjointView<Eigen::Lower>().rankUpdate(P.leftCols(B).matrix(), -1.0);
        }
    }
    if (hessian) {
        // diag(sum_n c_n P_sn) = gradient + N.
        hessian->diagonal() += gradient + p.count;
        for (Eigen::Index j = 1; j < S; ++j)
            for (Eigen::Index i = 0; i < j; ++i) (*hessian)(i, j) = (*hessian)(j, i);
    }
}

/// F(f + d) - F(f), with ld the denominators at a = ln N + f (see the header: exact to round-off
/// for small steps, direct difference for large ones).
double objective_change(const Problem& p, const Eigen::VectorXd& a, const std::vector<double>& ld,
                        const Eigen::VectorXd& d) {
    const bool small = d.cwiseAbs().maxCoeff() <= 1.0;
    const Eigen::Index S = d.size();
    const Eigen::RowVectorXd em1 = d.array().expm1().matrix().transpose();
    const Eigen::VectorXd a_new = a + d;
    Eigen::ArrayXXd P(S, chunk_size);
    Eigen::ArrayXd ld_new(chunk_size);
    double change = -p.count.dot(d);
    for (Eigen::Index n0 = 0; n0 < p.size(); n0 += chunk_size) {
        const Eigen::Index B = std::min(chunk_size, p.size() - n0);
        if (small) {
            // ld_new - ld = ln sum_s P_s exp(d_s) = log1p(sum_s P_s expm1(d_s)).
            posteriors(p, a, n0, B, P, ld_new.head(B));
            const Eigen::RowVectorXd x = em1 * P.leftCols(B).matrix();
            for (Eigen::Index j = 0; j < B; ++j)
                if (p.c(n0 + j) > 0.0) change += p.c(n0 + j) * std::log1p(x[j]);
        } else {
            posteriors(p, a_new, n0, B, P, ld_new.head(B));
            for (Eigen::Index j = 0; j < B; ++j)
                if (p.c(n0 + j) > 0.0)
                    change += p.c(n0 + j) * (ld_new[j] - ld[static_cast<std::size_t>(n0 + j)]);
        }
    }
    return change;
}

/// The self-consistent map f_k = -ln sum_n c_n exp(-u_k(x_n) - ld_n) for any state k, in log space.
double self_consistent(const Problem& p, const std::vector<double>& ld, std::size_t k) {
    LogSumExp lse;
    const auto row = static_cast<Eigen::Index>(k);
    for (Eigen::Index n = 0; n < p.size(); ++n) {
        const std::size_t c = p.multiplicity[static_cast<std::size_t>(n)];
        if (c == 0) continue;
        lse.add((c == 1 ? 0.0 : std::log(static_cast<double>(c))) - p.u(row, n) -
                ld[static_cast<std::size_t>(n)]);
    }
    return -lse.value();
}


/// The weighted count N_k of every state: the multiplicities of its samples summed.
std::vector<double> state_counts(const std::vector<std::size_t>& multiplicity, const std::vector<std::size_t>& first) {
    const std::size_t K = first.size() - 1;
    std::vector<double> state_count(K, 0.0);
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t n = first[k]; n < first[k + 1]; ++n) state_count[k] += static_cast<double>(multiplicity[n]);
    return state_count;
}

/// The sampled states (N_k > 0) into p.rows, p.count and p.log_count; InputError if there is none.
void sample_states(Problem& p, const std::vector<double>& state_count) {
    for (std::size_t k = 0; k < state_count.size(); ++k)
        if (state_count[k] > 0.0) p.rows.push_back(static_cast<Eigen::Index>(k));
    if (p.rows.empty()) throw InputError("Mbar: no state has samples (every N_k is 0)");
    const auto S = static_cast<Eigen::Index>(p.rows.size());
    p.count.resize(S);
    for (Eigen::Index s = 0; s < S; ++s) p.count[s] = state_count[static_cast<std::size_t>(p.rows[s])];
    p.log_count = p.count.array().log();
}

/// The start of the sampled states' f: warm (`initial`, one per state) or, if empty, the mean own
/// reduced potential of each state; the first sampled state is the gauge (f = 0 while solving).
Eigen::VectorXd starting_free_energies(const Problem& p, const std::vector<std::size_t>& first,
                                       const std::vector<double>& state_count, const std::vector<double>& initial) {
    const auto S = static_cast<Eigen::Index>(p.rows.size());
    Eigen::VectorXd f(S);
    for (Eigen::Index s = 0; s < S; ++s) {
        const auto k = static_cast<std::size_t>(p.rows[s]);
        if (!initial.empty()) {
            f[s] = initial[k];
        } else {
            double sum = 0.0;
            for (std::size_t n = first[k]; n < first[k + 1]; ++n)
                sum += p.c(static_cast<Eigen::Index>(n)) * p.u(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n));
            f[s] = sum / state_count[k];
        }
    }
    if (!f.allFinite()) throw InputError("Mbar: initial_free_energies must be finite for the sampled states");
    f.array() -= f[0];
    return f;
}

/// Newton's step from a = f + ln N (gradient and Hessian of this pass), with f of the first sampled
/// state held (its row and column dropped) and a backtracking (Armijo) line search on F; empty if the
/// Hessian is not positive definite or no decrease is found down to a step of 1e-3 tolerance.
Eigen::VectorXd newton_step(const Problem& p, const Eigen::VectorXd& a, const std::vector<double>& ld,
                            const Eigen::VectorXd& gradient, const Eigen::MatrixXd& hessian, double tolerance) {
    const Eigen::Index S = a.size();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(hessian.bottomRightCorner(S - 1, S - 1));
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return {};
    Eigen::VectorXd d = Eigen::VectorXd::Zero(S);
    d.tail(S - 1) = -ldlt.solve(gradient.tail(S - 1));
    const double slope = gradient.dot(d);
    if (d.allFinite() && slope < 0.0) {
        // A full step below 1e-4 is taken unchecked: there the quadratic model is exact to ~1e-12 of
        // the step (F is smooth), and the check costs a pass.
        const double full = d.cwiseAbs().maxCoeff();
        for (double t = 1.0; t * full >= 1e-3 * tolerance; t *= 0.5)
            if ((t == 1.0 && full < 1e-4) || objective_change(p, a, ld, t * d) <= 1e-4 * t * slope) return t * d;
    } else if (d.allFinite() && d.cwiseAbs().maxCoeff() < tolerance) {
        return d;  // at the minimum to round-off: the gradient is noise
    }
    return {};
}

/// The self-consistent step: exp(-f_s^new) = sum_n c_n exp(-u_s - ld_n) = exp(-f_s) sum_n c_n P_sn / N_s,
/// from the column sums of this pass (gradient + N); in log space where they underflow. Gauge kept.
Eigen::VectorXd self_consistent_step(const Problem& p, const Eigen::VectorXd& f, const std::vector<double>& ld,
                                     const Eigen::VectorXd& gradient) {
    Eigen::VectorXd step = -((gradient + p.count).array() / p.count.array()).log().matrix();
    if (!step.allFinite())
        for (Eigen::Index s = 0; s < f.size(); ++s) step[s] = self_consistent(p, ld, static_cast<std::size_t>(p.rows[s])) - f[s];
    step.array() -= step[0];
    return step;
}

/// The K free energies from the sampled states' f: the denominators ld of every sample (multiplicity 0
/// included) recomputed, the unsampled states' f from the self-consistent map, then the gauge f_0 = 0
/// applied to f and ld.
std::vector<double> final_free_energies(const Problem& p, const Eigen::VectorXd& f, std::vector<double>& ld,
                                        std::size_t K) {
    const auto S = f.size();
    const Eigen::VectorXd a = f + p.log_count;
    {
        Eigen::ArrayXXd P(S, chunk_size);
        Eigen::Map<Eigen::ArrayXd> ld_all(ld.data(), p.size());
        for (Eigen::Index n0 = 0; n0 < p.size(); n0 += chunk_size) {
            const Eigen::Index B = std::min(chunk_size, p.size() - n0);
            posteriors(p, a, n0, B, P, ld_all.segment(n0, B));
        }
    }
    std::vector<double> out(K, 0.0);
    for (std::size_t k = 0, s = 0; k < K; ++k) {
        if (s < p.rows.size() && static_cast<std::size_t>(p.rows[s]) == k)
            out[k] = f[static_cast<Eigen::Index>(s++)];
        else
            out[k] = self_consistent(p, ld, k);
    }
    const double f0 = out[0];
    if (!std::isfinite(f0))
        throw InputError(
            "Mbar: state 0 gives every sample zero weight (u_0 = +inf); its f cannot be the reference");
    for (double& v : out) v -= f0;
    for (double& v : ld) v -= f0;
    return out;
}

}  // namespace

Mbar::Mbar(Eigen::MatrixXd u, std::vector<std::size_t> n_per_state, const MbarOptions& options)
    : m_u(std::make_shared<const Eigen::MatrixXd>(std::move(u))), m_n_per_state(std::move(n_per_state)) {
    const auto K = static_cast<std::size_t>(m_u->rows());
    const auto N = static_cast<std::size_t>(m_u->cols());
    if (K < 1 || N < 1)
        throw InputError(
            fmt::format("Mbar: the reduced potentials must be K x N with K, N >= 1, got {} x {}", K, N));
    if (m_n_per_state.size() != K)
        throw InputError(fmt::format("Mbar: n_per_state has {} entries, expected one per state (K = {})",
                                     m_n_per_state.size(), K));
    const std::size_t total = std::accumulate(m_n_per_state.begin(), m_n_per_state.end(), std::size_t{0});
    if (total != N)
        throw InputError(
            fmt::format("Mbar: n_per_state sums to {}, expected the number of samples N = {}", total, N));
    m_first.assign(K + 1, 0);
    for (std::size_t k = 0; k < K; ++k) m_first[k + 1] = m_first[k] + m_n_per_state[k];
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t n = 0; n < N; ++n) {
            const double v = (*m_u)(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n));
            if (std::isnan(v) || v == -inf)
                throw InputError(
                    fmt::format("Mbar: u({}, {}) = {}; reduced potentials must be finite or +inf", k, n, v));
        }
    for (std::size_t k = 0; k < K; ++k)
        for (std::size_t n = m_first[k]; n < m_first[k + 1]; ++n)
            if (!std::isfinite((*m_u)(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(n))))
                throw InputError(
                    fmt::format("Mbar: sample {} was drawn from state {} but u({}, {}) = inf; a "
                                "state's own samples must have finite reduced potentials",
                                n, k, k, n));
    m_count.assign(N, 1);
    solve(options);
}

Mbar::Mbar(std::shared_ptr<const Eigen::MatrixXd> u, std::vector<std::size_t> n_per_state,
           std::vector<std::size_t> multiplicity, const MbarOptions& options)
    : m_u(std::move(u)), m_n_per_state(std::move(n_per_state)), m_count(std::move(multiplicity)) {
    m_first.assign(m_n_per_state.size() + 1, 0);
    for (std::size_t k = 0; k < m_n_per_state.size(); ++k) m_first[k + 1] = m_first[k] + m_n_per_state[k];
    solve(options);
}

Mbar Mbar::resampled(std::vector<std::size_t> multiplicity) const {
    if (multiplicity.size() != n_samples())
        throw InputError(fmt::format("Mbar::resampled: {} multiplicities, expected one per sample (N = {})",
                                     multiplicity.size(), n_samples()));
    if (std::all_of(multiplicity.begin(), multiplicity.end(), [](std::size_t c) { return c == 0; }))
        throw InputError("Mbar::resampled: every multiplicity is 0");
    MbarOptions options = m_options;
    options.initial_free_energies = m_f;
    return Mbar(m_u, m_n_per_state, std::move(multiplicity), options);
}

void Mbar::solve(const MbarOptions& options) {
    if (!(options.tolerance > 0.0))
        throw InputError(fmt::format("Mbar: tolerance must be > 0, got {}", options.tolerance));
    if (options.max_iterations < 1) throw InputError("Mbar: max_iterations must be >= 1, got 0");
    const std::size_t K = n_states();
    const bool warm = !options.initial_free_energies.empty();
    if (warm && options.initial_free_energies.size() != K)
        throw InputError(
            fmt::format("Mbar: initial_free_energies has {} entries, expected {} (one per state)",
                        options.initial_free_energies.size(), K));
    m_options = options;
    m_options.initial_free_energies.clear();

    Problem p{*m_u, m_count, {}, {}, {}};
    m_state_count = state_counts(m_count, m_first);
    sample_states(p, m_state_count);
    Eigen::VectorXd f = starting_free_energies(p, m_first, m_state_count, options.initial_free_energies);

    // ld_n lives in m_log_denominator: the working denominators, then the final ones.
    std::vector<double>& ld = m_log_denominator;
    ld.assign(n_samples(), 0.0);
    const auto S = f.size();
    Eigen::VectorXd gradient(S);
    Eigen::MatrixXd hessian(S, S);
    m_iterations = 0;
    bool converged = S == 1;
    double last_change = 0.0;
    while (!converged) {
        if (m_iterations == options.max_iterations)
            throw PhysicsError(
                fmt::format("Mbar: the free energies did not converge in {} iterations (last max |df| = "
                            "{:.3g}, tolerance "
                            "{:.3g}); the states may not overlap",
                            options.max_iterations, last_change, options.tolerance));
        ++m_iterations;
        const Eigen::VectorXd a = f + p.log_count;
        const bool try_newton = options.newton && (warm || m_iterations > options.self_consistent_warmup);
        evaluate(p, a, ld, gradient, try_newton ? &hessian : nullptr);
        Eigen::VectorXd step;
        if (try_newton) step = newton_step(p, a, ld, gradient, hessian, options.tolerance);
        if (step.size() == 0) step = self_consistent_step(p, f, ld, gradient);
        f += step;
        last_change = step.cwiseAbs().maxCoeff();
        if (!std::isfinite(last_change))
            throw PhysicsError(
                fmt::format("Mbar: a free energy became non-finite at iteration {}", m_iterations));
        converged = last_change < options.tolerance;
    }
    m_f = final_free_energies(p, f, ld, K);
}

}  // namespace edwards
