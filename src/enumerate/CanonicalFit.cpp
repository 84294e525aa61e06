// The chi-squared test of quenched-state frequencies against a canonical prediction over counted states.
#include "edwards/enumerate/CanonicalFit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <gsl/gsl_cdf.h>

namespace edwards {

CanonicalFitTest canonical_fit_test(const EnumerationResult& r, const std::vector<double>& log_w, double X,
                                    const std::vector<double>& energies, double rel_tol) {
    CanonicalFitTest t;
    const std::size_t S = r.states.size();
    t.observed.assign(S, 0);
    t.expected.assign(S, 0.0);
    if (S == 0 || !(X > 0)) return t;
    std::vector<std::size_t> order(S);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return r.states[a].analysis.E < r.states[b].analysis.E; });
    for (double E : energies) {
        std::size_t best = S;
        double gap = std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < S; ++s) {
            const double d = std::abs(r.states[s].analysis.E - E);
            if (d < gap) gap = d, best = s;
        }
        if (gap <= rel_tol * std::abs(E))
            ++t.observed[best], ++t.matched;
        else
            ++t.unmatched;
    }
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < S; ++s) top = std::max(top, log_w[s] - r.states[s].analysis.E / X);
    double z = 0;
    for (std::size_t s = 0; s < S; ++s) z += std::exp(log_w[s] - r.states[s].analysis.E / X - top);
    for (std::size_t s = 0; s < S; ++s)
        t.expected[s] = double(t.matched) * std::exp(log_w[s] - r.states[s].analysis.E / X - top) / z;
    // Bins in energy order, each expecting >= 5.
    std::vector<double> bin_o, bin_e;
    double o = 0, e = 0;
    for (std::size_t s : order) {
        o += double(t.observed[s]);
        e += t.expected[s];
        if (e >= 5) bin_o.push_back(o), bin_e.push_back(e), o = e = 0;
    }
    if (e > 0 || o > 0) {
        if (bin_e.empty())
            bin_o.push_back(o), bin_e.push_back(e);
        else
            bin_o.back() += o, bin_e.back() += e;
    }
    t.bins = bin_e.size();
    t.dof = static_cast<int>(t.bins) - 2;
    if (t.dof < 1) return t;
    t.chi2 = 0;
    for (std::size_t b = 0; b < t.bins; ++b) t.chi2 += (bin_o[b] - bin_e[b]) * (bin_o[b] - bin_e[b]) / bin_e[b];
    t.p_value = gsl_cdf_chisq_Q(t.chi2, t.dof);
    return t;
}

}  // namespace edwards
