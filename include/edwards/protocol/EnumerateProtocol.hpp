// The enumerate protocol as a scene: count the mechanically stable states of a small Hertz packing.
#pragma once
#include <filesystem>

#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerateSummary.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"

namespace edwards {

class Scene;
class H5Output;

struct EnumerateScene {
    EnumerationConfig config;
    Material material;
    EnsembleParams ensemble;
    bool write_states = true;  ///< DIR/states.xyz
};

/// Declare and read every key of [enumerate] (and [material], seed).
EnumerateScene read_enumerate_scene(Scene& scene);

/// Run it: DIR/states.xyz, the series in `h5`, the table on stdout; returns the "results" part of
/// summary.json (EnumerateSummary::json()).
nlohmann::json run_enumerate_protocol(const EnumerateScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                      bool quiet);

}  // namespace edwards
