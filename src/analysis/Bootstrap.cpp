// Resampling with a fixed-seed Random and the summary (error, percentiles) of bootstrap replicates.
#include "edwards/analysis/Bootstrap.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <numeric>

#include "edwards/core/Error.hpp"

namespace edwards {

Resampler::Resampler(std::size_t n_units, std::uint64_t seed) : m_random(seed) {
    if (n_units < 1) throw InputError("Resampler: n_units must be >= 1, got 0");
    m_identity.indices.resize(n_units);
    std::iota(m_identity.indices.begin(), m_identity.indices.end(), std::size_t{0});
    m_identity.counts.assign(n_units, 1);
    m_current = m_identity;
}

const Resample& Resampler::next() {
    const std::size_t n = n_units();
    std::fill(m_current.counts.begin(), m_current.counts.end(), std::size_t{0});
    for (std::size_t k = 0; k < n; ++k) {
        // floor(u n) with u in [0, 1) from 53 bits: portable, bias below 2^-40 for any realistic n.
        std::size_t i = static_cast<std::size_t>(m_random.uniform() * static_cast<double>(n));
        if (i >= n) i = n - 1;
        m_current.indices[k] = i;
        ++m_current.counts[i];
    }
    return m_current;
}

double t_quantile_95(std::size_t n_units) {
    if (n_units < 2) return NAN;
    return gsl_cdf_tdist_Pinv(0.975, static_cast<double>(n_units - 1));
}

BootstrapResult summarize_replicates(double estimate, std::vector<double> replicates, std::size_t n_units,
                                     const BootstrapOptions& options) {
    BootstrapResult r;
    r.estimate = estimate;
    r.n_units = n_units;
    std::vector<double> finite;
    finite.reserve(replicates.size());
    for (double x : replicates)
        if (std::isfinite(x)) finite.push_back(x);
    r.n_valid = finite.size();
    r.replicates = std::move(replicates);
    if (finite.size() < 2 || 2 * finite.size() < r.replicates.size()) return r;
    r.replicate_mean = gsl_stats_mean(finite.data(), 1, finite.size());
    double sd = gsl_stats_sd_m(finite.data(), 1, finite.size(), r.replicate_mean);
    if (options.small_sample_correction && n_units > 1)
        sd *= std::sqrt(static_cast<double>(n_units) / static_cast<double>(n_units - 1));
    r.error = sd;
    std::sort(finite.begin(), finite.end());
    r.ci_low = gsl_stats_quantile_from_sorted_data(finite.data(), 1, finite.size(), 0.025);
    r.ci_high = gsl_stats_quantile_from_sorted_data(finite.data(), 1, finite.size(), 0.975);
    return r;
}

}  // namespace edwards
