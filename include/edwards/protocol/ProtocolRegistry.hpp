// The protocols a scene can name: one table of (name, scene reader, runner, checkpointed) that everything iterates.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/protocol/RunContext.hpp"

namespace edwards {

class Scene;

/// A protocol whose scene keys have been read: runs it, returns the "results" part of summary.json.
using ProtocolRun = std::function<nlohmann::json(RunContext&)>;

struct ProtocolEntry {
    std::string name;           ///< the scene's `protocol` value
    bool checkpointed = false;  ///< keeps DIR/checkpoint while it runs: stops on SIGINT/SIGTERM, --resume continues it
    /// Declares and validates every key the protocol reads (before anything runs); the run it
    /// returns holds the typed config.
    std::function<ProtocolRun(Scene&)> read;
};

/// A registry entry from a scene reader `Config read(Scene&)` and a runner `R run(const Config&,
/// RunContext&)`, where R is a summary struct with `nlohmann::json to_json() const` or nlohmann::json.
/// A runner of the older form `R run(const Config&, const std::filesystem::path& out_dir, H5Output&,
/// bool quiet)` (no checkpoints) is accepted too, so that it registers in the same one line.
template <class Read, class Runner>
ProtocolEntry make_protocol(std::string name, bool checkpointed, Read read, Runner run) {
    return {std::move(name), checkpointed, [read, run](Scene& scene) -> ProtocolRun {
                using Config = std::decay_t<std::invoke_result_t<Read&, Scene&>>;
                auto config = std::make_shared<const Config>(read(scene));
                return [config, run](RunContext& ctx) -> nlohmann::json {
                    auto call = [&] {
                        if constexpr (std::is_invocable_v<const Runner&, const Config&, RunContext&>)
                            return run(*config, ctx);
                        else
                            return run(*config, ctx.out_dir, ctx.h5, ctx.quiet);
                    };
                    auto result = call();
                    if constexpr (std::is_same_v<decltype(result), nlohmann::json>)
                        return result;
                    else
                        return result.to_json();
                };
            }};
}

/// Every protocol, in the order the scene's `protocol` key lists them.
const std::vector<ProtocolEntry>& protocols();
/// The entry named `name`, or nullptr.
const ProtocolEntry* find_protocol(const std::string& name);
/// The registered names, in order (the allowed values of the `protocol` key).
std::vector<std::string> protocol_names();

}  // namespace edwards
