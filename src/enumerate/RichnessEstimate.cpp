// Good-Turing coverage and Chao1 with Chao's log-normal confidence interval.
#include "edwards/enumerate/RichnessEstimate.hpp"

#include <cmath>

namespace edwards {

RichnessEstimate estimate_richness(const std::vector<std::size_t>& counts, std::size_t samples) {
    RichnessEstimate r;
    r.samples = samples;
    for (std::size_t c : counts) {
        if (c == 0) continue;
        ++r.observed;
        r.singletons += c == 1;
        r.doubletons += c == 2;
    }
    const double S = double(r.observed), f1 = double(r.singletons), f2 = double(r.doubletons);
    r.coverage = samples ? 1.0 - f1 / double(samples) : 0.0;
    if (r.singletons == 0) {
        r.chao1 = r.chao1_lo = r.chao1_hi = S;
        return r;
    }
    double var = 0;
    if (r.doubletons > 0) {
        const double q = f1 / f2;
        r.chao1 = S + f1 * f1 / (2 * f2);
        var = f2 * (q * q / 2 + q * q * q + q * q * q * q / 4);
    } else {
        r.chao1 = S + f1 * (f1 - 1) / 2;
        var = f1 * (f1 - 1) / 2 + f1 * (2 * f1 - 1) * (2 * f1 - 1) / 4 - f1 * f1 * f1 * f1 / (4 * r.chao1);
    }
    const double T = r.chao1 - S;
    if (T <= 0) {
        r.chao1_lo = r.chao1_hi = S;  // n1 = 1, n2 = 0: no unseen state estimated
        return r;
    }
    const double C = std::exp(1.96 * std::sqrt(std::log(1 + std::max(var, 0.0) / (T * T))));
    r.chao1_lo = S + T / C;
    r.chao1_hi = S + T * C;
    return r;
}

}  // namespace edwards
