// The settings of a replica-exchange run: ladder, E_jammed constant, dynamics, rounds, state assignment.
#pragma once
#include <cstddef>
#include <cstdint>

#include "edwards/enumerate/QuenchParams.hpp"
#include "edwards/exchange/ExchangeLadder.hpp"

namespace edwards {

/// Reduced units: energies and temperatures G d_L^3, c 1/(G d_L), time t0.
struct ExchangeParams {
    ExchangeLadder ladder;
    double c = 1.0;             ///< E_jammed = c sum |F_a|^2 [1/(G d_L)]
    double friction = 1.0;      ///< Langevin gamma [1/t0]
    /// dt of a rung = dt_safety * 2 / omega_max, omega_max^2 the largest eigenvalue of
    /// M^{-1/2} (w H + 2c H^2) M^{-1/2} at the start state (w = T_aux / T* of the rung); fixed for the run.
    double dt_safety = 0.2;
    double skin = 0.15;                 ///< neighbour-list skin [d_L]
    long steps_per_round = 100;         ///< MD steps of every replica between two exchange rounds
    long equilibration_rounds = 1000;   ///< rounds before the first sample
    long rounds = 10000;                ///< rounds after it (the production)
    /// The budget of production rounds of a run that is extended (run_exchange's more_rounds): at most
    /// max(rounds, max_rounds) in all. Without more_rounds it is not used.
    long max_rounds = 0;
    long sample_every = 10;             ///< rounds between samples of every rung
    int swap_sweeps = 1;                ///< passes over the swap pairs per round (ReplicaExchange)
    /// Every this many samples the top rung of each column is quenched to its basin (0: never), to
    /// measure whether the top is mobile (grains change basins there).
    long top_quench_every = 4;
    std::uint64_t seed = 1;             ///< noise streams and swap numbers
    int threads = 0;                    ///< 0: all cores (results do not depend on it)
    /// Assignment of a bottom-rung sample: Newton on F = 0 from the sample (polish_to_balance), then
    /// analyse_state with zero_tol, then the catalogue match (energy_tol, spectrum_tol) and |Aut|.
    QuenchParams polish;
    double zero_tol = 1e-9;
    double energy_tol = 1e-9;
    double spectrum_tol = 1e-6;
    double symmetry_tol = 1e-6;  ///< [d_L]
};

}  // namespace edwards
