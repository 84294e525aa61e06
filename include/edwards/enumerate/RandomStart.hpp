// Random starts of the enumeration: a half-large, half-small system at a volume fraction, uniform positions.
#pragma once
#include <cstddef>

#include "edwards/core/Particles.hpp"
#include "edwards/core/Random.hpp"

namespace edwards {

/// Side L [d_L] of the cubic box holding n spheres (the first ceil(n/2) large, R = 1/2; the rest
/// small, R = radius_ratio / 2) at volume fraction phi.
double enumeration_box_length(std::size_t n, double radius_ratio, double phi);

/// n spheres as above (mass = volume, reduced density 1; species 0 large, 1 small) at positions
/// drawn uniformly in [0, L)^3 from `rng` (x, y, z of particle 0, then 1, ...); overlaps allowed.
Particles enumeration_start(std::size_t n, double radius_ratio, double L, Random& rng);

}  // namespace edwards
