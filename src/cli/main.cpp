// The `edwards` command line: a thin layer over the library.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "AnalyzeCommand.hpp"
#include "EvalCommand.hpp"
#include "PlotCommand.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Printable.hpp"
#include "edwards/core/Ranks.hpp"
#include "edwards/core/Stop.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/protocol/Run.hpp"

namespace {

/// --seed: a whole number in [0, 2^63 - 1], said so for any other text.
CLI::Validator seed_check() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            std::uint64_t v = 0;
            const char* end = text.data() + text.size();
            const auto [p, ec] = std::from_chars(text.data(), end, v);
            if (text.empty() || ec != std::errc() || p != end || v > std::uint64_t{INT64_MAX})
                return "expected a whole number from 0 to 9223372036854775807 (2^63 - 1), got '" +
                       edwards::printable(text) + "'";
            return "";
        },
        "SEED");
}

/// The command word, if it is missing or not one of `commands`: the message to print, else empty.
std::string command_problem(int argc, char** argv, const std::vector<std::string>& commands) {
    std::string list;
    for (const auto& c : commands) list += (list.empty() ? "" : ", ") + c;
    if (argc < 2)
        return "edwards: a command is required: one of " + list + " (edwards --help, edwards run --help)";
    const std::string word = argv[1];
    if (word.starts_with("-")) return "";  // --help, --version: CLI11's
    for (const auto& c : commands)
        if (word == c) return "";
    return "edwards: unknown command '" + edwards::printable(word) + "'; expected one of " + list +
           " (edwards --help)";
}

/// The exit code of a run's error, its message printed. When every rank of a distributed run ends with
/// the same agreed error, rank 0 alone prints it; an error of one rank (or one the ranks met apart) is
/// printed by each rank that has it and ends every rank (MPI_Abort) with its code.
int run_error(const std::string& scene, const edwards::RunOptions& opt) {
    const std::exception_ptr e = std::current_exception();
    const bool say = edwards::is_root_rank() || !edwards::failure_agreed(e);
    int code = 1;
    std::string text;
    try {
        std::rethrow_exception(e);
    } catch (const edwards::Interrupted& x) {
        text = fmt::format("\nedwards run: {}\ncontinue with: edwards run {} --resume {} (and the same --set/--seed)",
                           edwards::printable(x.what()), scene, opt.out_dir.string());
        const int sig = edwards::stop_signal();
        code = sig > 0 ? 128 + sig : 130;
    } catch (const edwards::InputError& x) {
        text = "edwards run: " + edwards::printable(x.what());
        code = 2;
    } catch (const edwards::PhysicsError& x) {
        text = "edwards run: simulation stopped: " + edwards::printable(x.what());
        code = 3;
    } catch (const std::bad_alloc&) {
        text = "edwards run: out of memory (a size in the scene too large for this machine?)";
    } catch (const std::exception& x) {
        text = "edwards run: " + edwards::printable(x.what());
    }
    if (say) std::fprintf(stderr, "%s\n", text.c_str());
    edwards::end_ranks_unless_agreed(e, code);
    return code;
}

void add_run_command(CLI::App& app, edwards::RunOptions& opt, std::string& scene) {
    CLI::App* run = app.add_subcommand("run", "Run a protocol scene file (TOML)");
    run->add_option("scene", scene, "Scene file, e.g. protocols/prepare.toml")->required();
    auto* out = run->add_option("--out,-o", opt.out_dir, "Output directory (summary.json, run.h5)");
    static std::string resume_dir;
    auto* resume = run->add_option("--resume", resume_dir,
                                   "Continue the interrupted run in this directory (same scene and options)");
    out->excludes(resume);
    resume->excludes(out);
    run->add_flag("--overwrite", opt.overwrite, "Replace an existing summary.json (or checkpoint) in --out");
    run->add_option("--set", opt.overrides, "Override a scene key: --set prepare.n=200 (repeatable)");
    run->add_option("--seed", opt.seed, "Random seed (overrides the scene's `seed`)")
        ->check(seed_check());
    run->add_flag("--quiet,-q", opt.quiet, "No progress line on stderr");
    run->callback([&opt, &scene, out, resume] {
        if (!*out && !*resume) {
            std::fprintf(stderr, "edwards run: --out DIR (or --resume DIR) is required\n");
            throw CLI::RuntimeError(2);
        }
        if (*resume) {
            opt.out_dir = resume_dir;
            opt.resume = true;
        }
        edwards::install_stop_handlers();
        try {
            edwards::run_scene(scene, opt);
        } catch (...) {
            throw CLI::RuntimeError(run_error(scene, opt));
        }
    });
}

}  // namespace

int main(int argc, char** argv) {
    std::optional<edwards::RanksSession> ranks;  // MPI for the whole process (a no-op without it)
    try {
        ranks.emplace(argc, argv);
    } catch (const edwards::InputError& e) {
        std::fprintf(stderr, "edwards: %s\n", edwards::printable(e.what()).c_str());
        return 2;
    }
    CLI::App app{"edwards: statistical mechanics of jammed granular matter"};
    app.set_version_flag("--version",
                         std::string("edwards ") + edwards::version + " (git " + edwards::git_hash + ")");
    app.require_subcommand(1);
    edwards::RunOptions run_options;
    std::string scene;
    add_run_command(app, run_options, scene);
    add_eval_command(app);
    add_analyze_command(app);
    add_plot_command(app);
    if (const std::string problem = command_problem(argc, argv, {"run", "eval", "analyze", "plot"}); !problem.empty()) {
        std::fprintf(stderr, "%s\n", problem.c_str());
        return 2;
    }
    if (edwards::rank_count() > 1 && argc >= 2 && std::string(argv[1]) != "run") {
        // Only `run` divides its work; another command would run whole on every rank, into the same files.
        if (edwards::is_root_rank())
            std::fprintf(stderr, "edwards: only `edwards run` runs on several ranks (mpirun -np %d); run '%s' "
                         "without mpirun\n", edwards::rank_count(), edwards::printable(argv[1]).c_str());
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {
        return e.get_exit_code();  // from a command: message already printed
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);  // prints help, version or the usage error
        return code == 0 ? 0 : 2;      // bad command line: an input error
    } catch (const std::exception& e) {  // anything a command did not catch: never an abort
        std::fprintf(stderr, "edwards: internal error: %s\n", edwards::printable(e.what()).c_str());
        return 1;
    }
    return 0;
}
