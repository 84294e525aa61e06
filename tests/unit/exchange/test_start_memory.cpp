// without_start_memory: which bottom samples go (a replica not yet through the top row), which stay, and
// that the flat average of a synthetic run comes back to the equilibrium value once they are gone.
#include <catch2/catch.hpp>

#include "SyntheticStates.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/exchange/StartMemory.hpp"

using namespace edwards;

namespace {

/// One column of two rows, no samples yet: the frame both tests fill.
ExchangeResult one_column(long equilibration_rounds, long sample_every) {
    ExchangeResult r;
    r.params.ladder = geometric_ladder({1.0}, 0.1, 10.0, 2);
    r.params.equilibration_rounds = equilibration_rounds;
    r.params.sample_every = sample_every;
    r.series.resize(2);
    r.visits.resize(1);
    return r;
}

/// One column of two rows (replicas 0 and 1), 10 samples every 10 rounds after 5 equilibration rounds:
/// sample t is taken at the end of round 15 + 10 t. The bottom holds replica 0 for samples 0-4 and
/// replica 1 for 5-9; sample t is in state t % 2.
ExchangeResult two_replica_run(std::vector<std::int64_t> first_top) {
    ExchangeResult r = one_column(5, 10);
    r.states = {test::synthetic_state(0.0, 0.0), test::synthetic_state(1.0, 0.0)};
    r.states[0].count = r.states[1].count = 5;
    for (int t = 0; t < 10; ++t) {
        r.series[0].E.push_back(t);
        r.series[0].E_jammed.push_back(0.5 * t);
        r.series[0].replica.push_back(t < 5 ? 0 : 1);
        r.series[1].E.push_back(-t);
        r.series[1].E_jammed.push_back(0);
        r.series[1].replica.push_back(t < 5 ? 1 : 0);
        r.visits[0].push_back(t % 2);
    }
    r.first_top_round = std::move(first_top);
    return r;
}

}  // namespace

TEST_CASE("without_start_memory: a bottom sample stays only if its replica was at the top before its round") {
    // Replica 0 first at the top at the end of round 35 (sample 2's round): samples 0-2 go, 3-4 stay.
    // Replica 1 started there (round 0): all its samples stay.
    const ExchangeResult r = without_start_memory(two_replica_run({35, 0}));
    REQUIRE(r.start_memory_samples == std::vector<std::size_t>{3});
    CHECK(r.series[0].E == std::vector<double>{3, 4, 5, 6, 7, 8, 9});
    CHECK(r.series[0].E_jammed == std::vector<double>{1.5, 2, 2.5, 3, 3.5, 4, 4.5});
    CHECK(r.series[0].replica == std::vector<std::int32_t>{0, 0, 1, 1, 1, 1, 1});
    CHECK(r.visits[0] == std::vector<std::int32_t>{1, 0, 1, 0, 1, 0, 1});
    CHECK(r.series[1].E.size() == 10);  // the other rows are left as they are
    // The states' counts are the kept visits: 4 of state 0 and 3 of state 1 (codes 1, 0, 1, 0, 1, 0, 1).
    REQUIRE(r.states.size() == 2);
    CHECK(r.states[0].count == 3);
    CHECK(r.states[1].count == 4);
    // A replica that never reached the top (-1) loses every sample; one at round 34 keeps sample 2.
    CHECK(without_start_memory(two_replica_run({34, -1})).series[0].E == std::vector<double>{2, 3, 4});
    // No first-top record (a result not made by run_exchange): unchanged.
    const ExchangeResult same = without_start_memory(two_replica_run({}));
    CHECK(same.series[0].E.size() == 10);
    CHECK(same.start_memory_samples == std::vector<std::size_t>{0});
    CHECK_THROWS_AS(without_start_memory(two_replica_run({1, 2, 3})), InputError);
}

TEST_CASE("without_start_memory: the column's average is the equilibrium one once a start basin's samples go") {
    // One column of 2 rows; two states of equal flat weight at E = 0 and 1. Replica 0 starts in a third
    // state at E = 5 and keeps it for its first 40 bottom samples (before it reaches the top); afterwards
    // both replicas alternate between the two states. The raw mean must be 0.5 without the start state.
    ExchangeResult r = one_column(0, 1);
    r.states = {test::synthetic_state(0.0, 0.0), test::synthetic_state(1.0, 0.0), test::synthetic_state(5.0, 0.0)};
    const int n = 400;
    for (int t = 0; t < n; ++t) {
        const bool stuck = t < 40;
        const int replica = stuck ? 0 : (t / 20) % 2;
        const int state = stuck ? 2 : (t / 5) % 2;
        r.series[0].E.push_back(r.states[std::size_t(state)].analysis.E);
        r.series[0].E_jammed.push_back(0);
        r.series[0].replica.push_back(replica);
        r.series[1].E.push_back(0);
        r.series[1].E_jammed.push_back(0);
        r.series[1].replica.push_back(1 - replica);
        r.visits[0].push_back(state);
    }
    r.round_trips = {5, 5};
    r.first_top_round = {40, 0};  // replica 0 at the top at the end of round 40: sample 39 is the last to go
    const ExchangeAnalysis before = analyse_exchange(r, nullptr, ExchangeAnalysisParams{});
    const ExchangeAnalysis after = analyse_exchange(without_start_memory(r), nullptr, ExchangeAnalysisParams{});
    CHECK(before.columns.at(0).E_raw == Approx((40 * 5.0 + 180 * 1.0) / 400));
    CHECK(after.columns.at(0).samples == 360);
    CHECK(after.columns.at(0).E_raw == Approx(0.5));
}
