// The block rule of a shear that measures until a target error (see ShearTarget.hpp).
#include "edwards/protocol/ShearTarget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace edwards {

long next_block_samples(const ShearTarget& tg, double measure_strain, const std::vector<double>& ratios,
                        double strain_per_sample, long done, double seconds, std::string& stopped_by) {
    const double block = next_block_strain(strain_per_sample * done, ratios, measure_strain);
    // The samples the strain budget allows (the relative 1e-12 keeps a budget that is a whole number of
    // samples from losing its last one to round-off).
    const long left = static_cast<long>(std::floor(tg.max_measure_strain / strain_per_sample * (1 + 1e-12))) - done;
    stopped_by = block == 0                                                  ? "target"
                 : left <= 0                                                 ? "max_measure_strain"
                 : tg.max_wall_seconds > 0 && seconds >= tg.max_wall_seconds ? "max_wall_seconds"
                                                                             : "";
    if (!stopped_by.empty()) return 0;
    return std::min(left, static_cast<long>(std::ceil(block / strain_per_sample)));
}

ShearTargetOutcome with_errors(const ShearTarget& tg, ShearTargetOutcome o, double T_eff, double T_eff_err,
                               double E_mean, double E_mean_err) {
    if (tg.rel_error_T_eff > 0) o.T_eff = TargetResult{tg.rel_error_T_eff, relative_error(T_eff, T_eff_err)};
    if (tg.rel_error_E > 0) o.E_mean = TargetResult{tg.rel_error_E, relative_error(E_mean, E_mean_err)};
    return o;
}

}  // namespace edwards
