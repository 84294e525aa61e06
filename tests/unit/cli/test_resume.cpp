// Checkpoint and resume through the CLI: a run killed with SIGKILL (or stopped by SIGTERM) and resumed
// ends with exactly the results of an uninterrupted run.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/Process.hpp"
#include "support/ResultsWithoutClocks.hpp"
#include "support/ScratchDir.hpp"
#include "support/SmallAnnealScene.hpp"

namespace fs = std::filesystem;
using edwards::test::Child;

namespace {

// ~1.6e6 sampler steps at N = 32 on two threads (a few seconds); checkpoints every 0.1 s.
const std::string scene_text = edwards::test::small_anneal_scene(8, R"(steps_scale = 0.005
threads = 2
c_factor = 0.01
checkpoint_seconds = 0.1
)", R"([anneal.branches.path3.cool]
steps = 40_000_000
T_aux = 3e-14
)");

/// Steps loaded from checkpoints by the run that wrote `dir`'s summary (0 for an uninterrupted run).
long resumed_steps(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    return nlohmann::json::parse(in).at("results").at("md_steps_resumed").get<long>();
}

/// The results of `dir`'s summary without the entries allowed to differ (support/ResultsWithoutClocks.hpp).
nlohmann::json results_without_clocks(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    REQUIRE(in.good());
    return edwards::test::results_without_clocks(nlohmann::json::parse(in));
}

/// A job checkpoint whose name starts with `prefix` ("trunk_": the first phase, "r": a branch) exists.
bool has_checkpoint(const fs::path& dir, const std::string& prefix) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir / "checkpoint", ec))
        if (e.path().extension() == ".ckpt" && e.path().filename().string().rfind(prefix, 0) == 0) return true;
    return false;
}

/// Files named "*.tmp.<pid>" anywhere below `dir`.
std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) found.push_back(e.path().string());
    return found;
}

int run_cli(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> argv{EDWARDS_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    return edwards::test::run_logged(argv, log);
}

}  // namespace

TEST_CASE("edwards run: SIGKILL then --resume, and SIGTERM then --resume, end bitwise as an uninterrupted run") {
    edwards::test::ScratchDir tmp("resume");
    const fs::path scene = tmp.path / "anneal.toml";
    std::ofstream(scene) << scene_text;
    const std::string sc = scene.string();

    const fs::path ref = tmp.path / "ref";
    REQUIRE(run_cli({"run", sc, "--out", ref.string(), "--quiet"}, tmp.path / "ref.log") == 0);
    CHECK_FALSE(fs::exists(ref / "checkpoint"));  // removed once the summary is written
    const nlohmann::json expected = results_without_clocks(ref);
    CHECK(resumed_steps(ref) == 0);

    SECTION("SIGKILL in the branch phase: no clean-up at all; the last atomic checkpoints are the state") {
        const fs::path out = tmp.path / "killed";
        {
            Child c({EDWARDS_CLI, "run", sc, "--out", out.string(), "--quiet"}, (tmp.path / "k.log").string());
            REQUIRE(c.wait_until([&] { return has_checkpoint(out, "r"); }, 60));
            c.signal(SIGKILL);
            CHECK(c.wait() == 128 + SIGKILL);
        }
        REQUIRE_FALSE(fs::exists(out / "summary.json"));
        CHECK_FALSE(temporaries(out).empty());  // the killed run's run.h5.tmp.<pid> stays behind
        // Without --resume the interrupted run is protected.
        CHECK(run_cli({"run", sc, "--out", out.string(), "--quiet"}, tmp.path / "k2.log") == 2);
        REQUIRE(run_cli({"run", sc, "--resume", out.string(), "--quiet"}, tmp.path / "k3.log") == 0);
        CHECK(results_without_clocks(out) == expected);
        // The branch phase had begun: at least both trunks (2 x 4e5 steps) came from checkpoints.
        CHECK(resumed_steps(out) >= 800000);
        CHECK(resumed_steps(out) < expected.at("md_steps").get<long>());
        CHECK_FALSE(fs::exists(out / "checkpoint"));
        CHECK(temporaries(out).empty());  // the resume removed the dead run's temporaries
    }
    SECTION("SIGTERM in the trunk phase: checkpoints are written, the exit is clean (128 + 15)") {
        const fs::path out = tmp.path / "termed";
        {
            Child c({EDWARDS_CLI, "run", sc, "--out", out.string(), "--quiet"}, (tmp.path / "t.log").string());
            REQUIRE(c.wait_until([&] { return has_checkpoint(out, "trunk_"); }, 60));
            c.signal(SIGTERM);
            CHECK(c.wait() == 128 + SIGTERM);
            CHECK(c.exited());  // the process exited by itself, it was not ended by the signal
        }
        CHECK_FALSE(fs::exists(out / "summary.json"));
        CHECK_FALSE(fs::exists(out / "run.h5"));
        std::ifstream log(tmp.path / "t.log");
        const std::string text((std::istreambuf_iterator<char>(log)), {});
        CHECK_THAT(text, Catch::Contains("--resume"));
        // A different scene cannot resume it (and nothing is written: the resume below still matches).
        CHECK(run_cli({"run", sc, "--resume", out.string(), "--quiet", "--set", "anneal.friction=0.6"},
                      tmp.path / "t2.log") == 2);
        std::ifstream log2(tmp.path / "t2.log");
        CHECK_THAT(std::string((std::istreambuf_iterator<char>(log2)), {}), Catch::Contains("anneal.friction"));
        // The thread count does not change results, so it may differ on resume.
        REQUIRE(run_cli({"run", sc, "--resume", out.string(), "--quiet", "--set", "anneal.threads=1"},
                        tmp.path / "t3.log") == 0);
        CHECK(results_without_clocks(out) == expected);
    }
    SECTION("a checkpoint with one flipped bit is refused before any job runs, naming the previous good one; "
            "resumed from that, the run ends bitwise") {
        const fs::path out = tmp.path / "flipped";
        {
            Child c({EDWARDS_CLI, "run", sc, "--out", out.string(), "--quiet"}, (tmp.path / "f.log").string());
            REQUIRE(c.wait_until([&] { return has_checkpoint(out, "trunk_"); }, 60));
            c.signal(SIGTERM);
            CHECK(c.wait() == 128 + SIGTERM);
        }
        // A job checkpointed before the stop has been saved twice: its previous archive sits beside it.
        fs::path victim;
        for (const auto& e : fs::directory_iterator(out / "checkpoint"))
            if (e.path().extension() == ".ckpt" && fs::exists(e.path().string() + ".prev")) victim = e.path();
        REQUIRE_FALSE(victim.empty());
        const fs::path previous = victim.string() + ".prev";
        std::string bytes;
        {
            std::ifstream in(victim, std::ios::binary);
            bytes.assign(std::istreambuf_iterator<char>(in), {});
        }
        const std::size_t at = bytes.size() / 2;  // inside the particle or series records
        std::string bad = bytes;
        bad[at] = static_cast<char>(bad[at] ^ 0x10);
        std::ofstream(victim, std::ios::binary | std::ios::trunc).write(bad.data(), long(bad.size()));
        const auto t0 = std::chrono::steady_clock::now();
        CHECK(run_cli({"run", sc, "--resume", out.string(), "--quiet"}, tmp.path / "f2.log") == 2);
        const double refused_after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::ifstream log(tmp.path / "f2.log");
        const std::string text((std::istreambuf_iterator<char>(log)), {});
        CHECK_THAT(text, Catch::Contains(victim.filename().string() + "': damaged") &&
                             Catch::Contains(previous.filename().string() + "', passes its checksum") &&
                             Catch::Contains("mv '" + previous.string() + "' '" + victim.string() + "'"));
        CHECK(refused_after < 5.0);  // refused while checking the directory, not after a preparation
        CHECK_FALSE(fs::exists(out / "summary.json"));
        // As the message says: the previous checkpoint replaces the damaged one, and the run resumes
        // from it (the other checkpoints are as the refused attempt found them) to the same results.
        fs::rename(previous, victim);
        REQUIRE(run_cli({"run", sc, "--resume", out.string(), "--quiet"}, tmp.path / "f3.log") == 0);
        CHECK(results_without_clocks(out) == expected);
        CHECK(resumed_steps(out) > 0);
    }
}

TEST_CASE("edwards run verify: SIGTERM during the search, then --resume, ends as an uninterrupted run") {
    edwards::test::ScratchDir tmp("resume_verify");
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/verify_anneal_quick.toml";
    // A few seconds: shear of 32 grains, then evaluations of about a second each after the shared trunk.
    const std::vector<std::string> shrink{"--set", "verify.n=32",
                                          "--set", "verify.shear.measure_strain=2",
                                          "--set", "verify.shear.samples=500",
                                          "--set", "verify.shear.replicas=1",
                                          "--set", "verify.anneal.steps_scale=0.01",
                                          "--set", "verify.anneal.replicas=2",
                                          "--set", "verify.search.max_evaluations=4",
                                          "--quiet"};
    auto args = [&](const std::string& mode, const fs::path& dir) {
        std::vector<std::string> a{"run", scene, mode, dir.string()};
        a.insert(a.end(), shrink.begin(), shrink.end());
        return a;
    };
    const fs::path ref = tmp.path / "ref";
    REQUIRE(run_cli(args("--out", ref), tmp.path / "ref.log") == 0);
    const nlohmann::json expected = results_without_clocks(ref);

    const fs::path out = tmp.path / "termed";
    {
        std::vector<std::string> argv{EDWARDS_CLI};
        const auto a = args("--out", out);
        argv.insert(argv.end(), a.begin(), a.end());
        Child c(argv, (tmp.path / "t.log").string());
        // The first evaluation (with the trunk) is cached: stop during the next one.
        REQUIRE(c.wait_until([&] { return fs::exists(out / "checkpoint" / "evaluations.json"); }, 120));
        c.signal(SIGTERM);
        CHECK(c.wait() == 128 + SIGTERM);
        CHECK(c.exited());
    }
    CHECK_FALSE(fs::exists(out / "summary.json"));
    CHECK(fs::exists(out / "checkpoint" / "anneal" / "trunk_r0.ckpt"));  // the shared trunk is kept
    REQUIRE(run_cli(args("--resume", out), tmp.path / "t2.log") == 0);
    CHECK(results_without_clocks(out) == expected);
    CHECK_FALSE(fs::exists(out / "checkpoint"));
}

TEST_CASE("edwards run exchange: SIGTERM mid-run, then --resume, ends bitwise as an uninterrupted run") {
    edwards::test::ScratchDir tmp("resume_exchange");
    const std::string sc = std::string(EDWARDS_SOURCE_DIR) + "/protocols/exchange_quick.toml";
    // No reference count, fewer rounds, a checkpoint every 0.2 s.
    const std::vector<std::string> set = {"--set", "exchange.reference_quenches=0", "--set", "exchange.rounds=4000",
                                          "--set", "exchange.checkpoint_seconds=0.2", "--quiet"};
    auto args = [&](std::vector<std::string> a) {
        a.insert(a.end(), set.begin(), set.end());
        return a;
    };
    const fs::path ref = tmp.path / "ref";
    REQUIRE(run_cli(args({"run", sc, "--out", ref.string()}), tmp.path / "ref.log") == 0);
    const fs::path out = tmp.path / "termed";
    {
        Child c(args({EDWARDS_CLI, "run", sc, "--out", out.string()}), (tmp.path / "t.log").string());
        REQUIRE(c.wait_until([&] { return has_checkpoint(out, "exchange"); }, 60));
        c.signal(SIGTERM);
        CHECK(c.wait() == 128 + SIGTERM);
    }
    CHECK_FALSE(fs::exists(out / "summary.json"));
    REQUIRE(run_cli(args({"run", sc, "--resume", out.string()}), tmp.path / "t2.log") == 0);
    std::ifstream in(out / "summary.json");
    CHECK(nlohmann::json::parse(in).at("results").at("rounds_resumed").get<long>() > 0);
    CHECK(results_without_clocks(out) == results_without_clocks(ref));
}
