// What a protocol runner is given: the run directory, its run.h5, the quiet flag and the checkpoint settings.
#pragma once
#include <filesystem>

#include "edwards/protocol/Checkpoint.hpp"

namespace edwards {

class H5Output;

struct RunContext {
    std::filesystem::path out_dir;                  ///< the run directory (summary.json, run.h5, protocol files)
    H5Output& h5;                                   ///< DIR/run.h5, open for the protocol's series
    bool quiet = false;                             ///< no progress line on stderr
    const CheckpointOptions* checkpoint = nullptr;  ///< set for checkpointed protocols (DIR/checkpoint, stop flag)
};

}  // namespace edwards
