// The block rule of a run to a target error (see TargetBlocks.hpp).
#include "edwards/protocol/TargetBlocks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwards {

double relative_error(double value, double error) {
    if (!(std::isfinite(value) && std::isfinite(error)) || value == 0.0) return std::numeric_limits<double>::infinity();
    return error / std::abs(value);
}

double next_block_strain(double strain, const std::vector<double>& ratios, double measure_strain) {
    double worst = 0;
    for (double r : ratios) worst = std::max(worst, r);  // inf (a zero or non-finite result) wins
    if (!(worst > 1.0)) return 0.0;
    const double projected = std::isfinite(worst) ? strain * (worst * worst - 1.0) : measure_strain;
    return std::clamp(projected, 0.25 * measure_strain, measure_strain);
}

}  // namespace edwards
