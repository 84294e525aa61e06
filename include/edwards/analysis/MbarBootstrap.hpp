// Bootstraps of an MBAR fit (Mbar.hpp): blocks of consecutive samples within each state, or clusters of
// samples across the states; any vector statistic re-solved on every replicate.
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
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/analysis/Mbar.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

namespace edwards {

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
