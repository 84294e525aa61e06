// Deduplication of force-balanced states by a tolerant comparison of their energy and backbone spectrum.
#pragma once
#include <cstddef>
#include <map>
#include <vector>

#include "edwards/enumerate/StateAnalysis.hpp"

namespace edwards {

/// The invariant of a state: its energy E and the ascending non-zero eigenvalues of its backbone
/// Hessian (with the rattler count). Two states match when
///   |E - E'| <= energy_tol max(|E|, |E'|), the spectra have the same length, the rattler counts
///   agree, and max_k |lambda_k - lambda'_k| <= spectrum_tol max(lambda_max, lambda'_max).
/// Translations, periodic images, permutations of equal spheres and rattler positions leave the
/// invariant unchanged; so do the 48 symmetries of the cube, so a class is an energy-spectrum
/// class (its copies are weighed by CubeSymmetry's automorphism count). Lookups compare the new
/// state with the stored ones whose E lies within the energy tolerance (kept sorted by E), not by
/// hashing rounded numbers, so states near a rounding boundary cannot split.
class StateCatalogue {
public:
    StateCatalogue(double energy_tol, double spectrum_tol);

    struct Entry {
        double E;
        std::vector<double> spectrum;
        double lambda_max;
        std::size_t rattlers;
    };
    /// The index of the stored state `s` matches (the one of lowest E, if several), or -1.
    /// dE_rel / dlambda_rel (if given) receive the match's deviations relative to the tolerances' scales.
    std::ptrdiff_t find(const StateAnalysis& s, double* dE_rel = nullptr, double* dlambda_rel = nullptr) const;
    /// Stores `s` as a new state; returns its index.
    std::size_t add(const StateAnalysis& s);
    std::size_t size() const { return m_entries.size(); }
    const Entry& entry(std::size_t k) const { return m_entries[k]; }

private:
    double m_energy_tol, m_spectrum_tol;
    std::vector<Entry> m_entries;
    std::multimap<double, std::size_t> m_by_energy;
};

}  // namespace edwards
