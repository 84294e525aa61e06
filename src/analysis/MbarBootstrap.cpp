// MBAR bootstraps: the block and cluster resamplers, and the bootstrap of a set of expectations.
#include "edwards/analysis/MbarBootstrap.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace edwards {

MbarBlockResampler::MbarBlockResampler(std::vector<std::size_t> n_per_state,
                                       std::span<const std::size_t> block_lengths, std::uint64_t seed)
    : m_random(seed), m_n_per_state(std::move(n_per_state)) {
    const std::size_t K = m_n_per_state.size();
    if (block_lengths.size() != 1 && block_lengths.size() != K)
        throw InputError(
            fmt::format("MbarBlockResampler: block_lengths has {} entries, expected 1 or one per "
                        "state ({})",
                        block_lengths.size(), K));
    m_block.resize(K);
    std::size_t N = 0;
    for (std::size_t k = 0; k < K; ++k) {
        const std::size_t L = block_lengths.size() == 1 ? block_lengths[0] : block_lengths[k];
        if (L < 1)
            throw InputError(
                fmt::format("MbarBlockResampler: block length of state {} must be >= 1, got 0", k));
        m_block[k] = std::min(L, m_n_per_state[k]);
        if (m_n_per_state[k] > 0) m_n_blocks += (m_n_per_state[k] + m_block[k] - 1) / m_block[k];
        N += m_n_per_state[k];
    }
    m_count.assign(N, 0);
}

const std::vector<std::size_t>& MbarBlockResampler::next() {
    std::fill(m_count.begin(), m_count.end(), std::size_t{0});
    std::size_t first = 0;
    for (std::size_t k = 0; k < m_n_per_state.size(); ++k) {
        const std::size_t n_k = m_n_per_state[k];
        for (std::size_t drawn = 0; drawn < n_k;) {
            // floor(u n_k) as in Resampler::next(): portable.
            std::size_t start = static_cast<std::size_t>(m_random.uniform() * static_cast<double>(n_k));
            if (start >= n_k) start = n_k - 1;
            const std::size_t length = std::min(m_block[k], n_k - drawn);
            for (std::size_t j = 0; j < length; ++j) ++m_count[first + (start + j) % n_k];
            drawn += length;
        }
        first += n_k;
    }
    return m_count;
}

MbarClusterResampler::MbarClusterResampler(std::vector<std::size_t> cluster_of_sample, std::uint64_t seed)
    : m_random(seed), m_cluster(std::move(cluster_of_sample)) {
    if (m_cluster.empty()) throw InputError("MbarClusterResampler: no samples (cluster_of_sample is empty)");
    const std::size_t U = *std::max_element(m_cluster.begin(), m_cluster.end()) + 1;
    std::vector<std::size_t> size(U, 0);
    for (std::size_t c : m_cluster) ++size[c];
    for (std::size_t u = 0; u < U; ++u)
        if (size[u] == 0)
            throw InputError(fmt::format("MbarClusterResampler: cluster {} has no samples (indices must be 0 to "
                                         "U - 1 = {}, each used)",
                                         u, U - 1));
    if (U < 2) throw InputError("MbarClusterResampler: needs at least 2 clusters, got 1");
    m_drawn.assign(U, 0);
    m_count.assign(m_cluster.size(), 0);
}

const std::vector<std::size_t>& MbarClusterResampler::next() {
    const std::size_t U = m_drawn.size();
    std::fill(m_drawn.begin(), m_drawn.end(), std::size_t{0});
    for (std::size_t k = 0; k < U; ++k) {
        // floor(u U) as in Resampler::next(): portable.
        std::size_t i = static_cast<std::size_t>(m_random.uniform() * static_cast<double>(U));
        if (i >= U) i = U - 1;
        ++m_drawn[i];
    }
    for (std::size_t n = 0; n < m_cluster.size(); ++n) m_count[n] = m_drawn[m_cluster[n]];
    return m_count;
}

BootstrapVectorResult bootstrap_expectations(const Mbar& mbar, std::span<const MbarExpectation> targets,
                                             const MbarBootstrapOptions& options) {
    return mbar_bootstrap(
        mbar,
        [&](const Mbar& m) {
            std::vector<double> values;
            values.reserve(targets.size());
            for (const MbarExpectation& t : targets)
                values.push_back(m.expectation(t.u_target, t.observable, t.log_g));
            return values;
        },
        options);
}

}  // namespace edwards
