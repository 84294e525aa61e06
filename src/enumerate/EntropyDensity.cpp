// Binned S(E) per particle for counts at several N, and the alignment of a sampler's S(E) on a count's.
#include "edwards/enumerate/EntropyDensity.hpp"

#include <cmath>

namespace edwards {

BinnedEntropy binned_entropy(const std::vector<double>& E, const std::vector<double>& w,
                             const std::vector<double>& edges, std::size_t n) {
    BinnedEntropy b;
    b.edges = edges;
    const std::size_t K = edges.size() - 1;
    b.sigma.assign(K, 0.0);
    b.states.assign(K, 0);
    for (std::size_t s = 0; s < E.size(); ++s)
        for (std::size_t k = 0; k < K; ++k)
            if (E[s] >= edges[k] && (E[s] < edges[k + 1] || (k + 1 == K && E[s] <= edges[k + 1]))) {
                b.sigma[k] += w[s];
                ++b.states[k];
                break;
            }
    const double N = double(n);
    for (std::size_t k = 0; k < K; ++k) {
        const double de = (edges[k + 1] - edges[k]) / N;
        b.e_center.push_back(0.5 * (edges[k] + edges[k + 1]) / N);
        b.S.push_back(b.sigma[k] > 0 ? std::log(b.sigma[k] / de) : NAN);
        b.s.push_back(b.S.back() / N);
    }
    return b;
}

EntropyAlignment align_entropy(const BinnedEntropy& a, const BinnedEntropy& b) {
    EntropyAlignment out;
    double num = 0, den = 0;
    for (std::size_t k = 0; k < b.S.size(); ++k)
        if (std::isfinite(a.S[k]) && std::isfinite(b.S[k])) {
            num += double(b.states[k]) * (b.S[k] - a.S[k]);
            den += double(b.states[k]);
            ++out.bins;
        }
    out.offset = den > 0 ? num / den : NAN;
    double ss = 0;
    for (std::size_t k = 0; k < b.S.size(); ++k) {
        const bool both = std::isfinite(a.S[k]) && std::isfinite(b.S[k]);
        out.residual.push_back(both ? b.S[k] - a.S[k] - out.offset : NAN);
        if (both) ss += out.residual.back() * out.residual.back();
    }
    out.rms = out.bins > 0 ? std::sqrt(ss / double(out.bins)) : NAN;
    return out;
}

}  // namespace edwards
