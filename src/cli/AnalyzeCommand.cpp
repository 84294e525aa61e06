// `edwards analyze tracers`: flags to TracerAnalysisOptions (numbers checked here, the rest in the library).
#include "AnalyzeCommand.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "edwards/analysis/TracerAnalysis.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Printable.hpp"

namespace {

using edwards::InputError;

/// Command-line text as given; numbers are parsed in the callback so that a bad value is an
/// InputError like any other (message prefix, exit code 2), not a CLI11 error.
struct AnalyzeArgs {
    std::string csv, out;
    std::string diameter, tracer_density, background_density, gravity;
    std::string frame_interval, min_samples, max_lag, bootstrap, seed;
    std::vector<std::string> fit_window;
    bool overwrite = false;
};

double parse_number(const char* flag, const std::string& text, const char* unit) {
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (first != last && *first == '+') ++first;
    double x = 0;
    const auto [ptr, ec] = std::from_chars(first, last, x);
    if (text.empty() || ec != std::errc() || ptr != last || !std::isfinite(x))
        throw InputError(fmt::format("{} must be a finite number [{}], got '{}'", flag, unit, text));
    return x;
}

std::uint64_t parse_count(const char* flag, const std::string& text) {
    std::uint64_t n = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (text.empty() || ec != std::errc() || ptr != text.data() + text.size())
        throw InputError(fmt::format("{} must be a non-negative integer, got '{}'", flag, text));
    return n;
}

edwards::TracerAnalysisOptions to_options(const AnalyzeArgs& a) {
    edwards::TracerAnalysisOptions o;
    if (a.csv.empty()) throw InputError("FILE.csv is required (columns particle, t or frame, z)");
    o.csv = a.csv;
    auto required = [](const std::string& text, const char* flag, const char* unit) {
        if (text.empty()) throw InputError(fmt::format("{} {} is required", flag, unit));
        return parse_number(flag, text, unit);
    };
    o.tracer_diameter = required(a.diameter, "--tracer-diameter", "M");
    o.tracer_density = required(a.tracer_density, "--tracer-density", "KG_M3");
    o.background_density = required(a.background_density, "--background-density", "KG_M3");
    o.gravity = required(a.gravity, "--gravity", "M_S2");
    if (a.out.empty()) throw InputError("--out DIR is required");
    o.out_dir = a.out;
    if (!a.frame_interval.empty()) o.frame_interval = parse_number("--frame-interval", a.frame_interval, "s");
    if (!a.min_samples.empty()) o.min_samples = parse_count("--min-samples", a.min_samples);
    if (!a.max_lag.empty()) o.max_lag = parse_number("--max-lag", a.max_lag, "s");
    if (!a.fit_window.empty()) {
        if (a.fit_window.size() != 2)
            throw InputError(
                fmt::format("--fit-window takes two times T1 T2 [s], got {}", a.fit_window.size()));
        o.fit_window = std::pair{parse_number("--fit-window", a.fit_window[0], "s"),
                                 parse_number("--fit-window", a.fit_window[1], "s")};
    }
    if (!a.bootstrap.empty()) o.bootstrap_replicates = parse_count("--bootstrap", a.bootstrap);
    if (!a.seed.empty()) o.seed = parse_count("--seed", a.seed);
    o.overwrite = a.overwrite;
    return o;
}

}  // namespace

void add_analyze_command(CLI::App& app) { add_analyze_command(app, std::cout, std::cerr); }

void add_analyze_command(CLI::App& app, std::ostream& out, std::ostream& err) {
    auto args = std::make_shared<AnalyzeArgs>();
    CLI::App* analyze = app.add_subcommand("analyze", "Measurements on external data");
    analyze->require_subcommand(1);
    CLI::App* cmd = analyze->add_subcommand(
        "tracers",
        "D, chi and T_eff = D/chi of lab tracer trajectories (CSV, SI units; summary.json in --out)");
    cmd->add_option("file", args->csv, "CSV with columns particle,t,z (optional x,y; frame instead of t)")
        ->type_name("FILE.csv");
    cmd->add_option("--tracer-diameter", args->diameter, "Tracer diameter d [m]")->type_name("M");
    cmd->add_option("--tracer-density", args->tracer_density, "Tracer density [kg/m^3]")->type_name("KG_M3");
    cmd->add_option("--background-density", args->background_density, "Background (packing) density [kg/m^3]")
        ->type_name("KG_M3");
    cmd->add_option("--gravity", args->gravity, "Gravitational acceleration, magnitude [m/s^2]")
        ->type_name("M_S2");
    cmd->add_option("--out,-o", args->out, "Output directory (summary.json)")->type_name("DIR");
    cmd->add_option("--frame-interval", args->frame_interval,
                    "Sampling interval [s] (required with a frame column)")
        ->type_name("S");
    cmd->add_option("--min-samples", args->min_samples, "Fewest rows per particle (default 16)")
        ->type_name("N");
    cmd->add_option("--max-lag", args->max_lag, "Largest lag [s] (default: a tenth of the median track)")
        ->type_name("S");
    cmd->add_option("--fit-window", args->fit_window, "Fit window T1 T2 [s] (default: automatic)")
        ->expected(2)
        ->type_name("S");
    cmd->add_option("--bootstrap", args->bootstrap, "Bootstrap replicates (default 1000)")->type_name("N");
    cmd->add_option("--seed", args->seed, "Bootstrap seed")->type_name("N");
    cmd->add_flag("--overwrite", args->overwrite, "Replace an existing summary.json in --out");
    cmd->callback([args, &out, &err] {
        try {
            edwards::analyze_tracers(to_options(*args), out);
        } catch (const InputError& e) {
            err << "edwards analyze tracers: " << edwards::printable(e.what()) << "\n";
            throw CLI::RuntimeError(2);
        } catch (const edwards::PhysicsError& e) {
            err << "edwards analyze tracers: " << edwards::printable(e.what()) << "\n";
            throw CLI::RuntimeError(3);
        } catch (const std::system_error& e) {
            err << "edwards analyze tracers: cannot write the summary: " << edwards::printable(e.what()) << "\n";
            throw CLI::RuntimeError(1);
        } catch (const std::bad_alloc&) {
            err << "edwards analyze tracers: out of memory (too many rows, lags or --bootstrap replicates for "
                   "this machine?)\n";
            throw CLI::RuntimeError(1);
        } catch (const std::exception& e) {  // as run and eval: a message and exit 1, never an abort
            err << "edwards analyze tracers: internal error: " << edwards::printable(e.what()) << "\n";
            throw CLI::RuntimeError(1);
        }
    });
}
