// S(E) as a density of states per particle, s(e) = ln(Sigma / de) / N at e = E/N (de the bin width in e), so that counts at
// different N can be laid side by side; and the sampler's S(E) on a count's bins, aligned by a constant.
#pragma once
#include <cstddef>
#include <vector>

namespace edwards {

/// Per bin of `edges` [G d_L^3] (ascending, >= 2 entries): the weighted state count Sigma_k =
/// sum of w_s over the states with E_s in [edges_k, edges_k+1) (the last bin closed), and
/// S_k = ln(Sigma_k / de_k) with de_k the bin width in e = E / N (NaN for an empty bin).
struct BinnedEntropy {
    std::vector<double> edges, e_center;  ///< e_center = bin centre / N [G d_L^3]
    std::vector<double> sigma, S, s;      ///< s = S / N
    std::vector<std::size_t> states;
};

BinnedEntropy binned_entropy(const std::vector<double>& E, const std::vector<double>& w,
                             const std::vector<double>& edges, std::size_t n);

/// A's S aligned on B's: the constant c minimising sum_k n_k (S_B,k - S_A,k - c)^2 over the bins where
/// both are finite (n_k = B's states in the bin), and the residuals S_B - S_A - c with their rms.
struct EntropyAlignment {
    double offset = 0, rms = 0;
    std::vector<double> residual;  ///< per bin (NaN where either is empty)
    std::size_t bins = 0;          ///< bins in common
};

EntropyAlignment align_entropy(const BinnedEntropy& a, const BinnedEntropy& b);

}  // namespace edwards
