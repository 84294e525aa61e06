// Replica-exchange swaps on the (T*, T_aux) ladder: pair sets, Metropolis acceptance, round trips, archive.
#include "edwards/exchange/ReplicaExchange.hpp"

#include <fmt/format.h>

#include <cmath>

#include "edwards/core/Error.hpp"

namespace edwards {

double keyed_uniform(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + a * 0xD1B54A32D192ED03ull + (b + 1) * 0x8CB92BA72F3D8DD7ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
}

ReplicaExchange::ReplicaExchange(ExchangeLadder ladder, std::uint64_t seed, int sweeps)
    : m_ladder(std::move(ladder)), m_seed(seed), m_sweeps(sweeps) {
    if (sweeps < 1) throw InputError(fmt::format("ReplicaExchange: sweeps must be >= 1, got {}", sweeps));
    const std::size_t R = m_ladder.rungs(), rows = m_ladder.rows(), cols = m_ladder.columns();
    if (R == 0) throw InputError("ReplicaExchange: the ladder has no rung");
    for (std::size_t r = 0; r < R; ++r) m_rung_of.push_back(r), m_replica_at.push_back(r);
    // Pair sets: rows even, rows odd, columns even, columns odd (empty sets dropped).
    std::vector<std::vector<std::size_t>> sets(4);
    for (std::size_t m = 0; m < cols; ++m)
        for (std::size_t k = 0; k + 1 < rows; ++k) {
            sets[k % 2].push_back(m_pairs.size());
            m_pairs.push_back({m_ladder.rung(m, k), m_ladder.rung(m, k + 1), true, 0, 0});
        }
    for (std::size_t k = 0; k < rows; ++k)
        for (std::size_t m = 0; m + 1 < cols; ++m) {
            sets[2 + m % 2].push_back(m_pairs.size());
            m_pairs.push_back({m_ladder.rung(m, k), m_ladder.rung(m + 1, k), false, 0, 0});
        }
    for (auto& s : sets)
        if (!s.empty()) m_sets.push_back(std::move(s));
    m_trips.assign(R, 0);
    m_state.assign(R, 0);
    m_first_top.assign(R, -1);
    for (std::size_t r = 0; r < R; ++r) track(r);
}

void ReplicaExchange::track(std::size_t replica) {
    const std::size_t row = m_ladder.row_of(m_rung_of[replica]);
    const std::size_t top = m_ladder.rows() - 1;
    int& st = m_state[replica];
    if (row == top && m_first_top[replica] < 0) m_first_top[replica] = m_round;
    if (top == 0) return;
    if (row == 0) {
        if (st == 2) ++m_trips[replica];
        st = 1;
    } else if (row == top && st == 1) {
        st = 2;
    }
}

std::vector<Swap> ReplicaExchange::exchange(const std::vector<double>& E, const std::vector<double>& E_jammed) {
    const std::size_t R = replicas();
    if (E.size() != R || E_jammed.size() != R)
        throw InputError(fmt::format("ReplicaExchange::exchange: {} replicas, got {} and {} energies", R, E.size(),
                                     E_jammed.size()));
    std::vector<Swap> done;
    for (int sweep = 0; sweep < m_sweeps; ++sweep)
    for (const auto& set : m_sets)
        for (std::size_t q : set) {
            PairStatistics& p = m_pairs[q];
            const std::size_t x = m_replica_at[p.rung_a], y = m_replica_at[p.rung_b];
            const TemperaturePoint a = m_ladder.point(p.rung_a), b = m_ladder.point(p.rung_b);
            const double exponent =
                (1 / a.T_star - 1 / b.T_star) * (E[x] - E[y]) + (1 / a.T_aux - 1 / b.T_aux) * (E_jammed[x] - E_jammed[y]);
            ++p.attempts;
            const bool accept =
                exponent >= 0 || keyed_uniform(m_seed, static_cast<std::uint64_t>(m_round),
                                                 static_cast<std::uint64_t>(sweep) * m_pairs.size() + q) < std::exp(exponent);
            if (!accept) continue;
            ++p.accepted;
            std::swap(m_replica_at[p.rung_a], m_replica_at[p.rung_b]);
            m_rung_of[x] = p.rung_b;
            m_rung_of[y] = p.rung_a;
            done.push_back({x, y});
        }
    ++m_round;
    for (std::size_t r = 0; r < R; ++r) track(r);
    return done;
}

void ReplicaExchange::save(ArchiveWriter& a) const {
    a.put(std::string(archive_tag));
    a.put(m_ladder.T_star);
    a.put(m_ladder.ratio);
    a.put(m_seed);
    a.put(m_round);
    std::vector<std::int64_t> rung(m_rung_of.begin(), m_rung_of.end()), st(m_state.begin(), m_state.end());
    a.put(rung);
    a.put(st);
    a.put(m_trips);
    a.put(m_first_top);
    std::vector<std::int64_t> counts;
    for (const auto& p : m_pairs) counts.push_back(p.attempts), counts.push_back(p.accepted);
    a.put(counts);
}

void ReplicaExchange::load(ArchiveReader& a) {
    const std::string where = fmt::format("checkpoint '{}': exchange record", a.path().string());
    const std::string tag = a.get_string();
    if (tag == "ReplicaExchange")
        throw InputError(where + " written by an older edwards (without each replica's first round at the top "
                                 "row); rerun without --resume");
    if (tag != archive_tag) throw InputError(where + ": missing");
    const auto T_star = a.get_vector<double>();
    const auto ratio = a.get_vector<double>();
    if (T_star != m_ladder.T_star || ratio != m_ladder.ratio)
        throw InputError(where + ": the ladder differs from the scene's");
    const std::uint64_t seed = a.get_uint();
    if (seed != m_seed) throw InputError(where + ": the seed differs from the scene's");
    m_round = a.get_int();
    const auto rung = a.get_vector<std::int64_t>();
    const auto st = a.get_vector<std::int64_t>();
    const auto trips = a.get_vector<std::int64_t>();
    const auto first_top = a.get_vector<std::int64_t>();
    const auto counts = a.get_vector<std::int64_t>();
    const std::size_t R = replicas();
    if (m_round < 0 || rung.size() != R || st.size() != R || trips.size() != R || first_top.size() != R ||
        counts.size() != 2 * m_pairs.size())
        throw InputError(where + ": sizes do not match the ladder");
    std::vector<std::size_t> at(R, R);
    for (std::size_t r = 0; r < R; ++r) {
        if (rung[r] < 0 || static_cast<std::size_t>(rung[r]) >= R || at[static_cast<std::size_t>(rung[r])] != R ||
            st[r] < 0 || st[r] > 2 || trips[r] < 0 || first_top[r] < -1 || first_top[r] > m_round)
            throw InputError(where + ": the rung assignment is not a permutation");
        at[static_cast<std::size_t>(rung[r])] = r;
    }
    for (std::size_t r = 0; r < R; ++r) {
        m_rung_of[r] = static_cast<std::size_t>(rung[r]);
        m_state[r] = static_cast<int>(st[r]);
    }
    m_replica_at = at;
    m_trips = trips;
    m_first_top = first_top;
    for (std::size_t q = 0; q < m_pairs.size(); ++q) {
        m_pairs[q].attempts = counts[2 * q];
        m_pairs[q].accepted = counts[2 * q + 1];
    }
}

}  // namespace edwards
