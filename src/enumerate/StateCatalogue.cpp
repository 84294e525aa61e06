// Tolerant matching of (E, backbone spectrum) invariants, looked up by energy.
#include "edwards/enumerate/StateCatalogue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "edwards/core/Error.hpp"

namespace edwards {

StateCatalogue::StateCatalogue(double energy_tol, double spectrum_tol)
    : m_energy_tol(energy_tol), m_spectrum_tol(spectrum_tol) {
    if (!(energy_tol > 0 && energy_tol < 1) || !(spectrum_tol > 0 && spectrum_tol < 1))
        throw InputError(fmt::format("StateCatalogue: tolerances must be in (0, 1), got energy {} and spectrum {}",
                                     energy_tol, spectrum_tol));
}

std::ptrdiff_t StateCatalogue::find(const StateAnalysis& s, double* dE_rel, double* dlambda_rel) const {
    const std::vector<double> spec = s.nonzero_eigenvalues();
    const double span = m_energy_tol * std::abs(s.E) * 1.0000001;  // max(|E|, |E'|) <= |E| + span
    auto it = m_by_energy.lower_bound(s.E - span - m_energy_tol * span);
    for (; it != m_by_energy.end() && it->first <= s.E + span + m_energy_tol * span; ++it) {
        const Entry& e = m_entries[it->second];
        const double dE = std::abs(e.E - s.E) / std::max(std::abs(e.E), std::abs(s.E));
        if (!(dE <= m_energy_tol) || e.rattlers != s.rattlers || e.spectrum.size() != spec.size()) continue;
        const double scale = std::max(e.lambda_max, s.lambda_max);
        double worst = 0;
        for (std::size_t k = 0; k < spec.size(); ++k) worst = std::max(worst, std::abs(spec[k] - e.spectrum[k]));
        if (worst <= m_spectrum_tol * scale) {
            if (dE_rel) *dE_rel = dE;
            if (dlambda_rel) *dlambda_rel = worst / scale;
            return static_cast<std::ptrdiff_t>(it->second);
        }
    }
    return -1;
}

std::size_t StateCatalogue::add(const StateAnalysis& s) {
    m_entries.push_back({s.E, s.nonzero_eigenvalues(), s.lambda_max, s.rattlers});
    m_by_energy.emplace(s.E, m_entries.size() - 1);
    return m_entries.size() - 1;
}

}  // namespace edwards
