// Scene dispatch: validate everything, then run the protocol and write the run directory.
#include "edwards/protocol/Run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <optional>
#include <system_error>

#include <unistd.h>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Ranks.hpp"
#include "edwards/core/Stop.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/io/Summary.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/ProtocolRegistry.hpp"
#include "edwards/protocol/RunContext.hpp"

namespace edwards {

nlohmann::json engine_info() {
    return {{"name", "edwards"}, {"version", version}, {"git_hash", git_hash}};
}

std::pair<double, double> mean_and_error(const std::vector<double>& x) {
    if (x.empty()) return {NAN, NAN};
    double m = 0;
    for (double v : x) m += v;
    m /= x.size();
    if (x.size() < 2) return {m, NAN};
    double s2 = 0;
    for (double v : x) s2 += (v - m) * (v - m);
    return {m, std::sqrt(s2 / (x.size() - 1) / x.size())};
}

namespace {
/// The checkpointed protocols, for messages: 'anneal' and 'verify'.
std::string checkpointed_names() {
    std::vector<std::string> names;
    for (const ProtocolEntry& p : protocols())
        if (p.checkpointed) names.push_back("'" + p.name + "'");
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i)
        text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
    return text;
}

nlohmann::json units_info(const Material& m) {
    const Units u(m);
    return {{"length", value_with_unit(u.length, "m")},  {"stress", value_with_unit(u.stress, "Pa")},
            {"mass", value_with_unit(u.mass(), "kg")},    {"time", value_with_unit(u.time(), "s")},
            {"energy", value_with_unit(u.energy(), "J")}, {"force", value_with_unit(u.force(), "N")},
            {"note", "reduced units: length d_L = 2 R_L, stress G, density rho"}};
}
/// Before anything is written: --out given; a finished run is not overwritten unless asked; an
/// interrupted one is only continued with --resume (and --resume needs one). Creates the directory.
void check_output_dir(const RunOptions& opt, const std::string& protocol, bool checkpointed) {
    if (opt.out_dir.empty()) throw InputError("--out DIR is required");
    const std::filesystem::path ck_dir = opt.out_dir / "checkpoint";
    if (opt.resume) {
        if (!checkpointed)
            throw InputError(fmt::format("--resume: protocol '{}' has no checkpoints (only {})", protocol,
                                         checkpointed_names()));
        if (std::filesystem::exists(opt.out_dir / "summary.json"))
            throw InputError(fmt::format("--resume: '{}' holds a summary.json: that run finished",
                                         opt.out_dir.string()));
        if (!has_job_checkpoints(ck_dir))
            throw InputError(fmt::format("--resume: '{}' has no checkpoint (nothing to resume)",
                                         opt.out_dir.string()));
    } else {
        if (std::filesystem::exists(opt.out_dir / "summary.json") && !opt.overwrite)
            throw InputError(fmt::format("'{}' already holds a summary.json; choose another --out "
                                         "or pass --overwrite (nothing was written)", opt.out_dir.string()));
        if (has_job_checkpoints(ck_dir) && !opt.overwrite)
            throw InputError(fmt::format("'{}' holds the checkpoint of an interrupted run; continue it with "
                                         "--resume {}, or pass --overwrite to start afresh (nothing was written)",
                                         opt.out_dir.string(), opt.out_dir.string()));
    }
    std::error_code ec;
    std::filesystem::create_directories(opt.out_dir, ec);
    if (ec || !std::filesystem::is_directory(opt.out_dir))
        throw InputError(fmt::format("cannot create the output directory '{}': {}",
                                     opt.out_dir.string(), ec ? ec.message() : "a file of that name exists"));
}

/// DIR/checkpoint, locked in `lock`: on a resume its fingerprint is checked before any job could
/// write a checkpoint; on a fresh start stale checkpoints go and the fingerprint is written.
CheckpointOptions open_checkpoint_dir(const RunOptions& opt, const nlohmann::json& fingerprint,
                                      std::optional<CheckpointLock>& lock) {
    const std::filesystem::path ck_dir = opt.out_dir / "checkpoint";
    std::filesystem::create_directories(ck_dir);
    lock.emplace(ck_dir);
    if (opt.resume) {
        check_checkpoint_dir(ck_dir, fingerprint);
    } else {
        for (const auto& e : std::filesystem::directory_iterator(ck_dir))  // --overwrite: stale ones go
            if (e.path().filename() != "lock") std::filesystem::remove_all(e.path());
        write_file_atomic(ck_dir / "scene.json", fingerprint.dump(2) + "\n");
    }
    CheckpointOptions ck;
    ck.dir = ck_dir;
    ck.resume = opt.resume;
    ck.fingerprint = fingerprint.dump();
    return ck;
}

/// A scene read and checked, with its protocol's runner.
struct ReadScene {
    Scene scene;
    std::string protocol;
    int system_threads = 1;
    const ProtocolEntry* entry = nullptr;
    ProtocolRun run;
};

ReadScene read_scene(const std::filesystem::path& scene_file, const RunOptions& opt) {
    Scene scene = Scene::from_file(scene_file);
    for (const auto& o : opt.overrides) scene.set_override(o);
    if (opt.seed) scene.set_override(fmt::format("seed={}", *opt.seed));
    const std::string protocol = scene.get_string("protocol", std::nullopt, protocol_names());
    scene.get_string("description", "");
    // Threads inside each system (force pass, list build, integrator): the same numbers for any count.
    const int threads = static_cast<int>(scene.get_int("system_threads", 1, IntRange::between(1, 1024)));
    scene.mark_execution_only("system_threads");
    const ProtocolEntry* entry = find_protocol(protocol);
    ProtocolRun run = entry->read(scene);
    scene.finish();
    return {std::move(scene), protocol, threads, entry, std::move(run)};
}

/// Where a rank other than 0 writes (it computes what rank 0 computes; rank 0 writes the run
/// directory): a private directory under the system's temporary one, removed when the run ends.
struct RankScratch {
    std::filesystem::path dir;
    RankScratch() {
        dir = std::filesystem::temp_directory_path() /
              fmt::format("edwards-rank{}-{}", rank_index(), static_cast<long>(::getpid()));
        std::filesystem::create_directories(dir);
    }
    ~RankScratch() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

/// Rank 0 keeps the options; another rank runs quietly into its scratch directory.
RunOptions rank_options(const RunOptions& opt, const std::optional<RankScratch>& scratch) {
    if (rank_count() > 1 && opt.resume)
        throw InputError(fmt::format(
            "--resume '{}': a run continues on one rank (plain `edwards run`, not mpirun -np {}); it then "
            "resumes rank 0's checkpoints and recomputes the other ranks' jobs, with the same numbers",
            opt.out_dir.string(), rank_count()));
    if (!scratch) return opt;
    RunOptions o = opt;
    o.out_dir = scratch->dir;
    o.quiet = true;
    o.overwrite = true;
    return o;
}

}  // namespace

nlohmann::json run_scene(const std::filesystem::path& scene_file, const RunOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<RankScratch> scratch;
    RunOptions opt;
    // Every key is read and checked before anything is computed or written; a refusal on any rank
    // (a file one rank cannot read, rank 0's --out) stops every rank before computing.
    std::optional<ReadScene> read;
    std::optional<CheckpointLock> lock;
    CheckpointOptions ck;
    std::exception_ptr refused;
    try {
        if (!is_root_rank()) scratch.emplace();
        opt = rank_options(options, scratch);
        read.emplace(read_scene(scene_file, opt));
        check_output_dir(opt, read->protocol, read->entry->checkpointed);
        if (read->entry->checkpointed)
            ck = open_checkpoint_dir(opt, checkpoint_fingerprint(read->scene.results_fingerprint()), lock);
    } catch (...) {
        refused = std::current_exception();
    }
    agree_or_throw(refused);
    Scene& scene = read->scene;
    const std::string& protocol = read->protocol;
    const ProtocolRun& run = read->run;
    const int system_threads_wanted = read->system_threads;
    const ProtocolEntry* entry = read->entry;
    const bool checkpointed = entry->checkpointed;
    remove_stale_temporaries(opt.out_dir);  // left by a killed run (after the lock: no live run owns them)
    ck.stop = &stop_flag();
    std::optional<StopListener> listening;  // SIGINT/SIGTERM: checkpoint and stop (else: default action)
    if (checkpointed) listening.emplace();

    H5Output h5(opt.out_dir / "run.h5");
    {
        Scene copy = scene;  // reading the material here must not add its keys to the summary's scene
        const Units u(read_material(copy));
        h5.set_reduced_units(u.length, u.time(), u.stress);
    }
    RunContext ctx{opt.out_dir, h5, opt.quiet, checkpointed ? &ck : nullptr};
    const SystemThreadsScope threads_scope(system_threads_wanted);
    const nlohmann::json results = run(ctx);

    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    h5.write_attribute("/", "protocol", protocol);
    h5.write_parameters(scene.resolved().dump());
    h5.close();
    nlohmann::json summary = {{"engine", engine_info()},
                              {"protocol", protocol},
                              {"scene_file", scene_file.string()},
                              {"scene", scene.resolved()},
                              {"execution_only_keys", scene.execution_only_keys()},
                              {"units", units_info(read_material(scene))},
                              {"results", results},
                              {"wall_seconds", wall}};
    if (rank_count() > 1)  // how it ran, not what it found: results and scene are the one-rank run's
        summary["execution"] = {{"ranks", rank_count()},
                                {"rank0_comm_seconds", rank_comm_seconds()},
                                {"rank0_comm_calls", rank_comm_calls()}};
    write_summary(opt.out_dir, summary);
    if (checkpointed) std::filesystem::remove_all(ck.dir);  // the run is complete (the lock goes with it)
    return summary;
}

}  // namespace edwards
