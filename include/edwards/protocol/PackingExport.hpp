// A state of a protocol written for other codes: extended XYZ and LAMMPS data files in SI.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "edwards/core/Material.hpp"
#include "edwards/core/Vec3.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards {

/// The SI configuration of a state given in reduced units, every array in one particle order:
/// positions [d_L], radii [d_L], species (0 large, 1 small: written as types 1, 2), lab velocities
/// [d_L/t0] (nullptr: none), box vectors as columns [d_L] (a Lees-Edwards box has b = (offset, Ly, 0)).
/// Every particle gets the material's density.
Configuration si_configuration(const std::vector<Vec3>& x, const std::vector<double>& radius,
                               const std::vector<int>& species, const std::vector<Vec3>* v, const Mat3& box,
                               const Units& u);

/// dir/name.xyz (extended XYZ) and dir/name.data (LAMMPS atom_style sphere), each written under a
/// temporary name and renamed when complete; dir is created if missing.
void write_packing_files(const std::filesystem::path& dir, const std::string& name, const Configuration& c);

}  // namespace edwards
