// Tracer trajectories and their displacement statistics at lag t: <dz>(t), <dz^2>(t), distributions.
#pragma once
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "edwards/analysis/Bootstrap.hpp"

namespace edwards {

/// Trajectories z[i][k] of a set of tracers along one axis (z: the force axis), sampled every dt.
///
/// Positions are unwrapped (no periodic jumps). Tracer i is valid on samples [begin[i], end[i]) of
/// its own vector (begin/end empty: the whole vector), so tracers of unequal length (lab data) and
/// a dense matrix with unused parts (simulation) are both direct. A NaN sample is a missing frame
/// (a tracer lost for a while): displacements with a NaN end are skipped. Units are the caller's:
/// z in a length unit, dt in a time unit; the statistics come out in those units.
///
/// The set holds its trajectories (z) or refers to the caller's (views: a simulation's records are
/// estimated in place, without a copy of every series; the caller's storage must outlive the set);
/// one of the two is empty. series(i) is tracer i's trajectory either way.
struct TrajectorySet {
    double dt = 1.0;                     ///< sampling interval [time]
    std::vector<std::vector<double>> z;  ///< z[i][k]: position of tracer i at sample k [length]
    std::vector<std::span<const double>> views;  ///< or: views[i][k], not owned (z empty)
    std::vector<std::size_t> begin;      ///< optional: first valid sample of each tracer
    std::vector<std::size_t> end;        ///< optional: one past the last valid sample
    /// Optional: the bootstrap unit of each tracer (0 .. n_units-1, each used). Empty: every tracer
    /// is its own unit. Tracers that are not independent of each other (the tracers of one
    /// simulation box, say) share a unit so that they are resampled together (e.g. unit = replica).
    std::vector<std::size_t> unit;

    std::size_t size() const { return views.empty() ? z.size() : views.size(); }
    /// Tracer i's trajectory: z[i], or views[i] for a set of views.
    std::span<const double> series(std::size_t i) const { return views.empty() ? std::span<const double>(z[i]) : views[i]; }
    std::size_t first(std::size_t i) const { return begin.empty() ? 0 : begin[i]; }
    std::size_t last(std::size_t i) const { return end.empty() ? series(i).size() : end[i]; }
    /// Samples in the valid range of tracer i (missing ones included).
    std::size_t span(std::size_t i) const { return last(i) - first(i); }
    std::size_t unit_of(std::size_t i) const { return unit.empty() ? i : unit[i]; }
    /// Bootstrap units (tracers, or distinct `unit` values).
    std::size_t n_units() const;
    /// Throws InputError ("TrajectorySet: ...") unless dt > 0 is finite, z or views is empty,
    /// begin/end/unit are empty or one per tracer with begin <= end <= series(i).size(), the unit ids are 0 .. n-1 with none
    /// unused, and every sample is finite or NaN (no inf).
    void validate() const;
};

/// About `per_decade` lags per decade from 1 to max_lag samples (rounded, duplicates removed,
/// max_lag always included), ascending. The log spacing keeps the cost of all-origin averages at
/// O(samples x log(max_lag)) and samples short and long times alike.
std::vector<std::size_t> geometric_lags(std::size_t max_lag, std::size_t per_decade = 20);

/// Per-unit power sums S_p = sum (dz - shift)^p, p = 0..max_power (p = 0 counts displacements), at
/// each lag, over every time origin. A unit is one TrajectorySet unit (a tracer, or a group of
/// tracers) when time_blocks = 1, or one of time_blocks consecutive, equal stretches of the valid
/// spans of its tracers, assigned by the time origin t0; unit u = set.unit_of(i) * time_blocks + b. Pooled
/// sums of any resample of units are weighted sums of these, which makes a bootstrap over units cost O(units
/// x lags) per replicate instead of a pass over the data.
class DisplacementSums {
public:
    /// `shift[l]` (empty: 0) is subtracted from every displacement at lag l before the powers are
    /// taken; pass the mean displacement to keep central moments free of cancellation when the
    /// drift is large compared with the spread. Throws InputError for time_blocks < 1, a lag of 0,
    /// max_power outside [1, 4] or a shift of the wrong size.
    DisplacementSums(const TrajectorySet& set, std::vector<std::size_t> lags, int max_power,
                     std::size_t time_blocks = 1, std::vector<double> shift = {});

    std::size_t n_units() const { return m_n_units; }
    std::size_t n_lags() const { return m_lags.size(); }
    int max_power() const { return m_max_power; }
    std::size_t time_blocks() const { return m_time_blocks; }
    const std::vector<std::size_t>& lags() const { return m_lags; }
    const std::vector<double>& shift() const { return m_shift; }
    /// S_p of unit u at lag index l.
    double sum(std::size_t u, std::size_t l, int p) const {
        return m_sums[(u * m_lags.size() + l) * static_cast<std::size_t>(m_max_power + 1) +
                      static_cast<std::size_t>(p)];
    }
    /// Pooled S_0..S_max_power at lag index l of the resample with multiplicities `counts`
    /// (one per unit) into `out` (size max_power + 1).
    void pooled(std::span<const std::size_t> counts, std::size_t l, std::span<double> out) const;

private:
    std::vector<std::size_t> m_lags;
    std::vector<double> m_shift;
    int m_max_power = 2;
    std::size_t m_time_blocks = 1;
    std::size_t m_n_units = 0;
    std::vector<double> m_sums;
};

/// How displacement statistics are bootstrapped and histogrammed.
struct DisplacementOptions {
    /// Bootstrap units per tracer: 1 resamples whole tracers (every correlation between time
    /// origins and lags inside a tracer is kept); k > 1 resamples k consecutive stretches of each
    /// tracer, for sets with few tracers (adjacent stretches share the windows that straddle
    /// their boundary, a fraction ~ lag / stretch: keep stretches >= 4 x the largest lag).
    std::size_t time_blocks = 1;
    BootstrapOptions bootstrap;
    /// Keep the bootstrap replicates of the curves in LagCurves (for fits done afterwards).
    bool keep_replicates = false;
    std::size_t histogram_bins = 40;  ///< bins of a displacement distribution
    double histogram_range = 5.0;     ///< histogram over u in [-range, range], u = (dz - <dz>) / sd
};

/// <dz>(t) and the mean-square displacements at each lag, averaged over tracers and time origins
/// (pooled: every displacement z(t0 + t) - z(t0) of every tracer counts once), with bootstrap errors
/// over units. "Connected" is <dz^2> - <dz>^2 with both averages over tracers and origins.
struct LagCurves {
    std::vector<std::size_t> lags;        ///< lag [samples]
    std::vector<double> t;                ///< lag x dt [time]
    std::vector<double> n_displacements;  ///< displacements pooled at each lag (tracers x origins)
    std::vector<std::size_t> n_tracers;   ///< tracers whose valid span is longer than the lag
    std::vector<double> mean, mean_err;   ///< <dz>(t) [length]
    std::vector<double> msd, msd_err;     ///< <dz^2>(t) [length^2]
    std::vector<double> msd_connected, msd_connected_err;  ///< <dz^2> - <dz>^2 [length^2]
    /// With keep_replicates: [replicate][lag] values of mean and msd_connected.
    std::vector<std::vector<double>> mean_replicates, msd_connected_replicates;
    std::size_t n_units = 0;
};

/// Throws InputError for an invalid set, fewer than 2 units or lags the set is too short for
/// (every lag must have at least one displacement).
LagCurves displacement_curves(const TrajectorySet& set, const std::vector<std::size_t>& lags,
                              const DisplacementOptions& options = {});

/// The distribution of z(t0 + t) - z(t0) at one lag (pooled over tracers and origins).
struct DisplacementDistribution {
    std::size_t lag = 0;              ///< [samples]
    double t = NAN;                   ///< [time]
    std::size_t n_displacements = 0;  ///< all origins
    std::size_t n_windows = 0;        ///< non-overlapping windows, sum over tracers of floor(span / lag)
    double mean = NAN;                ///< [length]
    double variance = NAN;            ///< central, 1/N [length^2]
    /// Skewness m3 / m2^(3/2) and excess kurtosis m4 / m2^2 - 3 (Gaussian: 0 and 0). Their errors
    /// are the larger of the bootstrap error and the Gaussian-null error of the all-origin
    /// estimate, sqrt(4 / n_windows) and sqrt(16 / n_windows): two thirds of the variance 6/N and
    /// 24/N of N independent samples, the same gain as all origins give the mean-square
    /// displacement (checked on Gaussian walks). Why the floor: a fourth moment bootstrapped over
    /// ~20 tracers has errors that scatter with the value (small for a chance platykurtic sample),
    /// most at lags where each tracer holds few independent windows.
    double skewness = NAN, skewness_err = NAN;
    double excess_kurtosis = NAN, excess_kurtosis_err = NAN;
    std::vector<double> bin_edges;  ///< in u = (dz - mean) / sqrt(variance)
    std::vector<double> density;    ///< probability density of u per bin (integrates to the fraction inside)
    std::vector<double> gaussian;   ///< standard normal density at the bin centres, for comparison
    std::size_t n_outside = 0;      ///< displacements with |u| beyond the histogram range
};

/// Moments (errors: bootstrap over units, as for the curves) and histograms at each lag.
std::vector<DisplacementDistribution> displacement_distributions(const TrajectorySet& set,
                                                                 const std::vector<std::size_t>& lags,
                                                                 const DisplacementOptions& options = {});

}  // namespace edwards
