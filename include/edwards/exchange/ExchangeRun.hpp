// A replica-exchange run on the (T*, T_aux) ladder: the replicas' dynamics on threads, swaps, samples of
// every rung, bottom-rung samples assigned to balanced states, checkpoints.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/exchange/ExchangeParams.hpp"
#include "edwards/exchange/ReplicaExchange.hpp"
#include "edwards/exchange/StateAssigner.hpp"
#include "edwards/protocol/Checkpoint.hpp"

namespace edwards {

/// Per rung: E, E_jammed and the replica on it at each sample [G d_L^3].
struct RungSeries {
    std::vector<double> E, E_jammed;
    std::vector<std::int32_t> replica;
};

struct ExchangeResult {
    ExchangeParams params;
    double L = 0;                      ///< box side [d_L]
    std::vector<double> dt;            ///< per rung [t0]
    std::vector<RungSeries> series;    ///< per rung
    /// Per column: the visit code of each bottom-rung sample (StateAssigner), and the Newton iterations.
    std::vector<std::vector<std::int32_t>> visits;
    std::vector<EnumeratedState> states;  ///< the rigid states visited (StateAssigner::states)
    /// Per column, every top_quench_every-th sample: the top rung's configuration quenched (FIRE on E,
    /// then Newton) to its basin's minimum, its visit code in a catalogue of top basins, and the replica.
    std::vector<std::vector<std::int32_t>> top_basins, top_replicas;
    std::vector<EnumeratedState> top_states;
    std::vector<PairStatistics> pairs;
    std::vector<std::int64_t> round_trips;  ///< per replica
    /// Per replica: the round at whose end it first sat on the top row (ReplicaExchange::first_top_rounds;
    /// empty where the result was not made by run_exchange). Sample t is taken at the end of round
    /// equilibration_rounds + (t + 1) sample_every.
    std::vector<std::int64_t> first_top_round;
    /// Per column: the bottom-rung samples removed by without_start_memory (empty before it).
    std::vector<std::size_t> start_memory_samples;
    long rounds_done = 0, rounds_resumed = 0;  ///< equilibration included
    long extension_blocks = 0;  ///< blocks of rounds granted by run_exchange's more_rounds after `rounds`
    double md_seconds = 0, exchange_seconds = 0, assign_seconds = 0, wall_seconds = 0;  ///< thread-summed MD
    double atom_steps = 0;  ///< N x steps, all replicas
};

/// Runs the exchange: replica r starts on rung r from starts[r % starts.size()] (force balanced
/// states, say), with velocities drawn at its rung's T_aux; `equilibration_rounds` rounds, then
/// `rounds` more with a sample every `sample_every`. Samples are taken after a round's swaps. The
/// dynamics of the replicas between two rounds run on `threads` threads; each replica has its own noise
/// stream, swaps and assignments are made in a fixed order, so the result does not depend on the
/// thread count. With checkpoints (CheckpointOptions), the whole state is saved every interval into
/// DIR/checkpoint/exchange.ckpt and a resume continues it bitwise.
/// With `more_rounds`, a run that has done its rounds is looked at: more_rounds(the result so far) gives
/// how many more production rounds to run (<= 0: stop), clipped to the budget prm.max_rounds of
/// production rounds (no look once it is reached); the run goes on and is looked at again. The rounds
/// continue the same streams, so a run extended to `n` production rounds is bitwise the run of `rounds` = n;
/// the blocks granted are in the checkpoint, and a resume continues the block in progress.
ExchangeResult run_exchange(const ExchangeParams& prm, const std::vector<Particles>& starts, const PeriodicBox& box,
                            const HertzNormal& law, const std::function<void(long, long)>& progress = nullptr,
                            const CheckpointOptions* checkpoint = nullptr,
                            const std::function<long(const ExchangeResult&)>& more_rounds = nullptr);

}  // namespace edwards
