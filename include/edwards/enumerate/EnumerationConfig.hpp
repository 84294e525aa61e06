// The settings of an enumeration of mechanically stable states (system, quenches, tolerances).
#pragma once
#include <cstddef>
#include <cstdint>

#include "edwards/enumerate/QuenchParams.hpp"

namespace edwards {

struct EnumerationConfig {
    std::size_t n = 8;            ///< spheres, the first ceil(n/2) large (R = 1/2 d_L)
    double phi = 0.7;             ///< volume fraction of the cubic periodic box
    double radius_ratio = 0.818;  ///< R_S / R_L
    double poisson_ratio = 0.2;   ///< nu: E* = G / (1 - nu) in reduced units (G = 1)
    std::size_t quenches = 1000;  ///< K random starts
    std::uint64_t seed = 1;       ///< quench k starts from the stream quench_seed(seed, k)
    int threads = 0;              ///< 0: all cores (results do not depend on it)
    std::size_t batch = 1024;     ///< quenches run in parallel between two (ordered) deduplication passes
    /// A target on the count's Good-Turing coverage 1 - n1 / K (RichnessEstimate), in (0, 1); 0: none.
    /// With it, after `quenches` the count goes on in blocks of quenches / 4 (at least 1) until the
    /// coverage reaches it or max(quenches, max_quenches) quenches are done (enumerate.target_coverage,
    /// enumerate.max_quenches). Quench k is the same stream in any case, so an extended count of K
    /// quenches is bitwise the count of quenches = K.
    double target_coverage = 0;
    std::size_t max_quenches = 0;
    QuenchParams quench;
    /// Zero modes: |lambda| <= zero_tol lambda_max (round-off of the eigenvalues is ~1e-15 lambda_max,
    /// the residual's effect ~1e-12 of it; the softest real modes of small packings are >~1e-6).
    double zero_tol = 1e-9;
    double energy_tol = 1e-9;     ///< relative, deduplication (StateCatalogue)
    double spectrum_tol = 1e-6;   ///< relative to lambda_max, deduplication
    double symmetry_tol = 1e-6;   ///< [d_L], position match of the automorphism count
};

/// The seed of quench k's random stream: splitmix64 of (seed, k), so that a quench does not
/// depend on which thread runs it or on the other quenches.
std::uint64_t quench_seed(std::uint64_t seed, std::uint64_t k);

}  // namespace edwards
