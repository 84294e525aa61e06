// Creation of random bidisperse packings: species, radii, masses and non-coincident positions.
#pragma once
#include <cstdint>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"

namespace edwards {

struct RandomPackingSpec {
    std::size_t n = 1000;           ///< number of spheres (>= 2)
    double small_fraction = 0.5;    ///< number fraction of small spheres
    double radius_ratio = 0.818;    ///< R_S / R_L
    double phi = 0.3;               ///< initial volume fraction
    double min_gap = 0.8;           ///< centres at least min_gap (R_i + R_j) apart (and max(R_i, R_j))
    std::uint64_t seed = 1;
};

/// Random positions in a cubic box at volume fraction phi (random sequential
/// insertion with centres at least min_gap * (R_i + R_j) apart, and no centre inside another
/// sphere, which binds only at size ratios below 0.25 for min_gap = 0.8). Radii in d_L
/// (large R = 0.5), density 1 (masses rho d^3 = 1), species 0 large, 1 small,
/// small spheres first in index order after the large ones. Returns the box.
PeriodicBox make_random_packing(const RandomPackingSpec& spec, Particles& p);

/// The spheres' total volume [d_L^3] (summed in index order), phi = solid_volume / box volume.
inline double solid_volume(const Particles& p) {
    double s = 0;
    for (double r : p.radius) s += sphere_volume(r);
    return s;
}

}  // namespace edwards
