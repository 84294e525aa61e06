// D, chi and T_eff from lag curves: automatic fit window, weighted fits, bootstrap errors over tracers; the
// linear-response check over forces. Their JSON views are in ResponseJson.cpp.
#include "edwards/analysis/Response.hpp"

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>

#include <algorithm>
#include <utility>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

/// Least-squares straight line y = c0 + c1 x through points [a, b]; NaN if degenerate or non-finite.
std::pair<double, double> line_fit(const std::vector<double>& x, const std::vector<double>& y, std::size_t a,
                                   std::size_t b) {
    const std::size_t n = b - a + 1;
    for (std::size_t k = a; k <= b; ++k)
        if (!std::isfinite(x[k]) || !std::isfinite(y[k])) return {NAN, NAN};
    double c0, c1, cov00, cov01, cov11, sumsq;
    if (gsl_fit_linear(&x[a], 1, &y[a], 1, n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq) != 0)
        return {NAN, NAN};
    return {c0, c1};
}

std::size_t nearest_lag_index(const std::vector<std::size_t>& lags, double target) {
    std::size_t best = 0;
    double dist = INFINITY;
    for (std::size_t k = 0; k < lags.size(); ++k) {
        const double d = std::abs(std::log(static_cast<double>(lags[k]) / target));
        if (d < dist) {
            dist = d;
            best = k;
        }
    }
    return best;
}

/// Onset index of the linear regime of a curve (the octave rule of Response.hpp) and whether one
/// was found; `cap` is the largest index allowed for the window start.
std::pair<std::size_t, bool> linear_onset(const std::vector<std::size_t>& lags, const std::vector<double>& y,
                                          const std::vector<std::vector<double>>& reps, std::size_t n_units,
                                          std::size_t cap, const ResponseOptions& o) {
    const std::size_t last = lags.size() - 1;
    auto chord = [&](const std::vector<double>& v, std::size_t a, std::size_t b) {
        return (v[b] - v[a]) / static_cast<double>(lags[b] - lags[a]);
    };
    std::vector<double> diff(reps.size());
    for (std::size_t a = 0; a < last && 4 * lags[a] <= lags[last]; ++a) {
        const std::size_t p = std::max(nearest_lag_index(lags, 2.0 * static_cast<double>(lags[a])), a + 1);
        const std::size_t q =
            std::min(std::max(nearest_lag_index(lags, 4.0 * static_cast<double>(lags[a])), p + 1), last);
        const double s2 = chord(y, p, q);
        const double d = chord(y, a, p) - s2;
        for (std::size_t b = 0; b < reps.size(); ++b) diff[b] = chord(reps[b], a, p) - chord(reps[b], p, q);
        const double sigma = summarize_replicates(d, diff, n_units, o.bootstrap).error;
        const double tol =
            std::max(std::isfinite(sigma) ? o.linearity_z * sigma : 0.0, o.linearity_rel_tol * std::abs(s2));
        if (std::abs(d) <= tol) {
            const std::size_t start = nearest_lag_index(lags, o.window_margin * static_cast<double>(lags[a]));
            if (start > cap) break;
            return {std::max(start, a), true};
        }
    }
    return {cap, false};
}

BootstrapValue make_value(const BootstrapResult& r) { return {r.estimate, r.error, r.ci_low, r.ci_high}; }

void check_inputs(const TrajectorySet& z, double F, const ResponseOptions& o) {
    z.validate();
    if (!std::isfinite(F)) throw InputError(fmt::format("estimate_response: F must be finite, got {}", F));
    if (z.size() < 2)
        throw InputError(fmt::format("estimate_response: at least 2 tracers are needed, got {}", z.size()));
    if (z.n_units() * o.time_blocks < 2)
        throw InputError(
            fmt::format("estimate_response: at least 2 bootstrap units are needed, got {} unit(s) x {} "
                        "time block(s)",
                        z.n_units(), o.time_blocks));
    if (!(o.max_lag_fraction > 0 && o.max_lag_fraction <= 1))
        throw InputError(
            fmt::format("estimate_response: max_lag_fraction must be in (0, 1], got {}", o.max_lag_fraction));
    if (!(o.linearity_z > 0) || !(o.linearity_rel_tol >= 0) || !(o.window_margin >= 1))
        throw InputError(
            fmt::format("estimate_response: need linearity_z > 0, linearity_rel_tol >= 0 and "
                        "window_margin >= 1, got {}, {} and {}",
                        o.linearity_z, o.linearity_rel_tol, o.window_margin));
    if (!o.fit_window.empty() && o.fit_window.size() != 2)
        throw InputError(
            fmt::format("estimate_response: fit_window must be {{first, last}} lags, got {} values",
                        o.fit_window.size()));
}

/// The tracers' spans [samples] in ascending order and the count of valid samples.
struct Spans {
    std::vector<std::size_t> sorted;
    double n_samples = 0;
    std::size_t median() const { return sorted[sorted.size() / 2]; }
    std::size_t longest() const { return sorted.back(); }
};

Spans tracer_spans(const TrajectorySet& z) {
    Spans s;
    for (std::size_t i = 0; i < z.size(); ++i) {
        s.sorted.push_back(z.span(i));
        for (std::size_t k = z.first(i); k < z.last(i); ++k) s.n_samples += std::isnan(z.series(i)[k]) ? 0 : 1;
    }
    std::sort(s.sorted.begin(), s.sorted.end());
    return s;
}

/// The largest lag [samples]: max_lag, or max_lag_fraction of the median span, at least the end of
/// a fixed fit window; at least 8 and below the longest span.
std::size_t largest_lag(const Spans& spans, const ResponseOptions& o) {
    const std::size_t median_span = spans.median();
    std::size_t max_lag = o.max_lag;
    if (max_lag == 0)
        max_lag = static_cast<std::size_t>(std::floor(o.max_lag_fraction * static_cast<double>(median_span)));
    if (!o.fit_window.empty()) max_lag = std::max(max_lag, o.fit_window[1]);
    if (max_lag < ResponseOptions::min_largest_lag || max_lag >= spans.longest())
        throw InputError(
            fmt::format("estimate_response: the trajectories are too short: the median tracer spans {} "
                        "samples, which gives "
                        "a largest lag of {} samples (at least {} are needed, below the longest span {})",
                        median_span, max_lag, ResponseOptions::min_largest_lag, spans.longest()));
    return max_lag;
}

DisplacementOptions displacement_options(const ResponseOptions& o) {
    DisplacementOptions dopt;
    dopt.time_blocks = o.time_blocks;
    dopt.bootstrap = o.bootstrap;
    dopt.keep_replicates = true;
    dopt.histogram_bins = o.histogram_bins;
    dopt.histogram_range = o.histogram_range;
    return dopt;
}

/// The fit window [a, b] (lag indices) found by the octave rule on <dz^2>_c and, when forced, <dz>;
/// `w` receives the starts and whether the curves were found linear.
std::pair<std::size_t, std::size_t> automatic_window(const std::vector<std::size_t>& lags,
                                                     const LagCurves& curves, bool forced,
                                                     const ResponseOptions& o, FitWindow& w) {
    const std::size_t b = lags.size() - 1;
    std::size_t cap = 0;  // the window starts at t_last / 4 at the latest
    for (std::size_t k = 0; k < lags.size(); ++k)
        if (4 * lags[k] <= lags[b]) cap = k;
    const auto [on_msd, lin_msd] =
        linear_onset(lags, curves.msd_connected, curves.msd_connected_replicates, curves.n_units, cap, o);
    w.start_msd_lag = lags[on_msd];
    w.linear = lin_msd;
    std::size_t a = on_msd;
    if (forced) {
        const auto [on_mean, lin_mean] =
            linear_onset(lags, curves.mean, curves.mean_replicates, curves.n_units, cap, o);
        w.start_mean_lag = lags[on_mean];
        w.linear = w.linear && lin_mean;
        a = std::max(a, on_mean);
    }
    return {a, b};
}

/// The fit window [a, b] (lag indices) of the lags inside the fixed fit_window; at least 3 lags.
std::pair<std::size_t, std::size_t> fixed_window(const std::vector<std::size_t>& lags,
                                                 const ResponseOptions& o) {
    const std::size_t lo = o.fit_window[0], hi = o.fit_window[1];
    if (lo < 1 || hi <= lo)
        throw InputError(fmt::format(
            "estimate_response: fit_window must satisfy 1 <= first < last, got [{}, {}]", lo, hi));
    std::size_t a = lags.size(), b = lags.size() - 1;
    for (std::size_t k = 0; k < lags.size(); ++k)
        if (lags[k] >= lo && lags[k] <= hi) {
            if (a == lags.size()) a = k;
            b = k;
        }
    if (a == lags.size() || b < a + 2)
        throw InputError(
            fmt::format("estimate_response: fit_window [{}, {}] holds fewer than 3 lags", lo, hi));
    return {a, b};
}

/// D, v, chi, T_eff and T_eff_parametric with their bootstrap errors: fits on the estimate and on
/// every replicate, over the same window [a, b].
void fit_response(ResponseEstimate& r, const LagCurves& curves, std::size_t a, std::size_t b,
                  const ResponseOptions& o) {
    const double F = r.F;
    const bool forced = F != 0;
    const std::size_t n_units = curves.n_units;
    struct Fits {
        double D, v, Tp, msd0, mean0;
    };
    auto fits = [&](const std::vector<double>& mean, const std::vector<double>& msd) {
        const auto [c0, c1] = line_fit(curves.t, msd, a, b);
        const auto [m0, m1] = line_fit(curves.t, mean, a, b);
        Fits f{0.5 * c1, m1, NAN, c0, m0};
        if (forced) {
            std::vector<double> x(mean.size());
            for (std::size_t k = 0; k < mean.size(); ++k) x[k] = mean[k] / F;
            f.Tp = 0.5 * line_fit(x, msd, a, b).second;
        }
        return f;
    };
    const Fits est = fits(curves.mean, curves.msd_connected);
    r.msd_intercept = est.msd0;
    r.mean_intercept = est.mean0;
    const std::size_t B = curves.mean_replicates.size();
    std::vector<double> D_rep(B), v_rep(B), chi_rep(B), T_rep(B), Tp_rep(B);
    for (std::size_t k = 0; k < B; ++k) {
        const Fits f = fits(curves.mean_replicates[k], curves.msd_connected_replicates[k]);
        D_rep[k] = f.D;
        v_rep[k] = f.v;
        chi_rep[k] = forced ? f.v / F : NAN;
        T_rep[k] = forced ? f.D * F / f.v : NAN;
        Tp_rep[k] = f.Tp;
    }
    r.D = make_value(summarize_replicates(est.D, D_rep, n_units, o.bootstrap));
    r.drift_velocity = make_value(summarize_replicates(est.v, v_rep, n_units, o.bootstrap));
    if (forced) {
        r.chi = make_value(summarize_replicates(est.v / F, chi_rep, n_units, o.bootstrap));
        // T_eff's error by the delta method over the replicates, T (1 + dD_k / D - dv_k / v): the SD of
        // the replicates' own ratios has the heavy tail of 1 / v_k where v is known to ~30% (a replicate
        // 3 sigma from v = 0 sends it far out; synthetic walks with chi_err / chi = 0.4: rms error 44x
        // the spread of the values). The percentile interval stays that of the ratios (they have no
        // such tail in their quantiles, and keep the ratio's asymmetry).
        const double T = est.D * F / est.v;
        std::vector<double> T_lin(B);
        for (std::size_t k = 0; k < B; ++k)
            T_lin[k] = T * (1.0 + (D_rep[k] - est.D) / est.D - (v_rep[k] - est.v) / est.v);
        const BootstrapResult ratios = summarize_replicates(T, T_rep, n_units, o.bootstrap);
        BootstrapResult delta = summarize_replicates(T, T_lin, n_units, o.bootstrap);
        delta.ci_low = ratios.ci_low;
        delta.ci_high = ratios.ci_high;
        r.T_eff = make_value(delta);
        r.T_eff_parametric = make_value(summarize_replicates(est.Tp, Tp_rep, n_units, o.bootstrap));
    }
}

/// Lags [samples] of the displacement distributions: distribution_lags, or the first, middle
/// (geometric) and last lag of the window; each in [1, longest span).
std::vector<std::size_t> distribution_lags(const std::vector<std::size_t>& lags, const FitWindow& w,
                                           std::size_t longest_span, const ResponseOptions& o) {
    std::vector<std::size_t> dlags = o.distribution_lags;
    if (dlags.empty()) {
        const double mid = std::sqrt(static_cast<double>(w.first_lag) * static_cast<double>(w.last_lag));
        dlags = {w.first_lag, lags[nearest_lag_index(lags, mid)], w.last_lag};
        dlags.erase(std::unique(dlags.begin(), dlags.end()), dlags.end());
    }
    for (std::size_t lag : dlags)
        if (lag < 1 || lag >= longest_span)
            throw InputError(
                fmt::format("estimate_response: distribution lag {} is outside [1, {})", lag, longest_span));
    return dlags;
}

}  // namespace

ResponseEstimate estimate_response(const TrajectorySet& z, double F, const ResponseOptions& o) {
    check_inputs(z, F, o);
    const Spans spans = tracer_spans(z);
    const std::vector<std::size_t> lags = geometric_lags(largest_lag(spans, o), o.lags_per_decade);
    const DisplacementOptions dopt = displacement_options(o);
    LagCurves curves = displacement_curves(z, lags, dopt);

    ResponseEstimate r;
    r.F = F;
    r.dt = z.dt;
    r.n_tracers = z.size();
    r.n_units = curves.n_units;
    r.n_samples = spans.n_samples;
    r.bootstrap = o.bootstrap;
    r.time_blocks = o.time_blocks;

    FitWindow& w = r.window;
    w.automatic = o.fit_window.empty();
    const auto [a, b] = w.automatic ? automatic_window(lags, curves, F != 0, o, w) : fixed_window(lags, o);
    w.first_lag = lags[a];
    w.last_lag = lags[b];
    w.t_first = curves.t[a];
    w.t_last = curves.t[b];
    w.n_points = b - a + 1;

    fit_response(r, curves, a, b, o);
    r.distributions = displacement_distributions(z, distribution_lags(lags, w, spans.longest(), o), dopt);

    curves.mean_replicates.clear();
    curves.msd_connected_replicates.clear();
    r.curves = std::move(curves);
    return r;
}

Consistency consistency(std::span<const double> values, std::span<const double> errors) {
    Consistency c;
    double sw = 0, swx = 0;
    std::vector<std::pair<double, double>> used;
    for (std::size_t k = 0; k < values.size() && k < errors.size(); ++k) {
        if (!std::isfinite(values[k]) || !std::isfinite(errors[k]) || !(errors[k] > 0)) continue;
        const double wk = 1.0 / (errors[k] * errors[k]);
        sw += wk;
        swx += wk * values[k];
        used.emplace_back(values[k], errors[k]);
    }
    if (used.empty()) return c;
    c.mean = swx / sw;
    c.error = 1.0 / std::sqrt(sw);
    c.dof = used.size() - 1;
    c.chi2 = 0;
    for (const auto& [x, e] : used) c.chi2 += (x - c.mean) * (x - c.mean) / (e * e);
    c.p_value = c.dof > 0 ? gsl_cdf_chisq_Q(c.chi2, static_cast<double>(c.dof)) : 1.0;
    return c;
}

LinearResponseCheck check_linear_response(std::span<const ResponseEstimate> estimates, double alpha) {
    LinearResponseCheck c;
    std::vector<double> D_all, D_all_err;
    for (const ResponseEstimate& e : estimates) {
        D_all.push_back(e.D.value);
        D_all_err.push_back(e.D.error);
        if (e.F == 0) continue;
        c.F.push_back(e.F);
        c.chi.push_back(e.chi.value);
        c.chi_err.push_back(e.chi.error);
        c.D.push_back(e.D.value);
        c.D_err.push_back(e.D.error);
        c.T_eff.push_back(e.T_eff.value);
        c.T_eff_err.push_back(e.T_eff.error);
    }
    c.chi_constant = consistency(c.chi, c.chi_err);
    c.D_constant = consistency(D_all, D_all_err);
    c.T_eff_constant = consistency(c.T_eff, c.T_eff_err);
    bool slope_ok = true;
    if (c.F.size() >= 3) {
        std::vector<double> wts(c.F.size());
        for (std::size_t k = 0; k < c.F.size(); ++k) wts[k] = 1.0 / (c.chi_err[k] * c.chi_err[k]);
        double c0, c1, cov00, cov01, cov11, chisq;
        if (gsl_fit_wlinear(c.F.data(), 1, wts.data(), 1, c.chi.data(), 1, c.F.size(), &c0, &c1, &cov00,
                            &cov01, &cov11, &chisq) == 0) {
            c.chi0 = c0;
            c.chi0_err = std::sqrt(cov00);
            c.chi_slope = c1;
            c.chi_slope_err = std::sqrt(cov11);
            slope_ok = std::abs(c1) <= 2 * c.chi_slope_err;
        }
    }
    c.linear = c.chi_constant.dof > 0 && c.chi_constant.p_value >= alpha && slope_ok;
    return c;
}

}  // namespace edwards
