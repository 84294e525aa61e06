// A packing made elsewhere (the scene key prepare.from): an extended XYZ or LAMMPS data file in reduced units.
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"

namespace edwards {

/// The start of a protocol read from a file: particles and box in the reduced units of a material.
struct PackingFile {
    Particles particles;  ///< at rest; species 0 (large) and 1 (small); ids in file order
    PeriodicBox box{1.0};
};

/// Reads `path` (read_configuration: extended XYZ or LAMMPS data, SI) into reduced units of
/// `material` (length d_L = 2 radius_large, masses rho V with the reduced density 1, as a prepared
/// packing's). Positions are wrapped into the box; velocities are dropped (protocols start at rest).
/// File type 1 is species 0 (large), type 2 species 1 (small).
///
/// Every problem is an InputError starting "prepare.from = 'PATH': " (the key the path came from):
/// the reader's own message (missing, unreadable or malformed file, with its line); a particle count
/// other than `n` (naming `n_key`, the scene key that sets it); a type other than 1 or 2; a radius
/// other than the material's radius_large or radius_large * radius_ratio (relative 1e-6: files
/// written elsewhere may print 7 digits); a density other than material.density (relative 1e-6) when
/// the file has densities; a tilted box (a sheared end state: protocols start from a periodic,
/// orthorhombic box); a box length below 2.1 of the largest radius (the neighbour list's reach); a
/// solid volume fraction of 1 or more.
PackingFile read_packing_file(const std::filesystem::path& path, const Material& material, std::size_t n,
                              const std::string& n_key);

}  // namespace edwards
