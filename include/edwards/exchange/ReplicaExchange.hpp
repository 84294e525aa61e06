// The swap logic of replica exchange on an (T*, T_aux) ladder: which replica sits on which rung, exact
// Metropolis swaps, acceptance and round-trip bookkeeping. No threads and no dynamics: the caller moves
// the replicas between rounds, so ranks of a distributed run could carry the rungs.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edwards/exchange/ExchangeLadder.hpp"
#include "edwards/io/Archive.hpp"

namespace edwards {

/// One accepted swap: the two replicas that exchanged rungs (each now at the other's old rung).
struct Swap {
    std::size_t replica_a, replica_b;
};

/// Counts of one neighbouring pair of rungs.
struct PairStatistics {
    std::size_t rung_a = 0, rung_b = 0;  ///< rung_a below rung_b (in T_aux) or left of it (in T*)
    bool along_T_aux = true;             ///< the pair differs in row (T_aux) or in column (T*)
    std::int64_t attempts = 0, accepted = 0;
    double acceptance() const { return attempts > 0 ? double(accepted) / double(attempts) : 0.0; }
};

/// Replica r starts on rung r. Every sweep of a round attempts the (up to) four disjoint pair sets one after the
/// other: rows (0,1), (2,3), ... of every column; rows (1,2), (3,4), ...; columns (0,1), ... of every
/// row; columns (1,2), ... (each set a Metropolis step on the assignment given the replicas' energies,
/// so their sequence is too; every pair is tried once per round, even pairs before odd ones). A swap
/// of the replicas x on rung i and y on rung j is accepted with
///   min(1, exp[(1/T*_i - 1/T*_j)(E_x - E_y) + (1/T_aux_i - 1/T_aux_j)(Ej_x - Ej_y)]),
/// the exact Metropolis ratio for the weight exp(-E/T* - E_jammed/T_aux). Its uniform number is
/// splitmix64 of (seed, round, pair), so the outcome depends on nothing but the energies and the round.
///
/// Round trips: a replica's trip counts when it reaches the bottom row, having reached the top row
/// since it last was at the bottom (so its first arrival at the top must follow a visit to the bottom).
class ReplicaExchange {
public:
    /// `sweeps` >= 1: passes over the four pair sets per round (more sweeps let a replica cross several
    /// rows in one round; each pass is a Metropolis step with the same energies, so any number is exact).
    ReplicaExchange(ExchangeLadder ladder, std::uint64_t seed, int sweeps = 1);

    const ExchangeLadder& ladder() const { return m_ladder; }
    std::size_t replicas() const { return m_rung_of.size(); }
    std::size_t rung_of(std::size_t replica) const { return m_rung_of[replica]; }
    std::size_t replica_at(std::size_t rung) const { return m_replica_at[rung]; }
    std::int64_t rounds() const { return m_round; }

    /// One round: E[r] and E_jammed[r] of replica r now [G d_L^3]; the accepted swaps are applied and
    /// returned in order (a replica may appear in several; the caller rescales the velocities of each
    /// swapped replica from its rung before the round to its rung after it).
    std::vector<Swap> exchange(const std::vector<double>& E, const std::vector<double>& E_jammed);

    const std::vector<PairStatistics>& pairs() const { return m_pairs; }
    /// Completed round trips bottom -> top -> bottom of each replica.
    const std::vector<std::int64_t>& round_trips() const { return m_trips; }
    /// The round at whose end each replica first sat on the top row (0: it started there; -1: not yet).
    /// Before it, a replica still carries its start state's basin (the bottom rows do not change basins).
    const std::vector<std::int64_t>& first_top_rounds() const { return m_first_top; }

    void save(ArchiveWriter& a) const;
    /// Restores a state written by save() into an object built with the same ladder (checked).
    void load(ArchiveReader& a);

private:
    void track(std::size_t replica);

    ExchangeLadder m_ladder;
    std::uint64_t m_seed;
    int m_sweeps = 1;
    std::int64_t m_round = 0;
    std::vector<std::size_t> m_rung_of, m_replica_at;
    std::vector<PairStatistics> m_pairs;
    std::vector<std::vector<std::size_t>> m_sets;  ///< indices into m_pairs, per pair set
    std::vector<std::int64_t> m_trips;
    std::vector<int> m_state;  ///< per replica: 0 not yet at the bottom, 1 bottom seen, 2 top seen after it
    std::vector<std::int64_t> m_first_top;  ///< per replica (first_top_rounds)
    static constexpr const char* archive_tag = "ReplicaExchange v2";
};

/// A uniform number in [0, 1) from (seed, a, b): splitmix64 of the combined key (53 bits).
double keyed_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b);

}  // namespace edwards
