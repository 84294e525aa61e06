// Mean and standard error of a correlated series of sampler observables, by blocking.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace edwards {

/// Mean of a series with the standard error of the mean and the effective number of samples.
struct SeriesError {
    double mean = NAN;
    double error = NAN;        ///< one-sigma standard error of the mean
    double n_effective = NAN;  ///< n variance / (n error^2): independent samples worth of data
};

/// Blocking (Flyvbjerg and Petersen, J. Chem. Phys. 91, 461 (1989)): the naive standard
/// error of block means grows with the block size until blocks outlast the correlation
/// time. Returned: the largest naive error over the levels that keep at least
/// `min_blocks` blocks (a conservative plateau). NaN errors for fewer than 2 samples.
inline SeriesError blocked_error(const std::vector<double>& x, std::size_t min_blocks = 32) {
    SeriesError r;
    const std::size_t n = x.size();
    if (n == 0) return r;
    double m = 0;
    for (double v : x) m += v;
    m /= double(n);
    r.mean = m;
    if (n < 2) return r;
    double var = 0;
    for (double v : x) var += (v - m) * (v - m);
    var /= double(n - 1);
    std::vector<double> b = x;
    double best = std::sqrt(var / double(n));
    while (b.size() / 2 >= min_blocks) {
        std::vector<double> c(b.size() / 2);
        for (std::size_t k = 0; k < c.size(); ++k) c[k] = 0.5 * (b[2 * k] + b[2 * k + 1]);
        b.swap(c);
        double bm = 0;
        for (double v : b) bm += v;
        bm /= double(b.size());
        double s2 = 0;
        for (double v : b) s2 += (v - bm) * (v - bm);
        s2 /= double(b.size() - 1);
        best = std::max(best, std::sqrt(s2 / double(b.size())));
    }
    r.error = best;
    r.n_effective = best > 0 ? var / (best * best) : double(n);
    return r;
}

}  // namespace edwards
