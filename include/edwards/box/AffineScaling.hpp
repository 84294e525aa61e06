// Isotropic affine rescaling of a configuration: box and positions together.
#pragma once
#include "edwards/core/Particles.hpp"

namespace edwards {

/// Box and positions scaled by s about the origin (a Lees-Edwards box scales its offset with it;
/// the strain is unchanged). Velocities are left alone. The caller's neighbour list sees the
/// change through its rebuild criterion, or is invalidated by the caller.
template <class Box>
void scale_affinely(Particles& p, Box& box, double s) {
    box.scale(s);
    for (auto& x : p.x) x *= s;
}

}  // namespace edwards
