// Contact numbers, rattlers and the stress tensor of a packing.
#pragma once
#include <cstdint>
#include <vector>

#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Particles.hpp"

namespace edwards {

struct ContactStatistics {
    double Z = 0;                ///< mean contacts per particle, 2 C / N
    double Z_without_rattlers = 0;  ///< 2 C' / N' over the non-rattler backbone
    double rattler_fraction = 0;    ///< N_rattlers / N
    std::vector<std::uint8_t> rattler;  ///< 1 for rattlers (current particle order)
    std::vector<int> contacts;          ///< contacts per particle (all)
};

/// Contacts from the list at the current positions (delta > 0). Rattlers are
/// removed iteratively: a particle with fewer than min_contacts contacts among
/// non-rattlers is a rattler (min_contacts = d + 1 = 4 for frictionless spheres;
/// 2 is the usual choice with friction).
ContactStatistics contact_statistics(const Particles& p, const NeighborList& list, int min_contacts);

}  // namespace edwards
