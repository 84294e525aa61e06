// Completeness of a count from its frequencies: Good-Turing coverage and the Chao1 estimate with its interval.
#pragma once
#include <cstddef>
#include <vector>

namespace edwards {

/// From the number of samples (quenches) that found each observed state:
///  coverage = 1 - n1 / K (Good-Turing: the probability that the next quench ends in a state
///  already seen), n1 the states found once, n2 twice;
///  chao1 = S_obs + n1^2 / (2 n2) (n2 > 0), S_obs + n1 (n1 - 1) / 2 (n2 = 0) (Chao 1984, 1987);
///  its 95% interval from Chao's log-normal form: T = chao1 - S_obs, C = exp(1.96 sqrt(ln(1 +
///  var / T^2))), [S_obs + T / C, S_obs + T C], var = n2 (r^2/2 + r^3 + r^4/4), r = n1/n2
///  (n2 = 0: var = n1 (n1 - 1)/2 + n1 (2 n1 - 1)^2 / 4 - n1^4 / (4 chao1)). With n1 = 0 the
///  estimate is S_obs and the interval [S_obs, S_obs] (no unseen state is indicated).
struct RichnessEstimate {
    std::size_t observed = 0, singletons = 0, doubletons = 0, samples = 0;
    double coverage = 0;
    double chao1 = 0, chao1_lo = 0, chao1_hi = 0;
};

RichnessEstimate estimate_richness(const std::vector<std::size_t>& counts, std::size_t samples);

}  // namespace edwards
