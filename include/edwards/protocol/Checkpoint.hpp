// Checkpoint settings of a protocol run: where, how often, resume or not, and the stop request.
#pragma once
#include <atomic>
#include <filesystem>
#include <string>

namespace edwards {

/// A protocol stage checkpoints its jobs (one archive per job, written atomically) into `dir`.
/// A run with `resume` continues every job from its archive (a job without one starts afresh);
/// the result is bitwise that of an uninterrupted run. `fingerprint` (the resolved scene) is
/// stored in every archive and must match on resume.
struct CheckpointOptions {
    std::filesystem::path dir;       ///< empty: no checkpoints
    double interval_seconds = 300;   ///< wall time between checkpoints of a running job
    bool resume = false;
    const std::atomic<bool>* stop = nullptr;  ///< when set: checkpoint every job and throw Interrupted
    std::string fingerprint;
    bool enabled() const { return !dir.empty(); }
};

}  // namespace edwards
