// The tracers of a shear run (internal to src/protocol): their external forces and the compensation.
#pragma once
#include "edwards/core/Particles.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::shear_stages {

/// External forces on the tracers along z (assign_tracers); the others carry the compensating force
/// (total zero). Fills rec.tracer_set (by particle id).
void apply_tracer_forces(const ShearConfig& cfg, Particles& p, ShearRecord& rec);

}  // namespace edwards::shear_stages
