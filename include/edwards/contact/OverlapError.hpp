// The cold path of a failed force pass: find the pair that broke it and throw a PhysicsError naming it.
#pragma once
#include <vector>

#include "edwards/core/Particles.hpp"
#include "edwards/core/Vec3.hpp"
#include "edwards/neighbor/NeighborList.hpp"

namespace edwards {

/// Called after a force pass whose largest overlap exceeded `overlap_limit` (a fraction of the
/// smaller radius) or whose totals were not finite. Names, in this order of search, a pair beyond
/// the limit (coincident pairs included), a pair with a non-finite separation, then (when `forces`
/// is given: the net force of each particle) a contact with a non-finite force. The message starts
/// with `who` (the force loop's type) and gives the ids, the overlap, the limit and the positions.
[[noreturn]] void throw_bad_pair(const char* who, const NeighborList& list, const Particles& p,
                                 double overlap_limit, const std::vector<Vec3>* forces);

}  // namespace edwards
