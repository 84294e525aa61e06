// Lab tracer analysis: flags checked, CSV read, response estimated, summary.json written, table printed.
#include "edwards/analysis/TracerAnalysis.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include <numbers>

#include "edwards/analysis/Response.hpp"
#include "edwards/analysis/TracerCsv.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/io/Summary.hpp"

namespace edwards {

double buoyant_force(double d, double rho_tracer, double rho_background, double g) {
    const double V = std::numbers::pi * d * d * d / 6.0;
    return (rho_background - rho_tracer) * V * g;
}

namespace {

void require(bool ok, const char* flag, const char* range, double got) {
    if (!ok) throw InputError(fmt::format("{} must be {}, got {}", flag, range, got));
}

void validate(const TracerAnalysisOptions& o) {
    if (o.csv.empty()) throw InputError("FILE.csv is required");
    if (o.out_dir.empty()) throw InputError("--out DIR is required");
    auto positive = [](double x) { return std::isfinite(x) && x > 0; };
    require(positive(o.tracer_diameter), "--tracer-diameter", "a finite number > 0 m", o.tracer_diameter);
    require(positive(o.tracer_density), "--tracer-density", "a finite number > 0 kg/m^3", o.tracer_density);
    require(positive(o.background_density), "--background-density", "a finite number > 0 kg/m^3",
            o.background_density);
    require(std::isfinite(o.gravity) && o.gravity >= 0, "--gravity",
            "a finite number >= 0 m/s^2 (its magnitude)", o.gravity);
    if (o.frame_interval)
        require(positive(*o.frame_interval), "--frame-interval", "a finite number > 0 s", *o.frame_interval);
    if (o.max_lag) require(positive(*o.max_lag), "--max-lag", "a finite number > 0 s", *o.max_lag);
    if (o.fit_window) {
        const auto [a, b] = *o.fit_window;
        if (!(positive(a) && std::isfinite(b) && b > a))
            throw InputError(fmt::format("--fit-window T1 T2 must satisfy 0 < T1 < T2 (s), got {} {}", a, b));
    }
    if (o.min_samples < 2)
        throw InputError(fmt::format("--min-samples must be an integer >= 2, got {}", o.min_samples));
    // The replicates are kept in memory (about 150 MB per 1e5 at 15 lags): past 1e6 a typo, not a
    // wish for precision, and an out-of-memory abort instead of a message.
    if (o.bootstrap_replicates < 100 || o.bootstrap_replicates > 1'000'000)
        throw InputError(
            fmt::format("--bootstrap must be an integer in [100, 1000000], got {}", o.bootstrap_replicates));
}

std::string sci(double x, int digits = 3) {
    return std::isfinite(x) ? fmt::format("{:.{}e}", x, digits) : "-";
}

/// The response options of the flags: bootstrap, and the lag flags [s] in frames of dt.
ResponseOptions response_options(const TracerAnalysisOptions& o, double dt) {
    ResponseOptions ropt;
    ropt.bootstrap.n_replicates = o.bootstrap_replicates;
    ropt.bootstrap.seed = o.seed;
    if (o.max_lag) {
        ropt.max_lag = static_cast<std::size_t>(std::llround(*o.max_lag / dt));
        if (ropt.max_lag < 8)
            throw InputError(fmt::format("--max-lag {} s is {} frames of {} s; at least 8 are needed",
                                         *o.max_lag, ropt.max_lag, dt));
    }
    if (o.fit_window) {
        const auto lo = static_cast<std::size_t>(std::llround(o.fit_window->first / dt));
        const auto hi = static_cast<std::size_t>(std::llround(o.fit_window->second / dt));
        if (lo < 1 || hi <= lo)
            throw InputError(
                fmt::format("--fit-window {} {} s is [{}, {}] frames of {} s; need 1 <= T1/dt < T2/dt",
                            o.fit_window->first, o.fit_window->second, lo, hi, dt));
        ropt.fit_window = {lo, hi};
    }
    return ropt;
}

/// The "input" block of summary.json: the file, how it was read, the tracers and the flags.
nlohmann::json input_json(const TracerAnalysisOptions& o, const TracerCsvData& data) {
    const double dt = data.trajectories.dt;
    nlohmann::json tracers = nlohmann::json::array();
    for (std::size_t i = 0; i < data.ids.size(); ++i)
        tracers.push_back({{"particle", data.ids[i]},
                           {"rows", data.n_rows[i]},
                           {"lines", {data.first_line[i], data.last_line[i]}},
                           {"t_start", data.t_start[i]},
                           {"duration", static_cast<double>(data.trajectories.series(i).size() - 1) * dt}});
    return {{"file", o.csv.string()},
            {"rows", data.total_rows},
            {"particles", data.ids.size()},
            {"time_column", data.time_column},
            {"dt", dt},
            {"dt_source", data.dt_inferred ? "fitted to the times" : "--frame-interval"},
            {"missing_samples", data.missing_samples},
            {"has_xy", data.has_xy},
            {"ignored_columns", data.ignored_columns},
            {"tracer_diameter", o.tracer_diameter},
            {"tracer_density", o.tracer_density},
            {"background_density", o.background_density},
            {"gravity", o.gravity},
            {"tracers", tracers},
            {"units",
             {{"dt", "s"},
              {"tracer_diameter", "m"},
              {"tracer_density", "kg/m^3"},
              {"background_density", "kg/m^3"},
              {"gravity", "m/s^2"},
              {"t_start", "s"},
              {"duration", "s"}}}};
}

/// Gaussianity: |excess kurtosis| within z errors of 0 at every distribution lag, z the two-sided
/// 5% threshold shared between the lags (Bonferroni: 2.39 for 3 lags).
nlohmann::json gaussian_json(const ResponseEstimate& r) {
    const double z_gauss =
        gsl_cdf_ugaussian_Qinv(0.025 / static_cast<double>(std::max<std::size_t>(r.distributions.size(), 1)));
    bool gaussian = !r.distributions.empty();
    double worst = 0;
    for (const auto& d : r.distributions) {
        worst = std::max(worst, std::abs(d.excess_kurtosis) / d.excess_kurtosis_err);
        gaussian = gaussian && std::abs(d.excess_kurtosis) <= z_gauss * d.excess_kurtosis_err;
    }
    return {{"consistent", gaussian},
            {"largest_kurtosis_over_error", worst},
            {"threshold", z_gauss},
            {"test",
             "|excess kurtosis| <= threshold x error at every distribution lag (Gaussian: 0); "
             "threshold: two-sided 5% shared between the lags (Bonferroni)"}};
}

/// What the user should know before trusting the numbers (no force, no linear regime, drift not
/// resolved, chi < 0).
nlohmann::json warnings_json(double F, const ResponseEstimate& r) {
    nlohmann::json warnings = nlohmann::json::array();
    if (F == 0) warnings.push_back("F = 0 (equal densities or g = 0): D only; chi and T_eff are not defined");
    if (!r.window.linear)
        warnings.push_back(
            "no linear regime found before t_last/4: the fit window is the last factor 4 of lags; "
            "D and chi may be biased (check the curves, or set --fit-window)");
    if (F != 0 && std::abs(r.drift_velocity.value) < 2 * r.drift_velocity.error)
        warnings.push_back(
            "the drift chi F is not resolved (within 2 errors of 0): chi and T_eff are unreliable");
    if (F != 0 && r.chi.value < 0)
        warnings.push_back(
            "chi < 0: the tracers drift against F; check that z points up (F > 0 means upward for a "
            "tracer lighter than the background)");
    return warnings;
}

/// The table of the results, from the summary `s`.
void print_table(std::ostream& out, const TracerAnalysisOptions& o, const TracerCsvData& data,
                 const ResponseEstimate& r, double F, const nlohmann::json& s) {
    out << fmt::format("edwards analyze tracers: {}\n", o.csv.string());
    out << fmt::format("  {} tracers, {} rows, dt = {:g} s ({}), {} missing samples\n", r.n_tracers,
                       data.total_rows, data.trajectories.dt, s["input"]["dt_source"].get<std::string>(),
                       data.missing_samples);
    out << fmt::format("  F = (rho_background - rho_tracer) V g = {} N ({})\n", sci(F),
                       F > 0   ? "upward"
                       : F < 0 ? "downward"
                               : "none");
    out << fmt::format("  fit window {:g} s .. {:g} s ({}, {} lags)\n", r.window.t_first, r.window.t_last,
                       r.window.automatic ? "automatic" : "--fit-window", r.window.n_points);
    out << fmt::format("  {:<22} {:>11} {:>11}  {}\n", "quantity", "value", "error", "unit");
    auto row = [&](const char* name, const BootstrapValue& v, const char* unit) {
        out << fmt::format("  {:<22} {:>11} {:>11}  {}\n", name, sci(v.value), sci(v.error, 1), unit);
    };
    row("D", r.D, "m^2/s");
    row("chi", r.chi, "s/kg");
    row("drift chi F", r.drift_velocity, "m/s");
    row("T_eff = D/chi", r.T_eff, "J");
    row("T_eff (parametric)", r.T_eff_parametric, "J");
    for (const auto& d : r.distributions)
        out << fmt::format("  excess kurtosis at {:g} s: {:.3f} +- {:.3f} (Gaussian: 0)\n", d.t,
                           d.excess_kurtosis, d.excess_kurtosis_err);
    out << fmt::format("  displacements {} Gaussian\n",
                       s["gaussian"]["consistent"].get<bool>() ? "consistent with" : "NOT consistent with");
    for (const auto& w : s["warnings"]) out << "  warning: " << w.get<std::string>() << "\n";
    out << fmt::format("  wrote {}\n", (o.out_dir / "summary.json").string());
}

}  // namespace

nlohmann::json analyze_tracers(const TracerAnalysisOptions& o, std::ostream& out) {
    validate(o);
    if (std::filesystem::exists(o.out_dir / "summary.json") && !o.overwrite)
        throw InputError(
            fmt::format("'{}' already holds a summary.json; choose another --out or pass --overwrite "
                        "(nothing was written)",
                        o.out_dir.string()));

    // The output directory must be usable before the (possibly long) computation, not after it.
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec || !std::filesystem::is_directory(o.out_dir) || ::access(o.out_dir.c_str(), W_OK) != 0)
        throw InputError(fmt::format("--out: cannot write to the output directory '{}': {} (nothing was computed)",
                                     o.out_dir.string(),
                                     ec ? ec.message()
                                        : std::filesystem::is_directory(o.out_dir) ? "not writable"
                                                                                   : "a file of that name exists"));

    TracerCsvOptions copt;
    copt.frame_interval = o.frame_interval;
    copt.min_samples = o.min_samples;
    const TracerCsvData data = read_tracer_csv(o.csv, copt);

    const double F = buoyant_force(o.tracer_diameter, o.tracer_density, o.background_density, o.gravity);
    const double V = std::numbers::pi * std::pow(o.tracer_diameter, 3) / 6.0;
    const ResponseOptions ropt = response_options(o, data.trajectories.dt);
    ResponseEstimate r;
    try {
        r = estimate_response(data.trajectories, F, ropt);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", o.csv.string(), e.what()));
    }

    nlohmann::json s = to_json(r, ResponseUnits{});
    nlohmann::json& units = s["units"];
    s["V"] = V;
    units["V"] = "m^3";
    s["F_convention"] =
        "F = (rho_background - rho_tracer) V g, V = pi d^3/6, along +z pointing up: F > 0 for a "
        "tracer lighter than the background, which drifts up (chi > 0 when z points up)";
    s["command"] = "edwards analyze tracers";
    s["engine"] = {{"name", "edwards"}, {"version", version}, {"git_hash", git_hash}};
    s["input"] = input_json(o, data);
    s["gaussian"] = gaussian_json(r);
    s["warnings"] = warnings_json(F, r);
    write_summary(o.out_dir, s);
    print_table(out, o, data, r, F, s);
    return s;
}

}  // namespace edwards
