// The inherent-structure quenches of a shear run (internal to src/protocol): when a sample is
// quenched, and the quench of a copy of the sheared state (ShearConfig::quench_every).
#pragma once
#include <cstddef>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::shear_stages {

/// Whether sample `index` is quenched: every quench_every-th sample in the sheared box; in the cubic
/// box (quench_unstrained) the first sample after each passage of the offset through 0 (it wrapped
/// below its previous value), where the affine unstraining is at most one sample's strain.
bool quench_due(const ShearConfig& cfg, std::size_t index, double offset, double last_offset);

/// ShearConfig::quench_unstrained: the affine map x -= (s / Ly) y with s the offset in [-Lx/2, Lx/2)
/// takes the sheared lattice's images onto the cubic one's; then the box has offset 0 and the
/// positions are wrapped into it (their image counts follow).
void unstrain_to_cubic(Particles& q, LeesEdwardsBox& b);

/// The inherent structure of the current sheared state: FIRE on the frictionless Hertz energy of a
/// copy at the same box and strain, no tracer forces, no spins; appended to rec's quenched_* series.
void quench_copy(const ShearConfig& cfg, const Particles& p, const LeesEdwardsBox& box, ShearRecord& rec);

}  // namespace edwards::shear_stages
