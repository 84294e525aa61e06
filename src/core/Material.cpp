// Validation of the material block.
#include "edwards/core/Material.hpp"

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {
void require(bool ok, const char* key, const char* range, double value) {
    if (!ok || !std::isfinite(value))
        throw InputError(fmt::format("Material: {} must be in {}, got {}", key, range, value));
}
}  // namespace

void Material::validate() const {
    require(shear_modulus > 0, "shear_modulus", "(0, inf) Pa", shear_modulus);
    require(poisson_ratio > -1 && poisson_ratio < 0.5, "poisson_ratio", "(-1, 0.5)", poisson_ratio);
    require(density > 0, "density", "(0, inf) kg/m^3", density);
    require(radius_large > 0, "radius_large", "(0, inf) m", radius_large);
    require(radius_ratio > 0 && radius_ratio <= 1, "radius_ratio", "(0, 1]", radius_ratio);
}

}  // namespace edwards
