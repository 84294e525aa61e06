// The |det' H|-weighted mean of end-state energies (the flat measure from the sampler's 1/|det' H| one).
#include "edwards/sampler/FlatCorrection.hpp"

#include <algorithm>

namespace edwards {

WeightedMean flat_corrected_mean(const std::vector<double>& E, const std::vector<double>& ln_det) {
    WeightedMean out;
    if (E.empty() || E.size() != ln_det.size()) return out;
    const double top = *std::max_element(ln_det.begin(), ln_det.end());
    double sw = 0, sw2 = 0, swe = 0;
    for (std::size_t r = 0; r < E.size(); ++r) {
        const double w = std::exp(ln_det[r] - top);
        sw += w, sw2 += w * w, swe += w * E[r];
    }
    out.mean = swe / sw;
    out.effective = sw * sw / sw2;
    if (out.effective >= 2) {  // carried by fewer than two replicas: no error from them
        double var = 0;
        for (std::size_t r = 0; r < E.size(); ++r) var += std::pow(std::exp(ln_det[r] - top) * (E[r] - out.mean), 2);
        out.error = std::sqrt(var) / sw;
    }
    return out;
}

}  // namespace edwards
