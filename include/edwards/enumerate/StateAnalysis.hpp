// The invariants and observables of one force-balanced state: E, P, Z, rattlers, backbone spectrum, kind.
#pragma once
#include <cstdint>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/enumerate/StateKind.hpp"

namespace edwards {

/// Reduced units: energies G d_L^3, pressure G, eigenvalues G d_L.
struct StateAnalysis {
    StateKind kind = StateKind::unjammed;
    double E = 0;         ///< Hertz elastic energy (every contact, every image) [G d_L^3]
    double P = 0;         ///< virial pressure sum_c F_n r / (3 V) [G]
    double residual = 0;  ///< max_a |F_a| / mean contact force
    double max_force = 0;       ///< max_a |F_a| [G d_L^2]
    double mean_contact_force = 0;  ///< [G d_L^2]
    std::size_t contacts = 0;   ///< all contacts (images counted separately)
    double Z_backbone = 0;      ///< 2 C' / N' over the backbone
    std::vector<std::uint8_t> rattler;  ///< 1 for rattlers (fewer than 4 backbone contacts, iteratively)
    std::size_t rattlers = 0;
    std::size_t backbone = 0;   ///< N - rattlers
    std::vector<double> eigenvalues;  ///< of the backbone Hessian, ascending (all 3 N' of them) [G d_L]
    double lambda_max = 0;      ///< max |lambda| [G d_L]
    double zero_tol = 0;        ///< relative: |lambda| <= zero_tol * lambda_max is a zero mode
    int negative = 0, zero = 0;
    /// ln |det' H| = sum of ln |lambda| over the non-zero backbone modes, lambda in G d_L.
    double ln_det_H = 0;
    int nonzero = 0;

    /// The non-zero eigenvalues, ascending (the spectrum part of the deduplication invariant).
    std::vector<double> nonzero_eigenvalues() const;
    bool has_rattlers() const { return rattlers > 0; }
};

/// Analyses the state `p` in `box` (positions as they are; the neighbour list is built here):
/// contacts with every periodic image, rattlers removed iteratively (fewer than 4 contacts),
/// the dense backbone Hessian diagonalised (Eigen SelfAdjointEigenSolver) and classified with
/// tol = zero_tol * lambda_max. Throws InputError if N exceeds enumeration_dense_limit.
StateAnalysis analyse_state(const Particles& p, const PeriodicBox& box, const HertzNormal& law, double zero_tol,
                            double skin = 0.15);

/// Largest N the dense Hessian is used for (3N x 3N doubles, O(N^3) per state).
inline constexpr std::size_t enumeration_dense_limit = 256;

}  // namespace edwards
