// Multistate Bennett acceptance ratio (MBAR): free energies of K sampled states, reweighting to any target.
// Its bootstraps (blocks within each state, clusters across states) are in MbarBootstrap.hpp.
//
// Estimator (Shirts & Chodera, J. Chem. Phys. 129, 124105 (2008); equation numbers as pymbar cites
// them). K states with reduced potentials u_k(x) (dimensionless: u = E / T* + E_jammed / T_aux for
// a rung of the exchange ladder); N_k samples x_n drawn from state k, N = sum_k N_k in all. The
// dimensionless free energies f_k = -ln Z_k solve (Eq. C3)
//     f_i = -ln sum_n exp(-u_i(x_n) - ld_n),    ld_n = ln sum_k N_k exp(f_k - u_k(x_n)),
// up to one additive constant, fixed by f_0 = 0 (state 0 may be unsampled: it is evaluated like any
// other). Every sample of every state enters every f_i: the pooled samples are a sample of the
// mixture sum_k N_k exp(f_k - u_k) / N, and exp(-ld_n) is the weight that turns the mixture into
// the unnormalised measure 1. A target measure exp(-u_t(x) + g(x)) is then reached with (Eq. 9)
//     w_n = exp(-u_t(x_n) + g_n - ld_n) / sum_m exp(-u_t(x_m) + g_m - ld_m),
//     f_t = -ln sum_n exp(-u_t(x_n) + g_n - ld_n),     <A>_t = sum_n w_n A_n.
// g_n is an extra log-weight per sample (g_n = ln|det' H| of the state a sample belongs to turns the
// sampler's 1/|det' H| measure into the flat one); g_n = -inf removes a sample from the target
// measure (a saddle, an unjammed state), while it still counts in the free energies, as it must.
// States with N_k = 0 are allowed: they are targets only (ld_n sums over the sampled states).
//
// Solver. The f of the sampled states minimise the convex function
//     F(f) = sum_n ld_n(f) - sum_k N_k f_k,
// whose gradient is g_i = sum_n P_in - N_i (Eq. C6), with P_in = N_i exp(f_i - u_i(x_n) - ld_n)
// the probability that sample n came from state i, and whose Hessian is
// diag(sum_n P_in) - sum_n P_n P_n^T (Eq. C9).
// From a start f_k^0 = <u_k>_k (the mean of each state's own reduced potential, exact for a constant
// shift of u_k) a few self-consistent iterations (the first equation above) bring f near the
// minimum; Newton-Raphson then converges quadratically (typically 3-7 steps cold, 3-4 from a warm
// start), with f of the first sampled state held fixed (the Hessian's null direction) and a
// backtracking (Armijo) line search on F. The change of F along a step d is evaluated as
// sum_n ln(1 + sum_i P_in expm1(d_i)) - sum_i N_i d_i, so that it stays exact to round-off even
// when the u (and so ld_n) are of order 1e5: F itself would lose every digit of a step of 1e-8;
// full steps below 1e-4 are taken unchecked. If the Hessian is not positive definite or the line
// search fails, the step is a self-consistent one instead. Converged when the largest change of
// any f in a step is below MbarOptions::tolerance; the iteration cap throws PhysicsError naming
// the cap and the last change. Everything is in log space (log-sum-exp with the maximum factored
// out), so reduced potentials spanning hundreds of decades in exp(-u) neither overflow nor
// underflow to NaN. Cost: one pass over the K x N matrix per step (K exponentials per sample),
// plus one for the line search; K = 20, N = 1e5 solves cold in ~0.3 s on one core.
//
// Storage. u is a K x N Eigen matrix, u(k, n) = u_k(x_n), column n one sample; the samples are
// stored state by state: the first N_0 columns were drawn from state 0, the next N_1 from state 1,
// and so on, each state's samples in time order (the block bootstrap needs it). Memory: the matrix
// itself (shared by bootstrap replicates, not copied) and a few vectors of length N.
//
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "edwards/core/Error.hpp"

namespace edwards {

/// How the MBAR free energies are solved.
struct MbarOptions {
    /// Converged when max_k |f_k^new - f_k^old| < tolerance in one step (dimensionless, > 0).
    double tolerance = 1e-10;
    /// Cap on the steps (self-consistent and Newton together); PhysicsError beyond it (>= 1).
    std::size_t max_iterations = 10000;
    /// Self-consistent iterations before Newton from a cold start (none after a warm start).
    std::size_t self_consistent_warmup = 3;
    /// false: self-consistent iteration only (slow, linear convergence; for checks).
    bool newton = true;
    /// Warm start: one f per state (f_0 first; only the sampled states' values are used); empty:
    /// the mean own reduced potential of each state.
    std::vector<double> initial_free_energies;
};

/// The samples reweighted to one target measure exp(-u_t + g) (see the file comment).
struct MbarReweighting {
    /// ln w_n per sample, normalised (sum_n exp(ln w_n) = 1); -inf for a sample of weight zero
    /// (g_n = -inf, or multiplicity 0 in a bootstrap replicate). A sample drawn c times in a
    /// replicate carries c times its weight.
    std::vector<double> log_weights;
    /// w_n = exp(ln w_n) (0 where it underflows or the sample has weight zero).
    std::vector<double> weights;
    /// f_t - f_0: the target's dimensionless free energy -ln Z_t relative to state 0.
    double free_energy = NAN;
    /// Kish effective sample count (sum w)^2 / sum w^2 (1 to N; counts each drawn copy of a sample).
    double effective_samples = NAN;
    /// <A>_t = sum_n w_n A_n. Samples of weight zero (w_n = 0) are skipped: their A_n may be NaN. Throws
    /// InputError if observable.size() != number of samples.
    double expectation(std::span<const double> observable) const;
};

/// MBAR estimator over K states and N samples stored state by state (see the file comment).
class Mbar {
public:
    /// u: K x N reduced potentials [dimensionless], u(k, n) = u_k(x_n); n_per_state: N_k (K
    /// entries, sum N, some may be 0, not all). u_k(x_n) must be finite for the state that drew
    /// x_n and finite or +inf (x_n impossible in state k) elsewhere. Solves the f on construction.
    /// Throws InputError for inconsistent sizes or a NaN / -inf entry (naming the entry), and
    /// PhysicsError if the solve does not converge within options.max_iterations.
    Mbar(Eigen::MatrixXd u, std::vector<std::size_t> n_per_state, const MbarOptions& options = {});

    /// The same data with sample n counted multiplicity[n] times (N entries; the counts of each
    /// state's samples must sum to a positive number for a sampled state, e.g. a bootstrap
    /// replicate), solved from this object's f (warm start). Shares the reduced potentials.
    Mbar resampled(std::vector<std::size_t> multiplicity) const;

    std::size_t n_states() const { return m_n_per_state.size(); }
    std::size_t n_samples() const { return static_cast<std::size_t>(m_u->cols()); }
    const std::vector<std::size_t>& n_per_state() const { return m_n_per_state; }
    /// Column of the first sample of state k (k = K gives N): state k holds [first(k), first(k+1)).
    std::size_t first_sample(std::size_t k) const { return m_first[k]; }
    const Eigen::MatrixXd& reduced_potentials() const { return *m_u; }
    /// Multiplicity of each sample (all 1 for the data as given).
    const std::vector<std::size_t>& multiplicity() const { return m_count; }

    /// f_k - f_0 for every state, sampled or not (f_0 = 0) [dimensionless].
    const std::vector<double>& free_energies() const { return m_f; }
    /// Steps the solve took (0 for a single sampled state).
    std::size_t iterations() const { return m_iterations; }
    /// ld_n = ln sum_k N_k exp(f_k - u_k(x_n)) for every sample (f_0 = 0; N_k the multiplicity-
    /// weighted counts, the sum over the sampled states): -ld_n is the log-weight of sample n in the
    /// unnormalised measure 1.
    const std::vector<double>& log_denominator() const { return m_log_denominator; }

    /// Overlap matrix O_ij = sum_n c_n W_ni W_nj N_j (K x K), W_ni = exp(f_i - u_i(x_n) - ld_n) the
    /// normalised weight of sample n in state i, c_n its multiplicity, N_j the (weighted) count of
    /// state j: the probability that a sample of state i is attributed to state j (pymbar's
    /// compute_overlap; 1 - its second eigenvalue is pymbar's scalar overlap). Each row sums to 1;
    /// columns of unsampled states are 0. Neighbouring states with O_ij below a few per cent barely
    /// inform each other, and states with no overlap at all leave their relative f arbitrary (the
    /// solve cannot see that: look here). Costs one pass over the samples.
    Eigen::MatrixXd overlap_matrix() const;

    /// Weights of every sample in the target exp(-u_target + log_g): u_target[n] = u_t(x_n)
    /// (finite or +inf) and log_g[n] = g_n (finite or -inf; empty: g = 0), N entries each.
    /// Throws InputError for wrong sizes, NaN, or a target in which every sample has weight zero.
    MbarReweighting reweight(std::span<const double> u_target, std::span<const double> log_g = {}) const;
    /// reweight() to state k's own reduced potential (row k of u).
    MbarReweighting reweight_state(std::size_t k, std::span<const double> log_g = {}) const;
    /// <A>_t in the target exp(-u_target + log_g): reweight(...).expectation(observable) in one pass
    /// without reweight's two vectors of N (what a bootstrap statistic should call).
    double expectation(std::span<const double> u_target, std::span<const double> observable,
                       std::span<const double> log_g = {}) const;

private:
    Mbar(std::shared_ptr<const Eigen::MatrixXd> u, std::vector<std::size_t> n_per_state,
         std::vector<std::size_t> multiplicity, const MbarOptions& options);
    void solve(const MbarOptions& options);

    std::shared_ptr<const Eigen::MatrixXd> m_u;
    std::vector<std::size_t> m_n_per_state;
    std::vector<std::size_t> m_first;
    std::vector<std::size_t> m_count;
    std::vector<double> m_state_count;
    std::vector<double> m_f;
    std::vector<double> m_log_denominator;
    std::size_t m_iterations = 0;
    MbarOptions m_options;
};

}  // namespace edwards
