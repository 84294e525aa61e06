// Diffusion D, mobility chi and the effective temperature T_eff = D / chi of a forced tracer set.
//
// Estimator (PHYSICS.md section 3; seed paper, "Experiments"). For tracers under a constant force F
// along z, at each lag t (log-spaced, 1 sample to max_lag), averaged over tracers and all time
// origins t0:
//     <dz>(t)                  = chi F t + b_1        (drift; chi F is the drift velocity v)
//     <dz^2>(t) - <dz>^2       = 2 D t + b_2          (connected mean-square displacement)
//     <dz^2>_c(t)              = 2 T_eff <dz>(t) / F + b_3   (Einstein relation, parametric in t)
// D, v and T_eff_parametric are slopes of least-squares straight lines through the lags of one fit
// window [t_first, t_last]. The intercepts b absorb what happens before the window (a cage plateau,
// a ballistic start; the position noise of a tracking camera adds 2 sigma^2 to b_2), so only the
// slope of the linear regime counts. chi = v / F, T_eff = D / chi = D F / v.
//
// Why unweighted: the lags are log-spaced, so each decade of the window weighs the same. Inverse-
// variance weights (variance ~ t^3 for a diffusive walk) would make D several times more precise
// for pure drift-diffusion, but they put nearly all weight on the first lags of the window, where
// a cage transient too weak to be detected still biases D (tried on a walk plus a cage of variance
// 50 D dt relaxing in 20 samples: D 60% high weighted, within 2% unweighted). Robustness first;
// the long-time slope is what the seed measures.
//
// Fit window (automatic, reported in FitWindow). t_last = max_lag. For a curve y(t) and a lag t_a,
// compare the chords s1 over [t_a, 2 t_a] and s2 over [2 t_a, 4 t_a] (lags nearest to those):
// the curve is linear from t_a on when
//     |s1 - s2| <= max(linearity_z * sigma, linearity_rel_tol * |s2|),
// sigma the bootstrap error of s1 - s2. The onset is the first such t_a (ascending); the window
// starts one margin later, at window_margin * t_a (default 2: one octave, against curvature below the
// noise at t_a), at the later onset of <dz^2>_c and (for F != 0) <dz>, and at t_last / 4 at the
// latest (if no onset is found before that, linear = false). Scanning upward and stopping at the
// first pass keeps false alarms cheap: a chance failure moves the start by an octave, not to the end.
// ResponseOptions::fit_window fixes the window by hand.
//
// Errors: bootstrap over tracers (BootstrapOptions, fixed seed). Every time origin is used for the
// estimates; the correlations this creates (overlapping windows, the same tracer at every lag)
// stay inside a bootstrap unit, because a unit is a whole tracer: each replicate resamples tracers,
// recomputes all curves and refits them over the same window. The spread of D, v, chi, T_eff and
// T_eff_parametric over the replicates is their one-sigma error (times sqrt(n/(n-1))). This
// assumes units independent of each other: tracers that are not (the tracers of one simulation
// box move collectively) should share a unit (TrajectorySet::unit, e.g. the replica); a set of few
// units can use time_blocks > 1 (stretches of trajectories as units, see DisplacementOptions), at
// the price of slightly optimistic errors. Units that are time blocks of a few replicas do not see how
// much the replicas differ from each other (their volumes, say): estimate_replica_response
// (ReplicaError.hpp) widens the errors to the replicas' spread. With n units an error is itself
// uncertain by about 1/sqrt(2(n-1)) (16% for 20 tracers), so a 95% interval is
// +- t_quantile_95(n) * error (2.09 for 20 tracers), not 1.96.
#pragma once
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/analysis/Displacement.hpp"

namespace edwards {

struct ResponseOptions {
    /// Largest lag as a fraction of the median tracer span (used when max_lag == 0). A tenth leaves
    /// >= 10 independent windows per tracer at the largest lag; the error of D grows as its root.
    double max_lag_fraction = 0.1;
    /// The largest lag must reach at least this many samples (fewer lags leave no fit window).
    static constexpr std::size_t min_largest_lag = 8;
    /// The fewest samples per trajectory the automatic lag choice accepts (max_lag == 0, no window).
    std::size_t min_samples() const {
        return static_cast<std::size_t>(std::ceil(static_cast<double>(min_largest_lag) / max_lag_fraction));
    }
    /// Largest lag [samples]; 0: from max_lag_fraction. At least 8.
    std::size_t max_lag = 0;
    std::size_t lags_per_decade = 20;
    /// Bootstrap units per tracer (1: whole tracers); see DisplacementOptions::time_blocks.
    std::size_t time_blocks = 1;
    double linearity_z = 2.0;         ///< adjacent octave chords within this many sigma agree
    double linearity_rel_tol = 0.01;  ///< ... or within this fraction of the later one
    double window_margin = 2.0;       ///< the window starts at this multiple of the onset lag (>= 1)
    /// {first, last} lag of the fit window [samples]; empty: automatic (see the file comment).
    std::vector<std::size_t> fit_window;
    /// Lags [samples] of the displacement distributions; empty: first, middle (geometric), last lag
    /// of the fit window.
    std::vector<std::size_t> distribution_lags;
    std::size_t histogram_bins = 40;
    double histogram_range = 5.0;
    BootstrapOptions bootstrap;
};

/// The fit window and how it was chosen.
struct FitWindow {
    std::size_t first_lag = 0, last_lag = 0;  ///< [samples]
    double t_first = NAN, t_last = NAN;       ///< [time]
    std::size_t n_points = 0;                 ///< lags of the curves inside the window
    std::size_t start_msd_lag = 0;            ///< window start from <dz^2>_c (margin included) [samples]
    std::size_t start_mean_lag = 0;           ///< window start from <dz> [samples] (0 when F = 0)
    bool automatic = true;
    bool linear = true;  ///< false: no linear regime found (see the file comment)
};

/// A bootstrapped number: value, one-sigma error and the 95% percentile interval of the replicates.
struct BootstrapValue {
    double value = NAN, error = NAN, ci_low = NAN, ci_high = NAN;
};

/// Everything estimate_response() measures for one tracer set and one force.
/// Units: [length], [time] of the TrajectorySet, [force] of F; [mass] = [force][time]^2/[length].
struct ResponseEstimate {
    double F = 0;     ///< force on each tracer along +z [force]
    double dt = NAN;  ///< sampling interval [time]
    std::size_t n_tracers = 0, n_units = 0;
    double n_samples = 0;             ///< valid (non-missing) samples over all tracers
    BootstrapValue D;                 ///< diffusion coefficient [length^2/time]
    BootstrapValue drift_velocity;    ///< v = chi F [length/time]
    BootstrapValue chi;               ///< mobility v / F [time/mass] (= [length/(force time)]); NaN if F = 0
    BootstrapValue T_eff;             ///< D / chi [force length = energy]; NaN if F = 0
    BootstrapValue T_eff_parametric;  ///< half the slope of <dz^2>_c versus <dz>/F [energy]; NaN if F = 0
    double msd_intercept = NAN;       ///< b_2 of the D fit [length^2]
    double mean_intercept = NAN;      ///< b_1 of the v fit [length]
    FitWindow window;
    LagCurves curves;  ///< the curves with errors (no replicates)
    std::vector<DisplacementDistribution> distributions;
    BootstrapOptions bootstrap;  ///< as used
    std::size_t time_blocks = 1;
};

/// Estimate D, chi, T_eff (two ways) and the displacement statistics of one tracer set under the
/// force F along +z (F = 0: an unforced set, D only). Call it per tracer set, species and F value.
/// Throws InputError for an invalid set or options, fewer than 2 tracers, trajectories too short for
/// 8 lags, or a non-finite F.
ResponseEstimate estimate_response(const TrajectorySet& z, double F, const ResponseOptions& options = {});

/// Unit names written by to_json (defaults: SI, as for lab data; the shear protocol passes reduced ones).
struct ResponseUnits {
    std::string length = "m", time = "s", force = "N";
    std::string diffusion = "m^2/s", velocity = "m/s", mobility = "s/kg", energy = "J";
};

/// Flat keys D, D_err, chi, chi_err, T_eff, T_eff_err, T_eff_parametric, T_eff_parametric_err,
/// drift_velocity(_err), F, n_tracers with a "units" map naming the unit of each, "ci95" (percentile
/// intervals), "fit_window", "kurtosis" (per distribution lag), "curves", "distributions",
/// "bootstrap" and "method". NaN values (chi when F = 0) are written as null by write_summary.
nlohmann::json to_json(const ResponseEstimate& r, const ResponseUnits& units = {});

/// Weighted mean of independent measurements and the chi-square test that they agree.
struct Consistency {
    double mean = NAN, error = NAN;  ///< inverse-variance weighted mean and its error
    double chi2 = NAN;               ///< sum ((x - mean) / err)^2
    std::size_t dof = 0;             ///< measurements - 1
    double p_value = NAN;            ///< P(chi2' >= chi2); small: the measurements disagree
};
/// Measurements with a non-finite value or error <= 0 are skipped.
Consistency consistency(std::span<const double> values, std::span<const double> errors);

/// Linear-response check over several forces (seed: chi independent of F as F -> 0; D not
/// affected by F). Unforced estimates (F = 0) enter the D test only.
struct LinearResponseCheck {
    std::vector<double> F, chi, chi_err, D, D_err, T_eff, T_eff_err;  ///< per forced estimate
    Consistency chi_constant;                                         ///< chi(F) agrees with one value
    Consistency D_constant;  ///< D(F) agrees with one value (all estimates, F = 0 included)
    Consistency T_eff_constant;
    /// chi = chi0 + slope F, weighted least squares (needs >= 3 forces; NaN otherwise).
    double chi0 = NAN, chi0_err = NAN, chi_slope = NAN, chi_slope_err = NAN;
    /// chi_constant.p_value >= alpha and, with >= 3 forces, |chi_slope| <= 2 chi_slope_err.
    bool linear = false;
};
LinearResponseCheck check_linear_response(std::span<const ResponseEstimate> estimates, double alpha = 0.05);
nlohmann::json to_json(const LinearResponseCheck& c, const ResponseUnits& units = {});

}  // namespace edwards
