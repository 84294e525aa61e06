// The prepare protocol as a scene: models x pressures x replicas, outputs and the seed comparison.
#pragma once
#include <string>
#include <vector>

#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/PrepareSummary.hpp"
#include "edwards/protocol/RunContext.hpp"

namespace edwards {

class Scene;

struct PrepareScene {
    PrepareConfig base;                  ///< seed is the first replica's
    std::vector<std::string> models;     ///< "frictionless", "frictional"
    int replicas = 3;                    ///< independent packings per (model, pressure)
    int threads = 0;                     ///< 0: all cores
    bool write_packings = true;          ///< DIR/packings/*.xyz and *.data
};

/// Declare and read every key of [prepare] (and [material], seed, output.packings); defaults:
/// PrepareScene's and PrepareConfig's (read_prepare_config).
PrepareScene read_prepare_scene(Scene& scene);

/// The packings of every (model, pressure, replica), on cfg.threads (nothing written).
PrepareSummary prepare_packings(const PrepareScene& cfg, bool quiet);
/// The protocol: prepare_packings, the packings into ctx.h5 and DIR/packings/ (cfg.write_packings),
/// the table on stdout.
PrepareSummary run_prepare_protocol(const PrepareScene& cfg, RunContext& ctx);

}  // namespace edwards
