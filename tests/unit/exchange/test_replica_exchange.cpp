// Swap logic: the permutation distribution of fixed configurations is the exact product measure, round
// trips are counted as defined, the archive round-trips, keyed numbers are uniform.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "edwards/core/Error.hpp"
#include "edwards/exchange/ReplicaExchange.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;

TEST_CASE("ReplicaExchange: with frozen configurations the assignment samples the exact product measure") {
    // Three replicas whose (E, E_jammed) never change, on a 1 x 3 ladder and a 3 x 1 ladder. The swaps
    // alone must then sample P(assignment) ~ prod_r exp(-E_r / T*_k(r) - Ej_r / T_aux_k(r)).
    const std::vector<double> E = {0.0, 1.0, 2.5}, Ej = {0.3, 0.0, 0.1};
    for (int layout = 0; layout < 2; ++layout) {
        const ExchangeLadder l = layout == 0 ? geometric_ladder({1.0}, 0.5, 2.0, 3)
                                             : geometric_ladder({0.8, 1.3, 2.0}, 0.7, 0.7, 1);
        ReplicaExchange ex(l, 42);
        std::vector<std::size_t> perm = {0, 1, 2};  // perm[k] = replica on rung k
        std::map<std::vector<std::size_t>, double> exact;
        double z = 0;
        do {
            double u = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const TemperaturePoint p = l.point(k);
                u += E[perm[k]] / p.T_star + Ej[perm[k]] / p.T_aux;
            }
            exact[perm] = std::exp(-u);
            z += std::exp(-u);
        } while (std::next_permutation(perm.begin(), perm.end()));
        std::map<std::vector<std::size_t>, double> seen;
        const int rounds = 200000;
        for (int t = 0; t < rounds; ++t) {
            ex.exchange(E, Ej);
            std::vector<std::size_t> at(3);
            for (std::size_t k = 0; k < 3; ++k) at[k] = ex.replica_at(k);
            seen[at] += 1.0 / rounds;
        }
        for (const auto& [p, w] : exact) {
            // Correlated chain: the binomial error sqrt(p/rounds) ~ 2e-3 times a small inefficiency; 0.01
            // absolute is > 4 sigma, while a wrong sign of either exponent term moves p by > 0.05.
            CHECK(seen[p] == Approx(w / z).margin(0.01));
        }
    }
}

TEST_CASE("ReplicaExchange: round trips count bottom -> top -> bottom, and the state archives bitwise") {
    const ExchangeLadder l = geometric_ladder({1.0}, 0.1, 10.0, 2);
    ReplicaExchange ex(l, 1);
    // Equal energies: every swap is accepted, so the two replicas trade rungs every round.
    const std::vector<double> zero = {0.0, 0.0};
    for (int t = 0; t < 6; ++t) ex.exchange(zero, zero);
    // Replica 0: bottom, top (t=1), bottom (t=2: trip 1), top, bottom (trip 2), top, bottom (trip 3).
    CHECK(ex.round_trips()[0] == 3);
    CHECK(ex.round_trips()[1] == 2);  // top at 0 (before any bottom), bottom, top, bottom (trip 1), top, bottom (2), top
    CHECK(ex.pairs()[0].acceptance() == 1.0);
    // First round at the top row: replica 1 started there (0), replica 0 arrived at the end of round 1.
    CHECK(ex.first_top_rounds() == std::vector<std::int64_t>{1, 0});

    test::ScratchDir dir("exchange_archive");
    ArchiveWriter w("test");
    ex.save(w);
    w.save(dir.path / "a.bin");
    ReplicaExchange back(l, 1);
    ArchiveReader r(dir.path / "a.bin", "test");
    back.load(r);
    CHECK(back.rounds() == ex.rounds());
    CHECK(back.round_trips() == ex.round_trips());
    CHECK(back.first_top_rounds() == ex.first_top_rounds());
    CHECK(back.replica_at(0) == ex.replica_at(0));
    CHECK(back.pairs()[0].attempts == ex.pairs()[0].attempts);
    ReplicaExchange other(geometric_ladder({1.0}, 0.1, 20.0, 2), 1);
    ArchiveReader r2(dir.path / "a.bin", "test");
    CHECK_THROWS_AS(other.load(r2), InputError);
    // A record of the format before first_top_rounds is refused by name, not misread.
    ArchiveWriter old("test");
    old.put(std::string("ReplicaExchange"));
    old.save(dir.path / "old.bin");
    ArchiveReader r3(dir.path / "old.bin", "test");
    CHECK_THROWS_WITH(back.load(r3), Catch::Contains("older edwards"));
}

TEST_CASE("ReplicaExchange: first_top_rounds is the first round at whose end a replica sat on the top row") {
    // 2 columns x 4 rows, energies that change every round: the bookkeeping against the test's own.
    const ExchangeLadder l = geometric_ladder({1.0, 1.5}, 0.1, 10.0, 4);
    ReplicaExchange ex(l, 9);
    const std::size_t R = l.rungs();
    std::vector<std::int64_t> mine(R, -1);
    auto note = [&](std::int64_t round) {
        for (std::size_t r = 0; r < R; ++r)
            if (mine[r] < 0 && l.row_of(ex.rung_of(r)) == l.rows() - 1) mine[r] = round;
    };
    note(0);
    std::vector<double> E(R), Ej(R);
    std::int64_t later = 0;  ///< replicas that reached the top after round 0
    for (std::int64_t t = 1; t <= 400; ++t) {
        for (std::size_t r = 0; r < R; ++r) {
            E[r] = 0.3 * keyed_uniform(3, std::uint64_t(t), r);
            Ej[r] = 0.3 * keyed_uniform(4, std::uint64_t(t), r);
        }
        ex.exchange(E, Ej);
        note(t);
        REQUIRE(ex.first_top_rounds() == mine);
    }
    for (std::size_t r = 0; r < R; ++r) later += mine[r] > 0;
    CHECK(later >= 4);  // the 6 replicas that started below the top got there (else the test tests nothing)
}

TEST_CASE("keyed_uniform: in [0, 1), uniform, and a function of its key only") {
    double sum = 0, sum2 = 0;
    const int n = 100000;
    for (int i = 0; i < n; ++i) {
        const double u = keyed_uniform(7, static_cast<std::uint64_t>(i), 3);
        REQUIRE(u >= 0.0);
        REQUIRE(u < 1.0);
        sum += u;
        sum2 += u * u;
    }
    CHECK(sum / n == Approx(0.5).margin(4 * std::sqrt(1.0 / 12 / n)));
    CHECK(sum2 / n - (sum / n) * (sum / n) == Approx(1.0 / 12).margin(0.002));
    CHECK(keyed_uniform(7, 5, 3) == keyed_uniform(7, 5, 3));
    CHECK(keyed_uniform(7, 5, 3) != keyed_uniform(8, 5, 3));
}
