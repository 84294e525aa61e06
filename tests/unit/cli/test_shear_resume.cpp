// Checkpoints of the shear protocol through the CLI: a run stopped by SIGTERM in the middle of a job (and a
// run to a target error stopped in the middle of its loop) resumed with --resume ends bitwise as an
// uninterrupted run; foreign and damaged checkpoints are refused.
#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <thread>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "support/Process.hpp"
#include "support/ResultsWithoutClocks.hpp"
#include "support/ScratchDir.hpp"
#include "unit/io/H5Reader.hpp"

namespace fs = std::filesystem;
using edwards::test::Child;
using edwards::test::H5Reader;

namespace {

/// shear_200.toml shrunk to 64 grains, 2 replicas at one volume (common_phi: the pre-shears are
/// checkpointed too), a strain-3 measurement of 300 samples on one thread (about 1 s a replica), a
/// checkpoint every 0.1 s of a running job.
std::vector<std::string> small_shear(const std::string& mode, const fs::path& dir, const std::vector<std::string>& sets) {
    std::vector<std::string> args{EDWARDS_CLI, "run", std::string(EDWARDS_SOURCE_DIR) + "/protocols/shear_200.toml",
                                  mode,        dir.string(), "--quiet"};
    for (const char* s : {"shear.n=64", "shear.replicas=2", "shear.preshear_strain=0.2", "shear.equilibration_strain=0.2",
                          "shear.common_phi=true", "shear.measure_strain=3", "shear.samples=300", "shear.threads=1",
                          "shear.checkpoint_seconds=0.1"})
        args.insert(args.end(), {"--set", s});
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return args;
}

int run(const std::vector<std::string>& argv, const fs::path& log) { return edwards::test::run_logged(argv, log); }

/// `argv` started, and stopped with SIGTERM once `file` exists (plus `delay` seconds): it must exit
/// by itself with 128 + SIGTERM.
void run_and_stop(const std::vector<std::string>& argv, const fs::path& log, const fs::path& file, double delay) {
    Child c(argv, log.string());
    REQUIRE(c.wait_until([&] { return fs::exists(file); }, 60));
    if (delay > 0) std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    c.signal(SIGTERM);
    CHECK(c.wait() == 128 + SIGTERM);
    CHECK(c.exited());
}

nlohmann::json results_without_clocks(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    REQUIRE(in.good());
    return edwards::test::results_without_clocks(nlohmann::json::parse(in));
}

/// What a shear job checkpoint holds: its tag after the fingerprint ("shear-run": a run between two
/// samples, "shear-record": a finished job).
std::string checkpoint_tag(const fs::path& ckpt) {
    edwards::ArchiveReader a(ckpt, edwards::job_checkpoint_kind);
    a.get_string();
    return a.get_string();
}

std::string text(const fs::path& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

const std::string series = "observables/shear_frictionless_I0.01_energy/";

}  // namespace

TEST_CASE("edwards run shear: SIGTERM in the middle of a job, then --resume, ends bitwise as an uninterrupted run") {
    edwards::test::ScratchDir tmp("shear_resume");
    const fs::path ref = tmp.path / "ref";
    REQUIRE(run(small_shear("--out", ref, {}), tmp.path / "ref.log") == 0);
    CHECK_FALSE(fs::exists(ref / "checkpoint"));  // removed once the summary is written
    const nlohmann::json expected = results_without_clocks(ref);

    const fs::path out = tmp.path / "termed";
    const fs::path job = out / "checkpoint" / "shear_frictionless_I0.01_r0.ckpt";
    run_and_stop(small_shear("--out", out, {}), tmp.path / "t.log", job, 0);
    CHECK_FALSE(fs::exists(out / "summary.json"));
    CHECK_THAT(text(tmp.path / "t.log"), Catch::Contains("--resume"));
    // The first job was stopped between two samples of its measurement, after a periodic checkpoint
    // (the one kept beside it); the pre-shears of both replicas are kept.
    CHECK(checkpoint_tag(job) == "shear-run");
    CHECK(fs::exists(job.string() + ".prev"));
    CHECK(checkpoint_tag(out / "checkpoint" / "shear_frictionless_I0.01_r1_preshear.ckpt") == "shear-preshear-phi");

    // Another scene cannot resume it (nothing is written).
    CHECK(run(small_shear("--resume", out, {"shear.mu=0.5"}), tmp.path / "t2.log") == 2);
    CHECK_THAT(text(tmp.path / "t2.log"), Catch::Contains("shear.mu"));
    // A flipped bit is refused, naming the previous good checkpoint.
    std::string bytes;
    {
        std::ifstream in(job, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::string bad = bytes;
    bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x10);
    std::ofstream(job, std::ios::binary | std::ios::trunc).write(bad.data(), long(bad.size()));
    CHECK(run(small_shear("--resume", out, {}), tmp.path / "t3.log") == 2);
    CHECK_THAT(text(tmp.path / "t3.log"), Catch::Contains(job.filename().string() + "': damaged") &&
                                              Catch::Contains(".prev', passes its checksum"));
    std::ofstream(job, std::ios::binary | std::ios::trunc).write(bytes.data(), long(bytes.size()));

    // The thread count does not change results, so it may differ on resume.
    REQUIRE(run(small_shear("--resume", out, {"shear.threads=2"}), tmp.path / "t4.log") == 0);
    CHECK(results_without_clocks(out) == expected);
    CHECK_FALSE(fs::exists(out / "checkpoint"));
    const H5Reader a(ref / "run.h5"), b(out / "run.h5");
    CHECK(a.doubles(series + "value") == b.doubles(series + "value"));
    CHECK(a.int64s(series + "step") == b.int64s(series + "step"));
}

TEST_CASE("edwards run shear: a run to a target error stopped in the middle of its loop resumes to the same "
          "blocks and results") {
    edwards::test::ScratchDir tmp("shear_resume_target");
    // A strain-2 first measurement, then blocks until the strain budget 5 (2 blocks; the loose target is
    // not met at N = 64: the tracer force 0.2 P d^2 gives T_eff a ~10% error at strain 2).
    const std::vector<std::string> target{"shear.measure_strain=2", "shear.samples=200", "shear.target_rel_error=0.01",
                                          "shear.max_measure_strain=5", "shear.tracers.large.force_over_Pd2=0.2",
                                          "shear.tracers.small.force_over_Pd2=0.2"};
    const fs::path ref = tmp.path / "ref";
    REQUIRE(run(small_shear("--out", ref, target), tmp.path / "ref.log") == 0);
    const nlohmann::json expected = results_without_clocks(ref);
    REQUIRE(expected.at("target").at("blocks") == 2);

    const fs::path out = tmp.path / "termed";
    const fs::path loop = out / "checkpoint" / "shear_target_loop.ckpt";
    run_and_stop(small_shear("--out", out, target), tmp.path / "t.log", loop, 0.3);  // in the first block
    CHECK(checkpoint_tag(loop) == "shear-target-loop");
    REQUIRE(run(small_shear("--resume", out, target), tmp.path / "t2.log") == 0);
    CHECK(results_without_clocks(out) == expected);
    const H5Reader a(ref / "run.h5"), b(out / "run.h5");
    CHECK(a.doubles(series + "value") == b.doubles(series + "value"));
}
