// Tests of write_file_atomic and TempPath: no temporaries left, final content complete.
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "support/ScratchDir.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace fs = std::filesystem;
using edwards::TempPath;
using edwards::write_file_atomic;

using edwards::test::ScratchDir;
using edwards::test::entries;
using edwards::test::slurp;

TEST_CASE("write_file_atomic writes the content and leaves no temporary", "[io][atomic]") {
    ScratchDir dir("atomic_write");
    const fs::path target = dir.path / "out.txt";
    std::string content = "first line\n";
    content.push_back('\0');  // binary-safe
    content += std::string(100000, 'x');

    write_file_atomic(target, content);
    CHECK(slurp(target) == content);
    CHECK(entries(dir.path) == std::set<std::string>{"out.txt"});

    write_file_atomic(target, "replaced");  // an existing file is replaced
    CHECK(slurp(target) == "replaced");
    CHECK(entries(dir.path) == std::set<std::string>{"out.txt"});

    write_file_atomic(target, "");
    CHECK(fs::file_size(target) == 0);
}

TEST_CASE("write_file_atomic into a missing directory throws and creates nothing", "[io][atomic]") {
    ScratchDir dir("atomic_missing");
    CHECK_THROWS_AS(write_file_atomic(dir.path / "no_such_dir" / "out.txt", "x"),
                    std::system_error);
    CHECK(entries(dir.path).empty());
}

TEST_CASE("TempPath names a sibling with the pid", "[io][atomic]") {
    ScratchDir dir("temppath_name");
    const TempPath temp(dir.path / "run.h5");
    CHECK(temp.final_path() == dir.path / "run.h5");
    CHECK(temp.temp() == dir.path / fmt::format("run.h5.tmp.{}", ::getpid()));
    CHECK_FALSE(temp.committed());
}

TEST_CASE("TempPath not committed leaves no final file and no temporary", "[io][atomic]") {
    ScratchDir dir("temppath_discard");
    const fs::path target = dir.path / "data.bin";
    {
        TempPath temp(target);
        std::ofstream(temp.temp()) << "partial";
        REQUIRE(fs::exists(temp.temp()));
    }
    CHECK_FALSE(fs::exists(target));
    CHECK(entries(dir.path).empty());

    // An existing final file survives an abandoned rewrite untouched.
    write_file_atomic(target, "good");
    {
        TempPath temp(target);
        std::ofstream(temp.temp()) << "half-written";
    }
    CHECK(slurp(target) == "good");
    CHECK(entries(dir.path) == std::set<std::string>{"data.bin"});
}

TEST_CASE("TempPath commit renames into place", "[io][atomic]") {
    ScratchDir dir("temppath_commit");
    const fs::path target = dir.path / "data.bin";
    TempPath temp(target);
    std::ofstream(temp.temp()) << "complete";
    temp.commit();
    CHECK(temp.committed());
    CHECK(slurp(target) == "complete");
    CHECK(entries(dir.path) == std::set<std::string>{"data.bin"});
    CHECK_THROWS_AS(temp.commit(), std::logic_error);
}

TEST_CASE("TempPath commit without a written temporary throws", "[io][atomic]") {
    ScratchDir dir("temppath_nofile");
    TempPath temp(dir.path / "never.txt");
    CHECK_THROWS_AS(temp.commit(), std::system_error);
    CHECK_FALSE(temp.committed());
    CHECK(entries(dir.path).empty());
}

TEST_CASE("A moved TempPath is owned once", "[io][atomic]") {
    ScratchDir dir("temppath_move");
    const fs::path target = dir.path / "moved.txt";
    TempPath outer(dir.path / "other.txt");
    {
        TempPath inner(target);
        std::ofstream(inner.temp()) << "payload";
        outer = std::move(inner);  // the moved-from object must not delete the file
    }
    REQUIRE(fs::exists(outer.temp()));
    outer.commit();
    CHECK(slurp(target) == "payload");
    CHECK(entries(dir.path) == std::set<std::string>{"moved.txt"});
}

TEST_CASE("Stale temporaries of dead processes are removed; a live process's and other files stay", "[io][atomic]") {
    ScratchDir dir("stale_tmp");
    const pid_t dead = ::fork();  // a pid that surely ended: a reaped child's
    if (dead == 0) ::_exit(0);
    REQUIRE(dead > 0);
    int status = 0;
    ::waitpid(dead, &status, 0);
    fs::create_directories(dir.path / "packings");
    const std::string live = fmt::format("run.h5.tmp.{}", ::getpid());
    const std::string stale = fmt::format("run.h5.tmp.{}", dead);
    const std::string nested = fmt::format("packings/a.xyz.tmp.{}", dead);
    for (const std::string& name : {live, stale, nested, std::string("notes.tmp.x"), std::string("summary.json")})
        std::ofstream(dir.path / name) << "x";
    CHECK(edwards::remove_stale_temporaries(dir.path) == 2);
    CHECK(entries(dir.path) == std::set<std::string>{live, "notes.tmp.x", "summary.json", "packings"});
    CHECK(entries(dir.path / "packings").empty());
    CHECK(edwards::remove_stale_temporaries(dir.path / "missing") == 0);
}

TEST_CASE("keep_previous_file keeps the replaced file beside it, whole, and leaves no temporary", "[io][atomic]") {
    ScratchDir dir("keep_previous");
    const fs::path target = dir.path / "job.ckpt", prev = dir.path / "job.ckpt.prev";
    edwards::keep_previous_file(target, prev);  // nothing to keep yet
    CHECK(entries(dir.path).empty());

    write_file_atomic(target, "first");
    edwards::keep_previous_file(target, prev);
    write_file_atomic(target, "second");
    CHECK(slurp(target) == "second");
    CHECK(slurp(prev) == "first");  // the old inode, not a name for the new one

    edwards::keep_previous_file(target, prev);  // an existing previous file is replaced
    write_file_atomic(target, "third");
    CHECK(slurp(target) == "third");
    CHECK(slurp(prev) == "second");
    CHECK(entries(dir.path) == std::set<std::string>{"job.ckpt", "job.ckpt.prev"});

    // A previous file that cannot be written (its directory is gone) throws and leaves `path` alone.
    CHECK_THROWS_AS(edwards::keep_previous_file(target, dir.path / "missing" / "job.ckpt.prev"), std::system_error);
    CHECK(slurp(target) == "third");
}
