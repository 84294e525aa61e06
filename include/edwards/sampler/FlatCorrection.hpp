// End states of the T_aux -> 0 sampler on the flat measure: each weighed by |det' H| (the sampler's own
// limit weighs it by 1/|det' H|), as a weighted mean with its error and Kish effective count.
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

namespace edwards {

struct WeightedMean {
    double mean = NAN, error = NAN;  ///< error NaN when the Kish count is below 2
    double effective = NAN;          ///< Kish count (sum w)^2 / sum w^2, 1 .. n
};

/// sum_r w_r E_r / sum_r w_r with w_r = exp(ln_det[r] - max ln_det) (overflow-free); error by the delta
/// method of the ratio estimator, sqrt(sum w^2 (E - m)^2) / sum w, given only when the Kish count is at
/// least 2 (at N = 200 one end state's |det' H| outweighs the others by e^{tens}: the mean is then that
/// state's energy, with no error). Empty input: all NaN.
WeightedMean flat_corrected_mean(const std::vector<double>& E, const std::vector<double>& ln_det);

}  // namespace edwards
