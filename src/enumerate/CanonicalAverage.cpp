// Canonical averages over enumerated states and their bootstrap over quenches.
#include "edwards/enumerate/CanonicalAverage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/core/Error.hpp"

namespace edwards {

double canonical_average(const std::vector<double>& E, const std::vector<double>& log_w, double X) {
    const double beta = std::isinf(X) ? 0.0 : 1.0 / X;
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < E.size(); ++s)
        if (log_w[s] > -std::numeric_limits<double>::infinity()) top = std::max(top, log_w[s] - beta * E[s]);
    if (!std::isfinite(top)) return NAN;
    double num = 0, den = 0;
    for (std::size_t s = 0; s < E.size(); ++s) {
        if (!(log_w[s] > -std::numeric_limits<double>::infinity())) continue;
        const double w = std::exp(log_w[s] - beta * E[s] - top);
        num += w * E[s];
        den += w;
    }
    return num / den;
}

std::vector<double> flat_log_weights(const EnumerationResult& r) {
    std::vector<double> w;
    for (const auto& s : r.states) w.push_back(std::log(s.flat_weight()));
    return w;
}
std::vector<double> basin_log_weights(const EnumerationResult& r) {
    std::vector<double> w;
    for (const auto& s : r.states) w.push_back(std::log(double(s.count)));
    return w;
}
double det_h_log_weight(const EnumeratedState& s) { return std::log(s.flat_weight()) - s.analysis.ln_det_H; }

std::vector<double> det_h_log_weights(const EnumerationResult& r) {
    std::vector<double> w;
    for (const auto& s : r.states) w.push_back(det_h_log_weight(s));
    return w;
}

std::vector<double> canonical_probabilities(const std::vector<double>& E, const std::vector<double>& log_w, double X) {
    constexpr double none = -std::numeric_limits<double>::infinity();
    double top = none, z = 0;
    for (std::size_t s = 0; s < E.size(); ++s) top = std::max(top, log_w[s] - E[s] / X);
    for (std::size_t s = 0; s < E.size(); ++s) z += log_w[s] > none ? std::exp(log_w[s] - E[s] / X - top) : 0.0;
    std::vector<double> p;
    for (std::size_t s = 0; s < E.size(); ++s) p.push_back(log_w[s] > none ? std::exp(log_w[s] - E[s] / X - top) / z : 0.0);
    return p;
}

std::vector<double> measure_log_weights(const EnumerationResult& r, const std::string& measure) {
    if (measure == "flat") return flat_log_weights(r);
    if (measure == "raw") return det_h_log_weights(r);
    if (measure == "basin") return basin_log_weights(r);
    throw InputError("measure_log_weights: unknown measure '" + measure + "' (flat, raw or basin)");
}

void resampled_state_counts(const EnumerationResult& r, const Resample& resample, std::vector<double>& count) {
    count.assign(r.states.size(), 0.0);
    for (std::size_t q = 0; q < resample.counts.size(); ++q)
        if (r.outcome[q] >= 0) count[static_cast<std::size_t>(r.outcome[q])] += double(resample.counts[q]);
}

namespace {
double stdev(const std::vector<double>& x) {
    std::size_t n = 0;
    double m = 0;
    for (double v : x)
        if (std::isfinite(v)) m += v, ++n;
    if (n < 2) return NAN;
    m /= double(n);
    double s2 = 0;
    for (double v : x)
        if (std::isfinite(v)) s2 += (v - m) * (v - m);
    return std::sqrt(s2 / double(n - 1));
}
}  // namespace

std::vector<CanonicalPoint> canonical_table(const EnumerationResult& r, const std::vector<double>& X,
                                            std::size_t n_bootstrap, std::uint64_t seed) {
    std::vector<double> E;
    for (const auto& s : r.states) E.push_back(s.analysis.E);
    const std::vector<double> lf = flat_log_weights(r), lb = basin_log_weights(r), ld = det_h_log_weights(r);
    std::vector<CanonicalPoint> table(X.size());
    for (std::size_t k = 0; k < X.size(); ++k) {
        table[k].X = X[k];
        table[k].E_flat = canonical_average(E, lf, X[k]);
        table[k].E_basin = canonical_average(E, lb, X[k]);
        table[k].E_detH = canonical_average(E, ld, X[k]);
    }
    if (n_bootstrap < 2 || r.outcome.empty() || r.states.empty()) {
        for (auto& p : table) p.E_flat_err = p.E_basin_err = p.E_detH_err = NAN;
        return table;
    }
    std::vector<std::vector<double>> bf(X.size()), bb(X.size()), bd(X.size());
    Resampler rs(r.outcome.size(), seed);
    std::vector<double> count(r.states.size());
    std::vector<double> mf(r.states.size()), mb(r.states.size()), md(r.states.size());
    const double minus_inf = -std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < n_bootstrap; ++b) {
        resampled_state_counts(r, rs.next(), count);
        for (std::size_t i = 0; i < count.size(); ++i) {
            const bool present = count[i] > 0;
            mf[i] = present ? lf[i] : minus_inf;
            md[i] = present ? ld[i] : minus_inf;
            mb[i] = present ? std::log(count[i]) : minus_inf;
        }
        for (std::size_t k = 0; k < X.size(); ++k) {
            bf[k].push_back(canonical_average(E, mf, X[k]));
            bb[k].push_back(canonical_average(E, mb, X[k]));
            bd[k].push_back(canonical_average(E, md, X[k]));
        }
    }
    for (std::size_t k = 0; k < X.size(); ++k) {
        table[k].E_flat_err = stdev(bf[k]);
        table[k].E_basin_err = stdev(bb[k]);
        table[k].E_detH_err = stdev(bd[k]);
    }
    return table;
}

}  // namespace edwards
