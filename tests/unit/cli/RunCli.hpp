// Test support for `edwards run` as a user sees it: the CLI run with its output captured, text files,
// a directory snapshot, and the tiny valid scene the error cases start from.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "support/TempDir.hpp"

namespace edwards::test {

namespace fs = std::filesystem;

inline std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

inline std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    return out + "'";
}

struct CliResult {
    int status = -1;  ///< exit code; 128 + signal number if killed by a signal
    std::string out, err;
};

/// Runs `edwards <args>` with stdout and stderr captured in files under `work`.
inline CliResult run_cli(const std::vector<std::string>& args, const TempDir& work) {
    std::string cmd = shell_quote(EDWARDS_CLI);
    for (const auto& a : args) {
        cmd += ' ';
        cmd += shell_quote(a);
    }
    const fs::path out = work / "cli_stdout.txt", err = work / "cli_stderr.txt";
    cmd += " >";
    cmd += shell_quote(out.string());
    cmd += " 2>";
    cmd += shell_quote(err.string());
    const int rc = std::system(cmd.c_str());
    CliResult r;
    if (rc != -1 && WIFEXITED(rc))
        r.status = WEXITSTATUS(rc);
    else if (rc != -1 && WIFSIGNALED(rc))
        r.status = 128 + WTERMSIG(rc);
    r.out = read_text(out);
    r.err = read_text(err);
    return r;
}

/// Every file and directory under `dir` (relative paths), with the bytes of each file.
inline std::set<std::pair<std::string, std::string>> snapshot(const fs::path& dir) {
    std::set<std::pair<std::string, std::string>> s;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string rel = fs::relative(e.path(), dir).string();
        s.insert({rel, e.is_regular_file() ? read_text(e.path()) : std::string("<dir>")});
    }
    return s;
}

/// The tiny valid scene the error cases start from (16 spheres, one pressure, frictionless only).
struct SceneParts {
    std::string top = "protocol = \"prepare\"\nseed = 1\n";
    std::string material = "shear_modulus = 29e9\npoisson_ratio = 0.2\n";
    std::string prepare = "n = 16\nreplicas = 1\npressures_MPa = [10]\nfrictional = false\n";
    std::string text() const { return top + "\n[material]\n" + material + "\n[prepare]\n" + prepare; }
};
// Line numbers in SceneParts::text(): 1 protocol, 2 seed, 3 blank, 4 [material], 5 G, 6 nu,
// 7 blank, 8 [prepare], 9 n, 10 replicas, 11 pressures_MPa, 12 frictional, 13 first extra line.

inline std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

}  // namespace edwards::test
