// `edwards analyze tracers`, library half: lab tracer trajectories (CSV, SI) to D, chi and T_eff in
// summary.json.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <utility>

#include "edwards/analysis/Bootstrap.hpp"

namespace edwards {

/// Force on a tracer of diameter d [m] and density rho_tracer [kg/m^3] in a density-matched
/// background of density rho_background [kg/m^3] under gravity g [m/s^2] (magnitude):
///     F = (rho_background - rho_tracer) V g,  V = pi d^3 / 6   [N].
/// Sign: along +z with z pointing up (against gravity). F > 0 for a tracer lighter than the
/// background (nylon 1.12 g/cm^3 in acrylic 1.19: it rises), F < 0 for a heavier one (delrin 1.36).
double buoyant_force(double d, double rho_tracer, double rho_background, double g);

/// Everything `edwards analyze tracers` takes (the flag of each field in brackets).
struct TracerAnalysisOptions {
    std::filesystem::path csv;        ///< FILE.csv: columns particle, t (or frame), z [m, up]; optional x, y
    std::filesystem::path out_dir;    ///< [--out] DIR for summary.json
    double tracer_diameter = NAN;     ///< [--tracer-diameter] d > 0 [m]
    double tracer_density = NAN;      ///< [--tracer-density] rho_t > 0 [kg/m^3]
    double background_density = NAN;  ///< [--background-density] rho_a > 0 [kg/m^3]
    double gravity = NAN;             ///< [--gravity] g >= 0 [m/s^2] (0: F = 0, D only)
    std::optional<double> frame_interval;  ///< [--frame-interval] > 0 [s]; required with a frame column
    std::size_t min_samples = 16;          ///< [--min-samples] fewest rows per particle (>= 2)
    std::optional<double>
        max_lag;  ///< [--max-lag] largest lag > 0 [s] (default: a tenth of the median track)
    std::optional<std::pair<double, double>>
        fit_window;                           ///< [--fit-window] T1 T2 [s], 0 < T1 < T2 (default: automatic)
    std::size_t bootstrap_replicates = 1000;  ///< [--bootstrap] in [100, 1e6]
    std::uint64_t seed = BootstrapOptions{}.seed;  ///< [--seed] of the bootstrap
    bool overwrite = false;                        ///< [--overwrite] replace an existing DIR/summary.json
};

/// Check the options (InputError naming the flag and the allowed range, e.g. "--tracer-diameter
/// must be a finite number > 0 m, got -1"), refuse an existing DIR/summary.json without overwrite
/// (nothing is written then), read the CSV (read_tracer_csv), run estimate_response with
/// F = buoyant_force(...), write DIR/summary.json atomically and print a short table to `out`.
/// Returns the summary: flat D, D_err, chi, chi_err, T_eff, T_eff_err, T_eff_parametric,
/// T_eff_parametric_err, F, n_tracers with a "units" map, "kurtosis", "fit_window", "gaussian",
/// "input", "warnings", curves and distributions (to_json(ResponseEstimate)).
nlohmann::json analyze_tracers(const TracerAnalysisOptions& options, std::ostream& out);

}  // namespace edwards
