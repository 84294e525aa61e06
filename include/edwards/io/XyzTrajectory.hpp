// Multi-frame extended XYZ trajectories (OVITO, ASE): one frame per configuration, the cell as Lattice.
#pragma once
#include <cstdint>
#include <filesystem>
#include <vector>

#include "edwards/io/Configuration.hpp"

namespace edwards {

/// One frame: an SI configuration (its box may carry a Lees-Edwards xy tilt) at a step and time.
struct XyzFrame {
    Configuration config;
    std::int64_t step = 0;
    double time = 0;  ///< [s]
};

/// Writes every frame to `path`, 17 significant digits, in the extended XYZ form OVITO reads as a
/// trajectory: line 1 N; line 2
///   Lattice="ax ay az bx by bz cx cy cz" Origin="0 0 0"
///   Properties=species:S:1:pos:R:3:radius:R:1[:velo:R:3]:type:I:1 Time=T Step=S pbc="T T T"
/// (the three cell vectors, a Lees-Edwards box's b = (offset, Ly, 0); Time in s); then one line per
/// particle. The particle count may not change between frames. InputError for an inconsistent frame
/// (as write_extxyz); std::system_error if a write fails.
void write_xyz_trajectory(const std::filesystem::path& path, const std::vector<XyzFrame>& frames);

}  // namespace edwards
