// The command line's own refusals say what is expected, exit 2, and never echo raw control bytes.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/Process.hpp"
#include "support/ScratchDir.hpp"
#include "edwards/core/Version.hpp"

namespace fs = std::filesystem;

namespace {
struct Outcome {
    int code;
    std::string text;
};

Outcome run_cli(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> argv{EDWARDS_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    edwards::test::Child c(argv, log.string());
    REQUIRE(c.started());
    const int code = c.wait();
    return {code, edwards::test::slurp(log)};
}
}  // namespace

TEST_CASE("edwards: a missing or unknown command and a bad --seed get messages that say what is expected") {
    edwards::test::ScratchDir tmp("cli_messages");
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/prepare.toml";
    const auto none = run_cli({}, tmp.path / "none.log");
    CHECK(none.code == 2);
    CHECK_THAT(none.text, Catch::StartsWith("edwards: a command is required: one of run, eval, analyze"));
    const auto unknown = run_cli({"frobnicate"}, tmp.path / "unknown.log");
    CHECK(unknown.code == 2);
    CHECK_THAT(unknown.text, Catch::StartsWith("edwards: unknown command 'frobnicate'; expected one of run"));
    for (const std::string bad : {"abc", "-3", "1.5", "99999999999999999999"}) {
        INFO("--seed " << bad);
        const auto seed = run_cli({"run", scene, "--out", (tmp.path / "o").string(), "--seed", bad}, tmp.path / "s.log");
        CHECK(seed.code == 2);
        CHECK_THAT(seed.text, Catch::Contains("--seed: expected a whole number from 0 to 9223372036854775807") &&
                                  Catch::Contains("got '" + bad + "'"));
        CHECK_FALSE(fs::exists(tmp.path / "o"));  // nothing written
    }
}

TEST_CASE("edwards eval and analyze: binary input is quoted with its control bytes escaped") {
    edwards::test::ScratchDir tmp("cli_binary");
    const fs::path garbage = tmp.path / "garbage.xyz";
    std::ofstream(garbage, std::ios::binary) << "\x1b]0;pwned\x07\x1b[31m\xff\xfe\x01 2\n";
    const auto eval = run_cli({"eval", garbage.string(), "--shear-modulus", "29e9", "--poisson-ratio", "0.2",
                               "--density", "2600"},
                              tmp.path / "eval.log");
    CHECK(eval.code == 2);
    CHECK_THAT(eval.text, Catch::Contains("garbage.xyz") && Catch::Contains("\\x1b"));
    CHECK(eval.text.find('\x1b') == std::string::npos);
    CHECK(eval.text.find('\x07') == std::string::npos);
    const fs::path csv = tmp.path / "garbage.csv";
    std::ofstream(csv, std::ios::binary) << "particle,t,z\n\x1b[2J\x01,0,0\n";
    const auto analyze = run_cli({"analyze", "tracers", csv.string(), "--tracer-diameter", "0.004", "--tracer-density",
                                  "1120", "--background-density", "1190", "--gravity", "9.81", "--out",
                                  (tmp.path / "a").string()},
                                 tmp.path / "analyze.log");
    CHECK(analyze.code == 2);
    CHECK_THAT(analyze.text, Catch::Contains("garbage.csv"));
    CHECK(analyze.text.find('\x1b') == std::string::npos);
}

TEST_CASE("edwards analyze tracers: an output directory that cannot be made is refused before the CSV is read") {
    edwards::test::ScratchDir tmp("cli_analyze_out");
    std::ofstream(tmp.path / "a_file") << "x";
    const fs::path csv = tmp.path / "missing.csv";  // never opened: the --out check comes first
    const auto r = run_cli({"analyze", "tracers", csv.string(), "--tracer-diameter", "0.004", "--tracer-density",
                            "1120", "--background-density", "1190", "--gravity", "9.81", "--out",
                            (tmp.path / "a_file" / "sub").string()},
                           tmp.path / "analyze.log");
    CHECK(r.code == 2);
    CHECK_THAT(r.text, Catch::Contains("--out: cannot write to the output directory") && Catch::Contains("a_file") &&
                           Catch::Contains("nothing was computed"));
    CHECK(r.text.find("missing.csv") == std::string::npos);
}

TEST_CASE("edwards --version names the program, its version and its commit") {
    edwards::test::ScratchDir tmp("cli_version");
    const auto v = run_cli({"--version"}, tmp.path / "version.log");
    CHECK(v.code == 0);
    CHECK_THAT(v.text, Catch::StartsWith(std::string("edwards ") + edwards::version + " (git ") &&
                           Catch::EndsWith(")\n"));
}

TEST_CASE("edwards: inputs that once ended in an abort (exit 134) or an unexplained std::bad_alloc are refused") {
    edwards::test::ScratchDir tmp("cli_former_aborts");
    // enumerate.quenches = 1e12 reserved its outcome array up front: "edwards run: std::bad_alloc", exit 1.
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/enumerate_quick.toml";
    const auto q = run_cli({"run", scene, "--out", (tmp.path / "o").string(), "--set",
                            "enumerate.quenches=1000000000000"},
                           tmp.path / "quenches.log");
    CHECK(q.code == 2);
    CHECK_THAT(q.text, Catch::Contains("enumerate.quenches") && Catch::Contains("1000000000"));
    CHECK_FALSE(fs::exists(tmp.path / "o"));
    // analyze --bootstrap 99999999999999 aborted with std::bad_alloc (exit 134): tests/unit/analysis.
}
