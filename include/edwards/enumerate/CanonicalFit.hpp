// Is a distribution of quenched states canonical? Its frequencies over the counted states against the
// measure's e^{-E/X} prediction at a given X: a chi-squared goodness-of-fit test.
#pragma once
#include <cstddef>
#include <vector>

#include "edwards/enumerate/EnumerationResult.hpp"

namespace edwards {

/// The observed states binned against the prediction p_s = w_s e^{-E_s/X} / Z (w_s = exp(log_w[s])).
/// Each energy is matched to the counted state nearest in E (within rel_tol relative; others are
/// `unmatched` and left out). States in order of energy are merged into bins until each expects at
/// least 5 of the matched samples (a short last bin joins the one before). With X the maximum-
/// likelihood canonical fit (the X whose <E>_X is the samples' mean: X_E of that target), one
/// parameter is fitted: dof = bins - 2. Assumes independent samples.
struct CanonicalFitTest {
    std::size_t matched = 0, unmatched = 0;
    std::vector<std::size_t> observed;  ///< per counted state
    std::vector<double> expected;       ///< per counted state (matched x p_s)
    std::size_t bins = 0;
    int dof = 0;
    double chi2 = NAN, p_value = NAN;   ///< NaN with dof < 1
};

CanonicalFitTest canonical_fit_test(const EnumerationResult& r, const std::vector<double>& log_w, double X,
                                    const std::vector<double>& energies, double rel_tol = 1e-7);

}  // namespace edwards
