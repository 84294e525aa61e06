// The hard case of a resume on a machine with another thread count: a run stopped (the stop request
// that SIGTERM sets, here set by the test once a checkpoint exists) and resumed with a different
// `threads` key gives a summary bitwise identical to an uninterrupted run, for the anneal protocol
// (1 -> 2 and 2 -> 3 threads, more threads than replicas) and the exchange protocol (2 -> 1).
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "edwards/core/Error.hpp"
#include "edwards/core/Stop.hpp"
#include "edwards/protocol/Run.hpp"
#include "support/ResultsWithoutClocks.hpp"
#include "support/ScratchDir.hpp"
#include "support/SmallAnnealScene.hpp"

namespace fs = std::filesystem;
using namespace edwards;
using edwards::test::results_without_clocks;

namespace {

// ~6e4 sampler steps at N = 32 (two replicas). Checkpoints: none in the reference and resumed runs
// (checkpoint_seconds = 100; the stop request writes its own), every 0.01 s in the run that is stopped.
const std::string anneal_scene = edwards::test::small_anneal_scene(12, R"(steps_scale = 0.00025
threads = 1
c_factor = 0.01
checkpoint_seconds = 100
)");

// The exchange protocol on 6 spheres, cut to a fraction of a second per run.
const char* exchange_scene = R"(
protocol = "exchange"
seed = 5
[exchange]
n = 6
phi = 0.80
T_star = [1.0e-3, 1.4e-3]
T_aux_over_T_star = [1e-5, 1.0]
target_acceptance = 0.4
c = 1.0
friction = 1.0
steps_per_round = 10
equilibration_rounds = 50
rounds = 500
sample_every = 4
reference_quenches = 0
starts = 2
bootstrap = 20
threads = 2
checkpoint_seconds = 100
)";

bool has_checkpoint(const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / "checkpoint", ec))
        if (e.path().extension() == ".ckpt") return true;
    return false;
}

/// Runs the scene into `out`, setting the stop request `delay` seconds after a job checkpoint exists;
/// returns true if the run was interrupted (false: it ended before the request, a failure).
bool run_and_stop(const fs::path& scene, const fs::path& out, const std::vector<std::string>& overrides,
                  double delay) {
    RunOptions opt;
    opt.out_dir = out;
    opt.quiet = true;
    opt.overrides = overrides;
    std::atomic<bool> done{false};
    std::thread watcher([&] {
        while (!done.load()) {
            if (has_checkpoint(out)) {
                const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(delay);
                while (!done.load() && std::chrono::steady_clock::now() < until)
                    std::this_thread::sleep_for(std::chrono::milliseconds(2));
                stop_flag().store(true);
                return;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    });
    bool interrupted = false;
    try {
        run_scene(scene, opt);
    } catch (const Interrupted&) {
        interrupted = true;
    }
    done.store(true);
    watcher.join();
    return interrupted;
}

/// Reference run, then a run stopped with `threads_a` and resumed with `threads_b`; both summaries.
void check_resume(const std::string& text, const std::string& key, int threads_a, int threads_b,
                  const std::string& resumed_key) {
    edwards::test::ScratchDir tmp("resume_threads");
    const fs::path scene = tmp.path / "scene.toml";
    std::ofstream(scene) << text;
    RunOptions ref;
    ref.out_dir = tmp.path / "ref";
    ref.quiet = true;
    ref.overrides = {key + "=" + std::to_string(threads_a)};
    const auto t0 = std::chrono::steady_clock::now();
    const nlohmann::json expected = run_scene(scene, ref);
    const double t_ref = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const fs::path out = tmp.path / "stopped";
    const std::string proto = key.substr(0, key.find('.'));
    // checkpoint_seconds is execution-only (like threads): the stopped run checkpoints often, so that
    // the stop comes early in it, and the resumed run may differ in it too.
    // The stop comes a third of the reference run's wall time after the first checkpoint: mid-run. On
    // a loaded machine the stopped run can be slower to its first checkpoint than the reference run
    // was overall, and end before the stop (seen once in 7 runs): then it is run again with the stop
    // 4x sooner, up to 4 times.
    bool stopped = false;
    double delay = t_ref / 3;
    for (int attempt = 0; attempt < 4 && !stopped; ++attempt, delay /= 4) {
        fs::remove_all(out);
        stopped = run_and_stop(scene, out, {key + "=" + std::to_string(threads_a), proto + ".checkpoint_seconds=0.01"},
                               delay);
    }
    REQUIRE(stopped);
    REQUIRE_FALSE(fs::exists(out / "summary.json"));
    REQUIRE(has_checkpoint(out));
    RunOptions again;
    again.out_dir = out;
    again.quiet = true;
    again.resume = true;
    again.overrides = {key + "=" + std::to_string(threads_b)};
    const nlohmann::json resumed = run_scene(scene, again);
    const long from_checkpoint = resumed.at("results").value(resumed_key, 0L);
    std::printf("[measured] %s: stopped on %d thread(s), resumed on %d: %ld %s from checkpoints\n", key.c_str(),
                threads_a, threads_b, from_checkpoint, resumed_key.c_str());
    // A resume that ran the whole job again would still agree; it must have resumed something.
    CHECK(from_checkpoint > 0);
    // Bitwise: every number of the results (JSON doubles written with 17 digits) is the same.
    const nlohmann::json a = results_without_clocks(resumed).flatten(), b = results_without_clocks(expected).flatten();
    std::string differ;
    for (const auto& [k, v] : b.items())
        if (!a.contains(k) || a.at(k) != v) differ += k + " (" + v.dump() + " vs " + (a.contains(k) ? a.at(k).dump() : "-") + ")\n";
    for (const auto& [k, v] : a.items())
        if (!b.contains(k)) differ += k + " (only in the resumed run)\n";
    INFO("entries that differ:\n" << differ);
    CHECK(differ.empty());
    // The scenes differ in the thread count only (an execution-only key: the checkpoints accept it).
    nlohmann::json sa = resumed.at("scene").flatten(), sb = expected.at("scene").flatten();
    const std::string tkey = fmt::format("/{}/threads", proto);
    CHECK(sa.at(tkey) == threads_b);
    CHECK(sb.at(tkey) == threads_a);
    sa.erase(tkey);
    sb.erase(tkey);
    CHECK(sa == sb);
}

}  // namespace

TEST_CASE("anneal: stopped on 1 thread and resumed on 2 (and 2 -> 3) gives the uninterrupted summary bitwise") {
    check_resume(anneal_scene, "anneal.threads", 1, 2, "md_steps_resumed");
    check_resume(anneal_scene, "anneal.threads", 2, 3, "md_steps_resumed");
}

TEST_CASE("exchange: stopped on 2 threads and resumed on 1 gives the uninterrupted summary bitwise") {
    check_resume(exchange_scene, "exchange.threads", 2, 1, "rounds_resumed");
}
