// The prepare protocol's result, typed: the packings per (model, pressure) with their replicas.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/protocol/Prepare.hpp"

namespace edwards {

class H5Output;

struct PrepareSummary {
    struct Replica {
        std::string name;  ///< <model>_<P>MPa_r<replica>: the packing's name in run.h5 and packings/
        std::uint64_t seed = 0;
        PreparedPacking packing;
    };
    /// One (model, target pressure), its replicas in order.
    struct Group {
        std::string model;
        double pressure_Pa = 0;
        std::vector<Replica> replicas;
    };

    Material material;
    std::vector<Group> groups;  ///< models x pressures, in scene order

    /// results of summary.json: "packings" (per group, with every replica) and "table".
    nlohmann::json to_json() const;
    /// run.h5: every packing's positions (H5MD), radii, species and compression history.
    void write_h5(H5Output& h5) const;
    /// dir/packings/<name>.xyz (extended XYZ, SI) and .data (LAMMPS), written atomically.
    void write_packings(const std::filesystem::path& dir) const;
    /// The printed table: one row per group.
    std::string table() const;
};

/// Volume fractions the seed reports for its jammed states (P in MPa -> phi; NaN for other pressures).
double seed_phi(double pressure_MPa);

}  // namespace edwards
