// The `edwards` command line: a thin layer over the library.
#include <cstdint>
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "AnalyzeCommand.hpp"
#include "EvalCommand.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Stop.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/protocol/Run.hpp"

namespace {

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
        ->check(CLI::Range(std::uint64_t{0}, std::uint64_t{INT64_MAX}));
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
        } catch (const edwards::Interrupted& e) {
            std::fprintf(stderr, "\nedwards run: %s\ncontinue with: edwards run %s --resume %s (and the same --set/--seed)\n", e.what(),
                         scene.c_str(), opt.out_dir.string().c_str());
            const int sig = edwards::stop_signal();
            throw CLI::RuntimeError(sig > 0 ? 128 + sig : 130);
        } catch (const edwards::InputError& e) {
            std::fprintf(stderr, "edwards run: %s\n", e.what());
            throw CLI::RuntimeError(2);
        } catch (const edwards::PhysicsError& e) {
            std::fprintf(stderr, "edwards run: simulation stopped: %s\n", e.what());
            throw CLI::RuntimeError(3);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "edwards run: %s\n", e.what());
            throw CLI::RuntimeError(1);
        }
    });
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"edwards: statistical mechanics of jammed granular matter"};
    app.set_version_flag("--version", std::string(edwards::version) + " (" + edwards::git_hash + ")");
    app.require_subcommand(1);
    edwards::RunOptions run_options;
    std::string scene;
    add_run_command(app, run_options, scene);
    add_eval_command(app);
    add_analyze_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {
        return e.get_exit_code();  // from a command: message already printed
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);  // prints help, version or the usage error
        return code == 0 ? 0 : 2;      // bad command line: an input error
    }
    return 0;
}
