// A run on a nearly full file system: every write path fails with one clear message (the file, the
// system's reason), exit 1, no crash, no temporary left, and every output already in place intact.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp_file(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}

/// Can this process mount a tmpfs in a private mount namespace (root, or user namespaces)?
bool can_mount(const fs::path& dir) {
    const std::string cmd = fmt::format("unshare -m sh -c 'mount -t tmpfs -o size=16k tmpfs {}' >/dev/null 2>&1",
                                        dir.string());
    return std::system(cmd.c_str()) == 0;
}

}  // namespace

TEST_CASE("edwards run on a full file system: a clear message and exit 1 for every write path, no crash") {
    edwards::test::ScratchDir tmp("full_disk");
    const fs::path mnt = tmp.path / "mnt";
    fs::create_directories(mnt);
    if (!can_mount(mnt)) {
        // Only root (as in CI) or a user namespace can mount; elsewhere this check cannot run.
        REQUIRE(::geteuid() != 0);
        WARN("cannot mount a tmpfs here (not root): full-disk test not run");
        return;
    }
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/prepare.toml";
    const std::string args = "--set prepare.n=64 --set prepare.frictional=false --set prepare.replicas=1 "
                             "--set 'prepare.pressures_MPa=[10]' --quiet";
    std::set<std::string> failed_writers;  // which output's write failed, over all sizes
    int completed = 0;
    for (int kib = 4; kib <= 400; kib += kib < 64 ? 4 : 16) {
        INFO("tmpfs of " << kib << " KiB");
        const fs::path log = tmp.path / fmt::format("run_{}.log", kib);
        const fs::path listing = tmp.path / fmt::format("files_{}.txt", kib);
        // The run, then (still inside the namespace) what it left: names, and the outputs copied out.
        const std::string copy = (tmp.path / fmt::format("left_{}", kib)).string();
        const std::string cmd = fmt::format(
            "unshare -m sh -c 'mount -t tmpfs -o size={}k tmpfs {mnt} && {cli} run {scene} --out {mnt}/out {args} "
            "> {log} 2>&1; code=$?; (cd {mnt} && find . -type f) > {listing}; mkdir -p {copy} && "
            "cp -r {mnt}/. {copy}/ 2>/dev/null; exit $code'",
            kib, fmt::arg("mnt", mnt.string()), fmt::arg("cli", EDWARDS_CLI), fmt::arg("scene", scene),
            fmt::arg("args", args), fmt::arg("log", log.string()), fmt::arg("listing", listing.string()),
            fmt::arg("copy", copy));
        const int status = std::system(cmd.c_str());
        REQUIRE(WIFEXITED(status));
        const int code = WEXITSTATUS(status);
        const std::string text = slurp_file(log);
        const std::string files = slurp_file(listing);
        INFO("exit " << code << "\n" << text << "\nfiles:\n" << files);
        REQUIRE((code == 0 || code == 1));  // never a crash (139), never "bad input" (2)
        CHECK(files.find(".tmp.") == std::string::npos);  // no temporary left behind
        if (code == 0) {
            ++completed;
            CHECK(nlohmann::json::parse(slurp_file(fs::path(copy) / "out" / "summary.json")).contains("results"));
            continue;
        }
        CHECK_THAT(text, Catch::Contains("No space left on device"));
        CHECK(text.find("HDF5-DIAG") == std::string::npos);  // HDF5's own error stack stays silent
        if (text.find(".xyz") != std::string::npos || text.find(".data") != std::string::npos)
            failed_writers.insert("packings");
        else if (text.find("run.h5") != std::string::npos)
            failed_writers.insert("run.h5");
        else if (text.find("summary.json") != std::string::npos)
            failed_writers.insert("summary.json");
        else
            FAIL("the message names no output file");
        // What was written before the failure is whole: a summary.json never appears without run.h5.
        if (files.find("summary.json") != std::string::npos) CHECK(files.find("run.h5") != std::string::npos);
        const fs::path h5 = fs::path(copy) / "out" / "run.h5";
        if (fs::exists(h5)) CHECK(slurp_file(h5).substr(1, 3) == "HDF");  // a complete, renamed HDF5 file
    }
    CHECK(completed > 0);  // the largest sizes hold the whole run
    CHECK(failed_writers == std::set<std::string>{"packings", "run.h5", "summary.json"});
}
