// S(E) from binned state counts, a weighted polynomial fit, and X_E = 1/S' with a bootstrap band.
#include "edwards/enumerate/EntropyCurve.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "edwards/analysis/Bootstrap.hpp"

namespace edwards {

namespace {

struct Fit {
    bool ok = false;
    int degree = 0;
    double lo = 0, hi = 0;
    Eigen::VectorXd c;  ///< coefficients in u = (E - mid) / half
    double mid = 0, half = 1;
    double slope(double E) const {  // dS/dE
        const double u = (E - mid) / half;
        double d = 0;
        for (int k = 1; k <= degree; ++k) d += k * c[k] * std::pow(u, k - 1);
        return d / half;
    }
};

/// Bin contents (states, weights) for multiplicities `mult` of the states.
void fill_bins(const std::vector<double>& E, const std::vector<double>& w, const std::vector<std::size_t>& mult,
               const std::vector<double>& edges, std::vector<std::size_t>& states, std::vector<double>& sigma) {
    const std::size_t nb = edges.size() - 1;
    states.assign(nb, 0);
    sigma.assign(nb, 0.0);
    for (std::size_t s = 0; s < E.size(); ++s) {
        if (mult[s] == 0) continue;
        std::size_t k = static_cast<std::size_t>(
            std::upper_bound(edges.begin(), edges.end(), E[s]) - edges.begin());
        k = std::clamp<std::size_t>(k, 1, nb) - 1;
        states[k] += mult[s];
        sigma[k] += double(mult[s]) * w[s];
    }
}

Fit fit_bins(const std::vector<double>& edges, const std::vector<std::size_t>& states,
             const std::vector<double>& sigma, std::size_t min_states) {
    std::vector<double> x, y, wt;
    for (std::size_t k = 0; k + 1 < edges.size(); ++k)
        if (states[k] >= min_states && sigma[k] > 0) {
            x.push_back(0.5 * (edges[k] + edges[k + 1]));
            y.push_back(std::log(sigma[k]));
            wt.push_back(double(states[k]));
        }
    Fit f;
    if (x.size() < 2) return f;
    f.degree = x.size() >= 3 ? 2 : 1;
    f.lo = x.front();
    f.hi = x.back();
    f.mid = 0.5 * (f.lo + f.hi);
    f.half = std::max(0.5 * (f.hi - f.lo), 1e-300);
    const auto n = static_cast<Eigen::Index>(x.size());
    Eigen::MatrixXd A(n, f.degree + 1);
    Eigen::VectorXd b(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double u = (x[i] - f.mid) / f.half, s = std::sqrt(wt[i]);
        for (int k = 0; k <= f.degree; ++k) A(i, k) = s * std::pow(u, k);
        b[i] = s * y[i];
    }
    f.c = A.colPivHouseholderQr().solve(b);
    f.ok = true;
    return f;
}

double percentile(std::vector<double> v, double q) {
    v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !std::isfinite(a); }), v.end());
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    const double pos = q * double(v.size() - 1);
    const auto i = static_cast<std::size_t>(pos);
    const double f = pos - double(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

EntropyCurve entropy_curve(const std::vector<double>& E, const std::vector<double>& weight,
                           const EntropyCurveParams& prm) {
    EntropyCurve c;
    if (E.empty()) return c;
    const double lo = *std::min_element(E.begin(), E.end()), hi = *std::max_element(E.begin(), E.end());
    std::size_t nb = prm.bins ? prm.bins
                              : std::max<std::size_t>(3, static_cast<std::size_t>(std::ceil(std::sqrt(double(E.size())))));
    const double width = hi > lo ? (hi - lo) / double(nb) : 1.0;
    for (std::size_t k = 0; k <= nb; ++k) c.edges.push_back(lo + width * double(k));
    c.edges.back() = hi > lo ? hi : lo + width;
    const std::vector<std::size_t> once(E.size(), 1);
    fill_bins(E, weight, once, c.edges, c.states, c.sigma);
    for (std::size_t k = 0; k < nb; ++k) {
        c.S.push_back(c.sigma[k] > 0 ? std::log(c.sigma[k]) : NAN);
        if (c.states[k] < prm.min_states_per_bin) c.sparse_bins.push_back(k);
    }
    const Fit f = fit_bins(c.edges, c.states, c.sigma, prm.min_states_per_bin);
    if (!f.ok) return c;
    c.fitted = true;
    c.degree = f.degree;
    c.fit_E_lo = f.lo;
    c.fit_E_hi = f.hi;
    const std::size_t ng = std::max<std::size_t>(prm.grid_points, 2);
    for (std::size_t g = 0; g < ng; ++g) {
        const double e = f.lo + (f.hi - f.lo) * double(g) / double(ng - 1);
        c.E_grid.push_back(e);
        c.X_E.push_back(1.0 / f.slope(e));
    }
    std::vector<std::vector<double>> boot(ng);
    if (prm.n_bootstrap >= 2) {
        Resampler rs(E.size(), prm.seed);
        std::vector<std::size_t> st;
        std::vector<double> sg;
        for (std::size_t b = 0; b < prm.n_bootstrap; ++b) {
            fill_bins(E, weight, rs.next().counts, c.edges, st, sg);
            const Fit fb = fit_bins(c.edges, st, sg, prm.min_states_per_bin);
            for (std::size_t g = 0; g < ng; ++g) boot[g].push_back(fb.ok ? fb.slope(c.E_grid[g]) : NAN);
        }
    }
    // The band of S' inverted: where it contains 0, X_E is unbounded (NaN, written as null).
    for (std::size_t g = 0; g < ng; ++g) {
        const double s_lo = percentile(boot[g], 0.16), s_hi = percentile(boot[g], 0.84);
        const bool bounded = (s_lo > 0 && s_hi > 0) || (s_lo < 0 && s_hi < 0);
        c.X_E_lo.push_back(bounded ? 1.0 / s_hi : NAN);
        c.X_E_hi.push_back(bounded ? 1.0 / s_lo : NAN);
    }
    return c;
}

}  // namespace edwards
