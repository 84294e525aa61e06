// DIR/states.xyz: every distinct state of an enumeration as one extended-XYZ frame, in SI.
#pragma once
#include <filesystem>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"

namespace edwards {

/// One frame per state (in order of discovery): N, then Lattice (m), Properties =
/// species:S:1:pos:R:3:radius:R:1:type:I:1:rattler:I:1, pbc, and state=k E=[J] P=[Pa]
/// ln_det_H=[ln of the product of the non-zero backbone eigenvalues in G d_L] frequency=[1]
/// count=[quenches] automorphisms=[1] mean_contact_force=[N] max_force=[N]; positions [m] wrapped into
/// the box, radius [m], type 1 large, 2 small, rattler 1 for a rattler. 17 significant digits.
void write_states_xyz(const std::filesystem::path& path, const EnumerationResult& r, const Units& u);

}  // namespace edwards
