// Multistate Bennett acceptance ratio (MBAR): free energies of K sampled states, reweighting to any target.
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
// Bootstrap (MbarBlockResampler, mbar_bootstrap). The samples of a state are a correlated time
// series, so the resampling unit is a block of consecutive samples: a circular block bootstrap
// (Politis & Romano 1992) within each state draws block starts uniformly on the state's series,
// wraps around its end, and truncates the last block so that every replicate has exactly N_k
// samples of state k. A replicate is the same data with multiplicities (how often each sample was
// drawn); its f are re-solved from the full-data f (warm start, a few Newton steps) and the
// statistic is recomputed. Errors are summarised as in Bootstrap.hpp (summarize_replicates, with
// the number of blocks as the number of units). The bias of a block bootstrap variance is about
// -2 sum_t t rho(t) / (L sum_t rho(t)) relative (AR(1) with coefficient a: -2a / ((1-a^2) L)), so
// the block length L should be many correlation times (10-20 tau_int); the error of the error is
// about sqrt(2 L / (3 N_k)) relative. Replicates whose solve fails are NaN (left out of the errors).
//
// Cluster bootstrap (MbarClusterResampler; MbarBootstrapOptions::clusters). Where the samples fall
// into independent clusters that span several states (the replicas of a replica-exchange run: a
// replica visits many rungs, carries its configuration from one to the next, and its samples in
// different states are correlated), blocks within each state miss the covariance between the states
// and between a cluster's visits. Then the unit is the cluster: a replicate draws U clusters with
// replacement and every sample of a cluster drawn c times gets multiplicity c, in every state it
// visited; the states' counts N_k of the replicate vary (they are the drawn clusters' samples), as
// in cluster sampling. A state no drawn cluster visited is unsampled in that replicate (a target
// only). The relative error of the error is about 1/sqrt(2 (U - 1)).
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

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

/// Circular block bootstrap within each state (see the file comment): next() gives the
/// multiplicity of every sample for one replicate; each state keeps exactly N_k samples.
class MbarBlockResampler {
public:
    /// block_lengths: one length for every state, or one per state [samples, >= 1; clamped to N_k].
    /// Throws InputError for an empty list, a wrong count or a zero length.
    MbarBlockResampler(std::vector<std::size_t> n_per_state, std::span<const std::size_t> block_lengths,
                       std::uint64_t seed);
    /// Blocks per replicate, sum_k ceil(N_k / L_k): the bootstrap's number of units.
    std::size_t n_blocks() const { return m_n_blocks; }
    /// Draw the next replicate's multiplicities (N entries; overwrites the previous ones).
    const std::vector<std::size_t>& next();

private:
    Random m_random;
    std::vector<std::size_t> m_n_per_state;
    std::vector<std::size_t> m_block;
    std::vector<std::size_t> m_count;
    std::size_t m_n_blocks = 0;
};

/// Cluster bootstrap (see the file comment): samples belong to independent clusters that may span
/// several states; next() draws the clusters with replacement and gives every sample the count of
/// its cluster.
class MbarClusterResampler {
public:
    /// cluster_of_sample: one entry per sample (N, in the Mbar's sample order), the cluster index
    /// in [0, U); every index below the largest must have at least one sample. Throws InputError for
    /// an empty list, an index without samples or fewer than 2 clusters.
    MbarClusterResampler(std::vector<std::size_t> cluster_of_sample, std::uint64_t seed);
    /// The clusters U: the bootstrap's number of units.
    std::size_t n_clusters() const { return m_drawn.size(); }
    /// Draw the next replicate's multiplicities (N entries; overwrites the previous ones).
    const std::vector<std::size_t>& next();

private:
    Random m_random;
    std::vector<std::size_t> m_cluster;
    std::vector<std::size_t> m_drawn;  ///< per cluster: how often the replicate drew it
    std::vector<std::size_t> m_count;
};

/// How an MBAR bootstrap is run: block lengths (MbarBlockResampler) or, where `clusters` is not
/// empty, one cluster index per sample (MbarClusterResampler, which then ignores the block lengths),
/// and BootstrapOptions (n_replicates, seed, small_sample_correction over the units: blocks or
/// clusters).
struct MbarBootstrapOptions {
    std::vector<std::size_t> block_lengths{1};
    std::vector<std::size_t> clusters;
    BootstrapOptions bootstrap;
};

/// Block (or cluster) bootstrap of any vector statistic of an MBAR fit: `statistic(const Mbar&) ->
/// std::vector<double>` (the same length every time) is called on `mbar` for the estimate and on
/// each replicate (mbar.resampled(...)), where it reweights with full-length per-sample vectors as
/// usual (the replicate's multiplicities are applied inside). Replicates whose solve throws
/// PhysicsError are NaN. Deterministic for a seed. n_units of the result is the number of blocks
/// (or clusters). Throws InputError if options.clusters is neither empty nor one entry per sample.
template <class Statistic>
BootstrapVectorResult mbar_bootstrap(const Mbar& mbar, Statistic&& statistic,
                                     const MbarBootstrapOptions& options = {}) {
    std::optional<MbarBlockResampler> blocks;
    std::optional<MbarClusterResampler> clusters;
    if (options.clusters.empty()) {
        blocks.emplace(mbar.n_per_state(), options.block_lengths, options.bootstrap.seed);
    } else {
        if (options.clusters.size() != mbar.n_samples())
            throw InputError("mbar_bootstrap: options.clusters has " + std::to_string(options.clusters.size()) +
                             " entries, expected one per sample (" + std::to_string(mbar.n_samples()) + ")");
        clusters.emplace(options.clusters, options.bootstrap.seed);
    }
    BootstrapVectorResult r;
    r.n_units = blocks ? blocks->n_blocks() : clusters->n_clusters();
    r.estimate = statistic(mbar);
    r.replicates.reserve(options.bootstrap.n_replicates);
    for (std::size_t b = 0; b < options.bootstrap.n_replicates; ++b) {
        std::optional<Mbar> replicate;
        try {
            replicate.emplace(mbar.resampled(blocks ? blocks->next() : clusters->next()));
        } catch (const PhysicsError&) {
        }
        if (replicate)
            r.replicates.push_back(statistic(*replicate));
        else
            r.replicates.emplace_back(r.estimate.size(), NAN);
    }
    r.error.assign(r.estimate.size(), NAN);
    std::vector<double> column(r.replicates.size());
    for (std::size_t k = 0; k < r.estimate.size(); ++k) {
        for (std::size_t b = 0; b < r.replicates.size(); ++b)
            column[b] = k < r.replicates[b].size() ? r.replicates[b][k] : NAN;
        r.error[k] = summarize_replicates(r.estimate[k], column, r.n_units, options.bootstrap).error;
    }
    return r;
}

/// One expectation to bootstrap: <observable> in the target exp(-u_target + log_g) (N entries each;
/// log_g may be empty). The spans must outlive the call.
struct MbarExpectation {
    std::span<const double> u_target;
    std::span<const double> observable;
    std::span<const double> log_g;
};

/// Estimate and one-sigma bootstrap error (blocks or clusters) of each expectation (mbar_bootstrap over them).
BootstrapVectorResult bootstrap_expectations(const Mbar& mbar, std::span<const MbarExpectation> targets,
                                             const MbarBootstrapOptions& options = {});

}  // namespace edwards
