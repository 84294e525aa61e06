// The 48 rotations and reflections of a cube (signed permutation matrices) and the automorphism count of a state.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// The 48 signed 3x3 permutation matrices (identity first): the point group O_h of the cubic
/// periodic box. Each maps the lattice L Z^3 onto itself, so it maps a configuration of the torus
/// to a configuration of the same torus with the same energy and Hessian spectrum.
const std::array<Mat3, 48>& cube_symmetries();

/// |Aut s|: the number of pairs (g, t), g one of the 48 cube symmetries and t a translation,
/// with g x + t equal to the configuration x up to periodic images and permutations of equal
/// spheres, over the spheres with skip[a] == 0 (the backbone; rattler positions do not define a
/// state). t is tried as the translation that takes g x_a0 (a0 the first backbone sphere of the
/// rarest backbone species) onto each backbone sphere of that species; a pair counts when every
/// backbone sphere of g x + t lies within `tol` [d_L] of a distinct sphere of the same species.
/// Identity with t = 0 always counts, so the result is >= 1 (0 without backbone spheres).
///
/// The copies of s under the 48 symmetries, up to translation and permutations of equal spheres,
/// number 48 |T_s| / |Aut s| per translation orbit, T_s the self-translations: in labelled
/// coordinates (the space a sampler moves in) the energy-spectrum class of s holds
/// 48 / |Aut s| translation orbits per N_L! N_S! labellings, the flat weight of the class.
int automorphism_count(const std::vector<Vec3>& x, const std::vector<int>& species,
                       const std::vector<std::uint8_t>& skip, double L, double tol);

}  // namespace edwards
