// All-origin displacement sums per bootstrap unit, lag curves and displacement distributions.
#include "edwards/analysis/Displacement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "edwards/core/Error.hpp"

namespace edwards {

void TrajectorySet::validate() const {
    if (!(dt > 0) || !std::isfinite(dt))
        throw InputError(fmt::format("TrajectorySet: dt must be a finite number > 0, got {}", dt));
    if (!z.empty() && !views.empty())
        throw InputError(fmt::format("TrajectorySet: {} trajectories held and {} views; give one kind", z.size(),
                                     views.size()));
    const std::size_t n_tracers = size();
    if (!begin.empty() && begin.size() != n_tracers)
        throw InputError(
            fmt::format("TrajectorySet: begin has {} entries for {} tracers", begin.size(), n_tracers));
    if (!end.empty() && end.size() != n_tracers)
        throw InputError(
            fmt::format("TrajectorySet: end has {} entries for {} tracers", end.size(), n_tracers));
    if (!unit.empty()) {
        if (unit.size() != n_tracers)
            throw InputError(
                fmt::format("TrajectorySet: unit has {} entries for {} tracers", unit.size(), n_tracers));
        const std::size_t n = n_units();
        std::vector<bool> used(n, false);
        for (std::size_t u : unit) used[u] = true;
        for (std::size_t u = 0; u < n; ++u)
            if (!used[u])
                throw InputError(fmt::format(
                    "TrajectorySet: unit ids must be 0 .. {} with none unused; {} is unused", n - 1, u));
    }
    for (std::size_t i = 0; i < n_tracers; ++i) {
        const std::span<const double> zi = series(i);
        if (first(i) > last(i) || last(i) > zi.size())
            throw InputError(
                fmt::format("TrajectorySet: tracer {} has valid range [{}, {}) outside its {} samples", i,
                            first(i), last(i), zi.size()));
        for (std::size_t k = first(i); k < last(i); ++k)
            if (std::isinf(zi[k]))
                throw InputError(fmt::format("TrajectorySet: tracer {} sample {} is infinite", i, k));
    }
}

std::size_t TrajectorySet::n_units() const {
    if (unit.empty()) return size();
    std::size_t n = 0;
    for (std::size_t u : unit) n = std::max(n, u + 1);
    return n;
}

std::vector<std::size_t> geometric_lags(std::size_t max_lag, std::size_t per_decade) {
    if (max_lag < 1) throw InputError("geometric_lags: max_lag must be >= 1, got 0");
    if (per_decade < 1) throw InputError("geometric_lags: per_decade must be >= 1, got 0");
    std::vector<std::size_t> lags;
    for (std::size_t k = 0;; ++k) {
        const double v = std::pow(10.0, static_cast<double>(k) / static_cast<double>(per_decade));
        const auto lag = static_cast<std::size_t>(std::llround(v));
        if (lag > max_lag) break;
        if (lags.empty() || lag != lags.back()) lags.push_back(lag);
    }
    if (lags.back() != max_lag) lags.push_back(max_lag);
    return lags;
}

DisplacementSums::DisplacementSums(const TrajectorySet& set, std::vector<std::size_t> lags, int max_power,
                                   std::size_t time_blocks, std::vector<double> shift)
    : m_lags(std::move(lags)), m_shift(std::move(shift)), m_max_power(max_power), m_time_blocks(time_blocks) {
    if (time_blocks < 1) throw InputError("DisplacementSums: time_blocks must be >= 1, got 0");
    if (max_power < 1 || max_power > 4)
        throw InputError(fmt::format("DisplacementSums: max_power must be in [1, 4], got {}", max_power));
    for (std::size_t lag : m_lags)
        if (lag == 0) throw InputError("DisplacementSums: lags must be >= 1 sample, got 0");
    if (m_shift.empty()) m_shift.assign(m_lags.size(), 0.0);
    if (m_shift.size() != m_lags.size())
        throw InputError(
            fmt::format("DisplacementSums: {} shifts for {} lags", m_shift.size(), m_lags.size()));
    m_n_units = set.n_units() * time_blocks;
    const std::size_t stride = static_cast<std::size_t>(max_power + 1);
    m_sums.assign(m_n_units * m_lags.size() * stride, 0.0);
    for (std::size_t i = 0; i < set.size(); ++i) {
        const std::span<const double> z = set.series(i);
        const std::size_t b0 = set.first(i), b1 = set.last(i), n = b1 - b0;
        for (std::size_t l = 0; l < m_lags.size(); ++l) {
            const std::size_t lag = m_lags[l];
            if (lag >= n) continue;
            const double s = m_shift[l];
            for (std::size_t t0 = b0; t0 + lag < b1; ++t0) {
                const double d = z[t0 + lag] - z[t0] - s;
                if (std::isnan(d)) continue;  // a missing sample at either end
                const std::size_t block = (t0 - b0) * time_blocks / n;
                double* S = &m_sums[((set.unit_of(i) * time_blocks + block) * m_lags.size() + l) * stride];
                double dp = 1.0;
                for (int p = 0; p <= max_power; ++p) {
                    S[p] += dp;
                    dp *= d;
                }
            }
        }
    }
}

void DisplacementSums::pooled(std::span<const std::size_t> counts, std::size_t l,
                              std::span<double> out) const {
    const std::size_t stride = static_cast<std::size_t>(m_max_power + 1);
    std::fill(out.begin(), out.end(), 0.0);
    for (std::size_t u = 0; u < m_n_units; ++u) {
        if (counts[u] == 0) continue;
        const double c = static_cast<double>(counts[u]);
        const double* S = &m_sums[(u * m_lags.size() + l) * stride];
        for (std::size_t p = 0; p < stride; ++p) out[p] += c * S[p];
    }
}

namespace {

void check_inputs(const TrajectorySet& set, const std::vector<std::size_t>& lags,
                  const DisplacementOptions& o, const char* who) {
    set.validate();
    if (lags.empty()) throw InputError(fmt::format("{}: no lags given", who));
    if (o.time_blocks < 1) throw InputError(fmt::format("{}: time_blocks must be >= 1, got 0", who));
    if (set.n_units() * o.time_blocks < 2)
        throw InputError(
            fmt::format("{}: at least 2 bootstrap units are needed, got {} unit(s) x {} time block(s)", who,
                        set.n_units(), o.time_blocks));
    if (o.bootstrap.n_replicates < 2)
        throw InputError(
            fmt::format("{}: bootstrap.n_replicates must be >= 2, got {}", who, o.bootstrap.n_replicates));
}

/// Mean displacement at each lag over all data (the shift for the central sums). Throws if a lag has no data.
std::vector<double> mean_displacements(const TrajectorySet& set, const std::vector<std::size_t>& lags,
                                       std::size_t time_blocks, const char* who) {
    const DisplacementSums first(set, lags, 1, time_blocks);
    const std::vector<std::size_t> all(first.n_units(), 1);
    std::vector<double> mean(lags.size());
    double S[2];
    for (std::size_t l = 0; l < lags.size(); ++l) {
        first.pooled(all, l, S);
        if (S[0] == 0)
            throw InputError(
                fmt::format("{}: no displacement at lag {} samples: the trajectories are too short "
                            "(or have too many missing samples) for it",
                            who, lags[l]));
        mean[l] = S[1] / S[0];
    }
    return mean;
}

/// Count, mean, variance, skewness and excess kurtosis of the displacements at lag index l.
struct Moments {
    double n, mean, m2, skew, kurt;
};

/// Central moments from power sums of (dz - shift) over the units weighted by `counts`: shift is the
/// full-sample mean, so a1 is small.
Moments moments(const DisplacementSums& sums, const std::vector<double>& shift,
                std::span<const std::size_t> counts, std::size_t l) {
    double S[5];
    sums.pooled(counts, l, S);
    Moments r{S[0], NAN, NAN, NAN, NAN};
    if (S[0] == 0) return r;
    const double a1 = S[1] / S[0], a2 = S[2] / S[0], a3 = S[3] / S[0], a4 = S[4] / S[0];
    const double m2 = a2 - a1 * a1;
    const double m3 = a3 - 3 * a1 * a2 + 2 * a1 * a1 * a1;
    const double m4 = a4 - 4 * a1 * a3 + 6 * a1 * a1 * a2 - 3 * a1 * a1 * a1 * a1;
    r.mean = shift[l] + a1;
    r.m2 = m2;
    if (m2 > 0) {
        r.skew = m3 / std::pow(m2, 1.5);
        r.kurt = m4 / (m2 * m2) - 3.0;
    }
    return r;
}

/// The histogram of u = (dz - mean) / sd at `lag` over [-R, R] in nb bins (density, the unit Gaussian at
/// the bin centres, the count outside); `n` displacements in all.
void fill_histogram(DisplacementDistribution& d, const TrajectorySet& set, std::size_t lag, double n,
                    double m2, std::size_t nb, double R) {
    const double width = 2 * R / static_cast<double>(nb);
    d.bin_edges.resize(nb + 1);
    for (std::size_t k = 0; k <= nb; ++k) d.bin_edges[k] = -R + width * static_cast<double>(k);
    d.gaussian.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) {
        const double u = -R + width * (static_cast<double>(k) + 0.5);
        d.gaussian[k] = std::exp(-0.5 * u * u) / std::sqrt(2 * std::numbers::pi);
    }
    std::vector<double> counts(nb, 0.0);
    const double sd = std::sqrt(m2);
    if (sd > 0) {
        for (std::size_t i = 0; i < set.size(); ++i) {
            const std::span<const double> z = set.series(i);
            for (std::size_t t0 = set.first(i); t0 + lag < set.last(i); ++t0) {
                const double u = (z[t0 + lag] - z[t0] - d.mean) / sd;
                if (std::isnan(u)) continue;
                const double k = std::floor((u + R) / width);
                if (k < 0 || k >= static_cast<double>(nb))
                    ++d.n_outside;
                else
                    counts[static_cast<std::size_t>(k)] += 1;
            }
        }
    }
    d.density.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) d.density[k] = n > 0 ? counts[k] / (n * width) : NAN;
}

}  // namespace

LagCurves displacement_curves(const TrajectorySet& set, const std::vector<std::size_t>& lags,
                              const DisplacementOptions& options) {
    check_inputs(set, lags, options, "displacement_curves");
    const std::size_t m = lags.size();
    const std::vector<double> shift =
        mean_displacements(set, lags, options.time_blocks, "displacement_curves");
    const DisplacementSums sums(set, lags, 2, options.time_blocks, shift);

    // Statistic of a resample: [mean (m), connected msd (m), raw msd (m)].
    auto statistic = [&](const Resample& r) {
        std::vector<double> v(3 * m, NAN);
        double S[3];
        for (std::size_t l = 0; l < m; ++l) {
            sums.pooled(r.counts, l, S);
            if (S[0] == 0) continue;
            const double a1 = S[1] / S[0], a2 = S[2] / S[0], s = shift[l];
            v[l] = s + a1;
            v[m + l] = a2 - a1 * a1;
            v[2 * m + l] = a2 + 2 * s * a1 + s * s;
        }
        return v;
    };
    const BootstrapVectorResult b = bootstrap_vector(sums.n_units(), statistic, options.bootstrap);

    LagCurves c;
    c.n_units = sums.n_units();
    c.lags = lags;
    c.t.resize(m);
    c.n_displacements.assign(m, 0.0);
    c.n_tracers.assign(m, 0);
    for (std::size_t l = 0; l < m; ++l) {
        c.t[l] = static_cast<double>(lags[l]) * set.dt;
        for (std::size_t u = 0; u < sums.n_units(); ++u) c.n_displacements[l] += sums.sum(u, l, 0);
        for (std::size_t i = 0; i < set.size(); ++i) c.n_tracers[l] += set.span(i) > lags[l] ? 1 : 0;
    }
    auto part = [&](const std::vector<double>& v, std::size_t k) {
        return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(k * m),
                                   v.begin() + static_cast<std::ptrdiff_t>((k + 1) * m));
    };
    c.mean = part(b.estimate, 0);
    c.mean_err = part(b.error, 0);
    c.msd_connected = part(b.estimate, 1);
    c.msd_connected_err = part(b.error, 1);
    c.msd = part(b.estimate, 2);
    c.msd_err = part(b.error, 2);
    if (options.keep_replicates) {
        c.mean_replicates.reserve(b.replicates.size());
        c.msd_connected_replicates.reserve(b.replicates.size());
        for (const auto& rep : b.replicates) {
            c.mean_replicates.push_back(part(rep, 0));
            c.msd_connected_replicates.push_back(part(rep, 1));
        }
    }
    return c;
}

std::vector<DisplacementDistribution> displacement_distributions(const TrajectorySet& set,
                                                                 const std::vector<std::size_t>& lags,
                                                                 const DisplacementOptions& options) {
    check_inputs(set, lags, options, "displacement_distributions");
    if (options.histogram_bins < 1 || !(options.histogram_range > 0))
        throw InputError(
            fmt::format("displacement_distributions: need histogram_bins >= 1 and histogram_range > 0, "
                        "got {} and {}",
                        options.histogram_bins, options.histogram_range));
    const std::size_t m = lags.size();
    const std::vector<double> shift =
        mean_displacements(set, lags, options.time_blocks, "displacement_distributions");
    const DisplacementSums sums(set, lags, 4, options.time_blocks, shift);

    auto statistic = [&](const Resample& r) {
        std::vector<double> v(2 * m);
        for (std::size_t l = 0; l < m; ++l) {
            const Moments mo = moments(sums, shift, r.counts, l);
            v[l] = mo.skew;
            v[m + l] = mo.kurt;
        }
        return v;
    };
    const BootstrapVectorResult b = bootstrap_vector(sums.n_units(), statistic, options.bootstrap);

    const std::vector<std::size_t> all(sums.n_units(), 1);
    std::vector<DisplacementDistribution> out(m);
    for (std::size_t l = 0; l < m; ++l) {
        DisplacementDistribution& d = out[l];
        const Moments mo = moments(sums, shift, all, l);
        d.lag = lags[l];
        d.t = static_cast<double>(lags[l]) * set.dt;
        d.n_displacements = static_cast<std::size_t>(mo.n);
        d.mean = mo.mean;
        d.variance = mo.m2;
        for (std::size_t i = 0; i < set.size(); ++i) d.n_windows += set.span(i) / lags[l];
        const double nw = static_cast<double>(std::max<std::size_t>(d.n_windows, 1));
        d.skewness = b.estimate[l];
        d.skewness_err = std::max(b.error[l], std::sqrt(4.0 / nw));
        d.excess_kurtosis = b.estimate[m + l];
        d.excess_kurtosis_err = std::max(b.error[m + l], std::sqrt(16.0 / nw));
        fill_histogram(d, set, lags[l], mo.n, mo.m2, options.histogram_bins, options.histogram_range);
    }
    return out;
}

}  // namespace edwards
