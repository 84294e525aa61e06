// Internal to src/exchange: the MBAR views of an exchange run (continuous <E>(T*) and per-state flat weights).
#pragma once
#include <cstdint>
#include <vector>

#include "edwards/exchange/ExchangeAnalysis.hpp"

namespace edwards {

class Mbar;
struct MbarBootstrapOptions;

/// The bottom rungs' samples as MBAR input: per sample E, E_jammed, the state's E, its visit code, the
/// log weights of the raw (0) and flat (ln|det' H|) targets (-inf for samples not in a rigid state),
/// and the replica that was on the rung (-1 where the run did not record it).
struct BottomSamples {
    std::vector<std::size_t> n_k;
    std::vector<double> E, Ej, Es, lg_raw, lg_flat;
    std::vector<std::int32_t> code, replica;
};

/// Every column's bottom-rung samples, column by column in time order.
BottomSamples bottom_samples(const ExchangeResult& r);
/// MBAR over the bottom rungs: u_k = E / T*_k + E_jammed / T_aux_k of every sample.
Mbar bottom_mbar(const ExchangeResult& r, const BottomSamples& b);
/// The reduced potential of the bottom rung at T* (T_aux = r0 T*) for every sample.
std::vector<double> target_potential(const BottomSamples& b, double T_star, double r0);

/// The distinct replicas on the bottom rungs, if every sample records its replica, else 0: the units of
/// the MBAR bootstrap where there are at least ExchangeAnalysisParams::min_error_replicas of them.
std::size_t bottom_replicas(const BottomSamples& b);

/// Bootstrap options over the bottom rungs: with at least `min_replicas` replicas (bottom_replicas) a
/// bootstrap over the replicas, each with all its samples in every column's bottom rung (one cluster);
/// otherwise a block bootstrap within each rung with the columns' block lengths (ColumnEstimate::block).
MbarBootstrapOptions bottom_bootstrap(const std::vector<ColumnEstimate>& cols, const BottomSamples& b,
                                      std::size_t min_replicas, std::size_t replicates, std::uint64_t seed);

/// <E>(T*) raw and flat by MBAR over the bottom rungs (CurvePoint), errors by bottom_bootstrap.
std::vector<CurvePoint> mbar_curve(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                   const ExchangeAnalysisParams& prm);

/// StateWeight of every visited state, errors by bottom_bootstrap: the spread of ln g over the replicates,
/// or sd(g) / g where some replicates lose the state (ExchangeMbar.cpp says why).
std::vector<StateWeight> state_weights(const ExchangeResult& r, const std::vector<ColumnEstimate>& cols,
                                       const ExchangeAnalysisParams& prm);

}  // namespace edwards
