// Evaluate one configuration: Hertz energy, per-particle forces and stress in SI, for cross-code checks.
#pragma once
#include <cstddef>
#include <vector>

#include "edwards/core/Material.hpp"
#include "edwards/core/Vec3.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards {

/// Frictionless Hertz contact totals of one static configuration, in SI.
/// Velocities in the configuration are ignored: the stress is the contact
/// (virial) part only, with no kinetic term.
struct EvaluationResult {
    double energy = 0;         ///< E = sum_c (2/5) K delta^{5/2} [J]
    std::vector<Vec3> forces;  ///< net contact force on each particle, in the configuration's order [N]
    /// sum_c r_ij (x) F_ij / V [Pa], positive in compression; row index from r, column from F
    Mat3 stress = Mat3::Zero();
    double pressure = 0;           ///< trace(stress) / 3 [Pa]
    std::size_t contacts = 0;      ///< pairs (periodic images counted separately) with delta > 0
    double volume = 0;             ///< box volume V = ax by cz [m^3]
    double max_overlap_ratio = 0;  ///< max over contacts of delta / min(R_i, R_j) [-]
};

/// Hertz law as in PHYSICS.md section 2: F_n = (4/3) E* sqrt(R*) delta^{3/2},
/// E* = G / (1 - nu), R* = R_i R_j / (R_i + R_j), delta = R_i + R_j - r_ij,
/// force on i along +n = (x_i - x_j) / r_ij. r_ij is the separation to every
/// periodic image of j (a pair may touch through several images, and a particle
/// its own image in a very small box).
///
/// `material`: only shear_modulus G [Pa] and poisson_ratio nu are used (they
/// are validated as Material::validate() does); density, radius_large and
/// radius_ratio are ignored: forces do not depend on density, and the internal
/// length unit comes from the configuration.
///
/// `config`: the box must be orthorhombic or have a Lees-Edwards tilt
/// b = (xy, Ly, 0) with any xy (it is taken modulo Lx); an xz or yz tilt is
/// refused. Positions may lie outside the cell; they are wrapped. Every box
/// length must exceed 1.005 R_max (half the neighbour-list range 2 R_max + skin,
/// skin = 0.01 R_max); smaller boxes are refused.
///
/// Overlaps of any size are evaluated (no overlap limit; see max_overlap_ratio),
/// but two centres closer than 1e-9 of the smaller radius are refused.
///
/// Throws InputError (bad material, unsupported box, box too small for the
/// particles, coincident particles, named by 0-based index in the
/// configuration's order) or PhysicsError (a non-finite force).
EvaluationResult evaluate_configuration(const Configuration& config, const Material& material);

}  // namespace edwards
