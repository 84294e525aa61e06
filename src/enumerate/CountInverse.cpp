// X_E from a state count: the root of the canonical <E>_X = E_target per measure, bootstrapped over quenches.
#include "edwards/enumerate/CountInverse.hpp"

#include <cmath>
#include <limits>

#include "edwards/analysis/Bootstrap.hpp"
#include "edwards/enumerate/CanonicalAverage.hpp"

namespace edwards {

std::vector<CompactivityEstimate> invert_count(const EnumerationResult& r, const std::vector<EnergyTarget>& targets,
                                               double X_min, double X_max, std::size_t n_bootstrap,
                                               std::uint64_t seed) {
    std::vector<double> E;
    for (const auto& s : r.states) E.push_back(s.analysis.E);
    const char* names[] = {"flat", "raw", "basin"};
    const std::vector<std::vector<double>> log_w = {measure_log_weights(r, names[0]), measure_log_weights(r, names[1]),
                                                    measure_log_weights(r, names[2])};
    std::vector<CompactivityEstimate> out;
    for (const EnergyTarget& t : targets)
        for (const char* m : names) {
            CompactivityEstimate e;
            e.target = t.name;
            e.measure = m;
            e.E_target = t.E;
            e.E_target_err = t.E_err;
            e.X_min = X_min;
            e.X_max = X_max;
            out.push_back(e);
        }
    auto curve = [&E](const std::vector<double>& lw) {
        return std::function<double(double)>([&E, &lw](double X) { return canonical_average(E, lw, X); });
    };
    // Bootstrap over quenches: the states present in a resample keep their flat and 1/|det' H|
    // weights, the basin weights become the resample's counts.
    std::vector<std::vector<double>> reps(out.size());
    Resampler rs(r.outcome.size(), seed);
    const double minus_inf = -std::numeric_limits<double>::infinity();
    std::vector<double> count(r.states.size());
    std::vector<std::vector<double>> lw_b(3, std::vector<double>(r.states.size()));
    for (std::size_t b = 0; b < n_bootstrap && !r.states.empty(); ++b) {
        resampled_state_counts(r, rs.next(), count);
        for (std::size_t i = 0; i < count.size(); ++i) {
            const bool present = count[i] > 0;
            lw_b[0][i] = present ? log_w[0][i] : minus_inf;
            lw_b[1][i] = present ? log_w[1][i] : minus_inf;
            lw_b[2][i] = present ? std::log(count[i]) : minus_inf;
        }
        for (std::size_t i = 0; i < out.size(); ++i)
            reps[i].push_back(bracketed_root(curve(lw_b[i % 3]), out[i].E_target, X_min, X_max));
    }
    for (std::size_t i = 0; i < out.size(); ++i) {
        CompactivityEstimate& e = out[i];
        const auto c = curve(log_w[i % 3]);
        const double X = r.states.empty() ? NAN : bracketed_root(c, e.E_target, X_min, X_max);
        e.replicates = reps[i].size();
        for (double x : reps[i])
            if (!std::isfinite(x)) ++e.failed_replicates;
        const double err = summarize_replicates(X, reps[i], r.outcome.size(), BootstrapOptions{}).error;
        finish_estimate(e, c, X, err);
    }
    return out;
}

}  // namespace edwards
