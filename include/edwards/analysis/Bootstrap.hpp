// Bootstrap over independent units (tracers, replicas): standard errors of any statistic, reproducibly.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "edwards/core/Random.hpp"

namespace edwards {

/// How a bootstrap is run. The defaults give errors good to a few per cent of themselves
/// (the Monte Carlo part of the error of a bootstrap standard error is 1/sqrt(2 n_replicates)).
struct BootstrapOptions {
    /// Number of resamples (>= 2; 1000 is plenty for a standard error).
    std::size_t n_replicates = 1000;
    /// Seed of the Random that draws the resamples: the same data and seed give the same errors.
    std::uint64_t seed = 0x5eedb007;
    /// Multiply the spread of the replicates by sqrt(n/(n-1)) (n units). The plain bootstrap
    /// variance of a mean is (n-1)/n times the textbook s^2/n; the factor makes the two equal,
    /// which matters for the ~20 tracers of a lab run (2.6% at n = 20).
    bool small_sample_correction = true;
};

/// One resample of n units: n indices drawn uniformly with replacement, and the same draw as
/// multiplicities (counts[i] = how often unit i was drawn; the counts sum to n).
struct Resample {
    std::vector<std::size_t> indices;
    std::vector<std::size_t> counts;
};

/// Draws resamples of n units with a fixed-seed Random (portable: the same resamples on any
/// platform). identity() is the original sample (every unit once).
class Resampler {
public:
    /// Throws InputError if n_units < 1.
    Resampler(std::size_t n_units, std::uint64_t seed);
    std::size_t n_units() const { return m_identity.counts.size(); }
    const Resample& identity() const { return m_identity; }
    /// Draw the next resample (overwrites the one returned before).
    const Resample& next();

private:
    Random m_random;
    Resample m_identity;
    Resample m_current;
};

/// A bootstrapped scalar.
struct BootstrapResult {
    double estimate = NAN;  ///< the statistic on the original sample
    double error = NAN;     ///< one-sigma standard error: spread of the replicates (see BootstrapOptions)
    double replicate_mean =
        NAN;               ///< mean of the finite replicates (estimate - replicate_mean: bias estimate)
    double ci_low = NAN;   ///< 2.5% percentile of the replicates
    double ci_high = NAN;  ///< 97.5% percentile of the replicates
    std::size_t n_units = 0;
    std::size_t n_valid = 0;         ///< finite replicates (the others are left out of error and percentiles)
    std::vector<double> replicates;  ///< every replicate, NaN where the statistic was not finite
};

/// Student-t quantile t_{n-1, 0.975} (n = n_units >= 2): a 95% interval is estimate +- this times
/// the error when the error comes from n units (2.09 for 20 tracers; 1.96 as n -> infinity).
double t_quantile_95(std::size_t n_units);

/// Error, percentiles and bias of a derived quantity from its replicates (e.g. a ratio of two
/// bootstrapped fits computed replicate by replicate). Non-finite replicates are left out; with
/// fewer than half of them finite (or fewer than 2), error and percentiles are NaN.
BootstrapResult summarize_replicates(double estimate, std::vector<double> replicates, std::size_t n_units,
                                     const BootstrapOptions& options);

/// Bootstrap of a scalar statistic over n_units independent units.
/// `statistic(const Resample&) -> double` must treat the resample as a sample of units (use
/// `indices` or the multiplicities `counts`); it is called once on identity() for the estimate
/// and once per replicate. Generic: a mean, a ratio of sums, a fitted slope, a median.
template <class Statistic>
BootstrapResult bootstrap(std::size_t n_units, Statistic&& statistic, const BootstrapOptions& options = {}) {
    Resampler resampler(n_units, options.seed);
    const double estimate = static_cast<double>(statistic(resampler.identity()));
    std::vector<double> replicates;
    replicates.reserve(options.n_replicates);
    for (std::size_t b = 0; b < options.n_replicates; ++b)
        replicates.push_back(static_cast<double>(statistic(resampler.next())));
    return summarize_replicates(estimate, std::move(replicates), n_units, options);
}

/// A bootstrapped vector (a curve: one value per lag, say).
struct BootstrapVectorResult {
    std::vector<double> estimate;  ///< the statistic on the original sample
    std::vector<double> error;     ///< one-sigma error per component (as BootstrapResult::error)
    std::size_t n_units = 0;
    /// replicates[b][k]: component k of replicate b (for errors of derived quantities, covariances).
    std::vector<std::vector<double>> replicates;
};

/// Bootstrap of a vector statistic `statistic(const Resample&) -> std::vector<double>` (the same
/// length for every resample). The replicates are kept so that quantities derived from the
/// whole vector (fits to a curve) can be bootstrapped replicate by replicate afterwards.
template <class Statistic>
BootstrapVectorResult bootstrap_vector(std::size_t n_units, Statistic&& statistic,
                                       const BootstrapOptions& options = {}) {
    Resampler resampler(n_units, options.seed);
    BootstrapVectorResult r;
    r.n_units = n_units;
    r.estimate = statistic(resampler.identity());
    r.replicates.reserve(options.n_replicates);
    for (std::size_t b = 0; b < options.n_replicates; ++b)
        r.replicates.push_back(statistic(resampler.next()));
    r.error.assign(r.estimate.size(), NAN);
    std::vector<double> column(r.replicates.size());
    for (std::size_t k = 0; k < r.estimate.size(); ++k) {
        for (std::size_t b = 0; b < r.replicates.size(); ++b)
            column[b] = k < r.replicates[b].size() ? r.replicates[b][k] : NAN;
        r.error[k] = summarize_replicates(r.estimate[k], column, n_units, options).error;
    }
    return r;
}

}  // namespace edwards
