// Running a scene file: validation, dispatch to its protocol, outputs in the run directory.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace edwards {

struct RunOptions {
    std::filesystem::path out_dir;
    std::vector<std::string> overrides;     ///< --set key=value
    std::optional<std::uint64_t> seed;      ///< --seed N
    bool quiet = false;
    bool overwrite = false;                 ///< replace an existing DIR/summary.json
    bool resume = false;                    ///< continue the interrupted run in out_dir (DIR/checkpoint)
};

/// Read and validate the scene (every key, before any computation), run its protocol (the
/// registry entry named by its `protocol` key, ProtocolRegistry.hpp), write DIR/summary.json and
/// DIR/run.h5. Returns the summary.
/// Throws InputError for bad input (the output directory is then not touched).
/// Protocols with checkpoints (ProtocolEntry::checkpointed) keep them in DIR/checkpoint while they run; a stop
/// request (stop_flag(), set by SIGINT/SIGTERM) checkpoints and throws Interrupted; with
/// options.resume the run continues from DIR/checkpoint, bitwise as if uninterrupted.
/// DIR/checkpoint is removed once summary.json is written.
nlohmann::json run_scene(const std::filesystem::path& scene_file, const RunOptions& options);

/// Engine identification for summary.json.
nlohmann::json engine_info();
/// Mean and standard error of a sample (error NaN, written as null, for n < 2).
std::pair<double, double> mean_and_error(const std::vector<double>& x);

}  // namespace edwards
