// The top rows' basins against the bottom's: their mobility, and the basins a column's bottom missed.
#include "ExchangeTopRow.hpp"

#include <cmath>

#include "edwards/enumerate/CanonicalAverage.hpp"

namespace edwards {

std::vector<std::uint8_t> top_mobility(const ExchangeResult& r, std::size_t m, ColumnEstimate& c) {
    if (m >= r.top_basins.size()) return {};
    const auto& b = r.top_basins[m];
    const auto& rep = r.top_replicas[m];
    c.top_samples = b.size();
    std::vector<std::uint8_t> seen(r.top_states.size(), 0);
    for (auto x : b)
        if (x >= 0) seen[std::size_t(x)] = 1;
    for (auto x : seen) c.top_basins += x;
    std::size_t pairs = 0, changes = 0;
    for (std::size_t t = 1; t < b.size(); ++t)
        if (rep[t] == rep[t - 1] && b[t] >= 0 && b[t - 1] >= 0) {
            ++pairs;
            changes += b[t] != b[t - 1];
        }
    c.top_change_fraction = pairs > 0 ? double(changes) / double(pairs) : NAN;
    return seen;
}

void basin_prediction(const ExchangeResult& r, const StateCatalogue& bottom,
                      const std::vector<std::uint8_t>& bottom_seen, const std::vector<std::uint8_t>& top_seen,
                      ColumnEstimate& c) {
    if (!std::isfinite(c.E_raw)) return;  // a finite <E>_raw means the bottom visited some state
    std::vector<double> E, lw, lw_flat;     // the bottom's visited states, then the unseen top basins
    for (std::size_t k = 0; k < r.states.size(); ++k) {
        if (!bottom_seen[k]) continue;
        E.push_back(r.states[k].analysis.E);
        lw.push_back(det_h_log_weight(r.states[k]));
        lw_flat.push_back(std::log(r.states[k].flat_weight()));
    }
    const std::size_t n_seen = E.size();
    for (std::size_t k = 0; k < top_seen.size(); ++k) {
        if (!top_seen[k]) continue;
        const std::ptrdiff_t j = bottom.find(r.top_states[k].analysis);
        if (j >= 0 && bottom_seen[std::size_t(j)]) continue;
        E.push_back(r.top_states[k].analysis.E);
        lw.push_back(det_h_log_weight(r.top_states[k]));
        lw_flat.push_back(std::log(r.top_states[k].flat_weight()));
        c.top_unseen.push_back({E.back(), r.top_states[k].analysis.ln_det_H, NAN, NAN});
    }
    c.predicted_basins = E.size();
    c.E_raw_predicted = canonical_average(E, lw, c.T_star);
    c.E_flat_predicted = canonical_average(E, lw_flat, c.T_star);
    if (c.top_unseen.empty()) return;
    const std::vector<double> p = canonical_probabilities(E, lw, c.T_star);
    for (std::size_t u = 0; u < c.top_unseen.size(); ++u) {
        ColumnEstimate::UnseenBasin& b = c.top_unseen[u];
        b.predicted_share = p[n_seen + u];
        b.predicted_shift = b.predicted_share * (b.E - c.E_raw);
        c.top_unseen_shift += b.predicted_shift;
    }
}

}  // namespace edwards
