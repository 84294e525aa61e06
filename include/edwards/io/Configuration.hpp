// Configuration: a plain SI packing (positions, radii, box) and its extended-XYZ and LAMMPS readers/writers.
#pragma once
#include <filesystem>
#include <vector>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// A packing in SI units, as exchanged with other codes. Index i means the
/// same particle in every array. All per-particle arrays have the size of
/// `positions`, except `densities` and `velocities`, which may be empty.
///
/// The box is restricted triclinic (the LAMMPS form): a = (ax, 0, 0),
/// b = (bx, by, 0), c = (cx, cy, cz), with ax, by, cz > 0 and the origin at 0.
/// A Lees-Edwards sheared box is b = (offset, Ly, 0).
struct Configuration {
    std::vector<Vec3> positions;    ///< centres [m], relative to the box origin
    std::vector<double> radii;      ///< [m], > 0
    std::vector<int> types;         ///< species label, as the file says (1-based in LAMMPS files)
    std::vector<double> densities;  ///< [kg/m^3], > 0; empty if the file has none
    std::vector<Vec3> velocities;   ///< [m/s]; empty if the file has none
    Mat3 box = Mat3::Zero();        ///< columns are the box vectors a, b, c [m]
};

// Why the round trip is exact: writers print 17 significant digits and readers
// parse with std::from_chars (correctly rounded), so every finite double comes
// back bit for bit. The one rounding a reader can add is the shift to a zero
// origin (x - xlo in LAMMPS, pos - Origin in extended XYZ) when the file's
// origin is not 0; files written here always have their origin at 0.
//
// Positions are taken as the file gives them: they are neither wrapped into
// the box nor unwrapped with image flags (LAMMPS ix iy iz are checked to be
// integers and otherwise ignored).
//
// Every problem in a file throws InputError naming the file, the line and what
// was expected: "config 'a.xyz' line 3: expected 5 columns (species pos radius), got 4".

/// Read a configuration, choosing the format by extension: .xyz or .extxyz is
/// extended XYZ, .data or .lmp is LAMMPS data. Any other name is recognised by
/// content (line 1 a count and line 2 with Lattice=/Properties= is extended
/// XYZ; a first non-blank line after the title such as "N atoms" is LAMMPS).
Configuration read_configuration(const std::filesystem::path& path);

/// Read one frame of extended XYZ (the ASE/OVITO convention). Line 1: N.
/// Line 2: key=value pairs; `Lattice="ax ay az bx by bz cx cy cz"` is
/// required, `Properties=name:type:ncols:...` (types S, R, I, L) must have
/// `pos:R:3` and `radius:R:1`; optional `velo:R:3`, `density:R:1`,
/// `type:I:1`, `species:S:1`. Types come from the `type` column if there is
/// one, else from `species` numbered 1, 2, ... in order of first appearance,
/// else all 1. Other columns are skipped. `Origin="x y z"` is subtracted from
/// the positions; `pbc`, if present, must be "T T T". Particles keep file
/// order. A second frame is refused.
Configuration read_extxyz(const std::filesystem::path& path);

/// Read a LAMMPS data file, atom_style sphere (units si). Header: `N atoms`,
/// `K atom types`, `xlo xhi`, `ylo yhi`, `zlo zhi`, optional `xy xz yz`; other
/// counts (bonds, ...) are accepted and their sections skipped. `Atoms # sphere`
/// lines are `atom-ID atom-type diameter density x y z [ix iy iz]`; the optional
/// `Velocities` section is `atom-ID vx vy vz wx wy wz` (angular velocities are
/// dropped). Particles are returned sorted by atom-ID: "file order" for LAMMPS
/// means id order. Positions are shifted so that (xlo, ylo, zlo) is the origin;
/// the box is a = (xhi-xlo, 0, 0), b = (xy, yhi-ylo, 0), c = (xz, yz, zhi-zlo).
Configuration read_lammps_data(const std::filesystem::path& path);

/// Write extended XYZ with 17 significant digits: Properties =
/// species:S:1:pos:R:3:radius:R:1[:velo:R:3]:type:I:1[:density:R:1], where
/// species is the type written as a string, and pbc="T T T".
/// Throws InputError if the configuration is inconsistent (array sizes,
/// non-finite values, radius or density <= 0, box not in the form above).
void write_extxyz(const std::filesystem::path& path, const Configuration& config);

/// Write a LAMMPS data file, atom_style sphere, 17 significant digits:
/// origin 0, a `xy xz yz` line only if the box is tilted, `Atoms # sphere`
/// with diameter = 2 radius, and `Velocities` (zero spin) if velocities exist.
/// `default_density` [kg/m^3] is written for every atom when
/// `config.densities` is empty. Types must be >= 1; the file declares
/// max(type) atom types. Throws InputError as write_extxyz does.
void write_lammps_data(const std::filesystem::path& path, const Configuration& config, double default_density = 2600.0);

}  // namespace edwards
