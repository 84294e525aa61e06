// `edwards plot`: find the figure script and python3, run it on the run directory, pass its exit code on.
#include "PlotCommand.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <system_error>

#include "edwards/core/Printable.hpp"

extern char** environ;

#ifndef EDWARDS_PLOT_SCRIPT_SOURCE
#define EDWARDS_PLOT_SCRIPT_SOURCE ""
#endif

namespace {

namespace fs = std::filesystem;

constexpr int exit_missing = 4;  ///< python3, the script or its modules not found

struct PlotArgs {
    std::string dir, out, format;
};

/// Run `argv` (argv[0] an absolute path) and wait: its exit code, 128 + signal if it was killed.
int run_and_wait(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = 0;
    if (const int e = posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ); e != 0) {
        std::fprintf(stderr, "edwards plot: cannot run %s: %s (set EDWARDS_PYTHON to a python3 with matplotlib)\n",
                     edwards::printable(argv[0]).c_str(), std::strerror(e));
        return exit_missing;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

}  // namespace

std::vector<fs::path> plot_script_candidates() {
    std::vector<fs::path> c;
    if (const char* env = std::getenv("EDWARDS_PLOT_SCRIPT"); env && *env) c.emplace_back(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) c.push_back(exe.parent_path().parent_path() / "share" / "edwards" / "edwards_plot.py");
    if (*EDWARDS_PLOT_SCRIPT_SOURCE) c.emplace_back(EDWARDS_PLOT_SCRIPT_SOURCE);
    return c;
}

void add_plot_command(CLI::App& app) {
    auto args = std::make_shared<PlotArgs>();
    CLI::App* cmd = app.add_subcommand(
        "plot", "Draw the seed's figures of a run directory as PNG and PDF (python3-matplotlib)");
    cmd->add_option("dir", args->dir, "Run directory written by `edwards run` (summary.json, run.h5)")->required();
    cmd->add_option("--out,-o", args->out, "Directory of the figures (default: DIR/figures)");
    cmd->add_option("--format", args->format, "File types, comma-separated (default: png,pdf)");
    cmd->callback([args] {
        fs::path script;
        std::string looked;
        for (const fs::path& p : plot_script_candidates()) {
            std::error_code ec;
            if (fs::is_regular_file(p, ec)) {
                script = p;
                break;
            }
            looked += (looked.empty() ? "" : ", ") + p.string();
        }
        if (script.empty()) {
            std::fprintf(stderr, "edwards plot: the figure script edwards_plot.py was not found (looked in: %s)\n",
                         edwards::printable(looked).c_str());
            throw CLI::RuntimeError(exit_missing);
        }
        const char* python = std::getenv("EDWARDS_PYTHON");
        std::vector<std::string> argv{python && *python ? python : "/usr/bin/python3", script.string(), args->dir};
        if (!args->out.empty()) argv.insert(argv.end(), {"--out", args->out});
        if (!args->format.empty()) argv.insert(argv.end(), {"--format", args->format});
        std::fflush(stdout);
        if (const int code = run_and_wait(argv); code != 0) throw CLI::RuntimeError(code);
    });
}
