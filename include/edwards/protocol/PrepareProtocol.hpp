// The prepare protocol as a scene: models x pressures x replicas, outputs and the seed comparison.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/protocol/Prepare.hpp"

namespace edwards {

class Scene;
class H5Output;

struct PrepareScene {
    PrepareConfig base;                  ///< seed is the first replica's
    std::vector<std::string> models;     ///< "frictionless", "frictional"
    int replicas = 1;                    ///< independent packings per (model, pressure)
    int threads = 0;                     ///< 0: all cores
    bool write_packings = true;          ///< DIR/packings/*.xyz and *.data
};

/// Declare and read every key of [prepare] (and [material]).
PrepareScene read_prepare_scene(Scene& scene);

/// Run it, write packings and series into `h5` and DIR/packings/, return the
/// "results" part of summary.json and print the table on stdout.
nlohmann::json run_prepare_protocol(const PrepareScene& cfg, const std::filesystem::path& out_dir,
                                    H5Output& h5, bool quiet);

/// Volume fractions the seed reports for its jammed states (P in MPa -> phi).
double seed_phi(double pressure_MPa);

}  // namespace edwards
