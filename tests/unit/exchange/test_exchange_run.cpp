// The exchange driver: independent of the thread count, bitwise across a stop and resume, equipartition
// of E_jammed at the bottom, samples assigned to the states an enumeration finds.
#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <cstring>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/exchange/ExchangeRun.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;

namespace {

const HertzNormal hertz{1.0 / (1.0 - 0.2)};

struct System {
    PeriodicBox box{Vec3(1, 1, 1)};
    std::vector<Particles> starts;
};

/// N = 6 at phi = 0.80 (the exchange_quick system), two random starts quenched to force balance.
const System& system6() {
    static const System s = [] {
        System r;
        const double L = enumeration_box_length(6, 0.818, 0.80);
        r.box = PeriodicBox(Vec3(L, L, L));
        for (std::uint64_t k = 0; k < 2; ++k) {
            Random rng(100 + k);
            Particles p = enumeration_start(6, 0.818, L, rng);
            quench_to_balance(p, r.box, hertz, QuenchParams{});
            r.starts.push_back(p);
        }
        return r;
    }();
    return s;
}

ExchangeParams small_params(int threads) {
    ExchangeParams p;
    p.ladder = geometric_ladder({1e-3, 2e-3}, 1e-5, 1.0, 6);
    p.steps_per_round = 10;
    p.equilibration_rounds = 20;
    p.rounds = 120;
    p.sample_every = 4;
    p.threads = threads;
    p.seed = 9;
    return p;
}

/// Checkpoints into `dir` only when `stop` is raised (and at the end), fingerprint "test".
CheckpointOptions stop_checkpoint(const test::ScratchDir& dir, std::atomic<bool>& stop) {
    CheckpointOptions ck;
    ck.dir = dir.path;
    ck.interval_seconds = 1e9;
    ck.stop = &stop;
    ck.fingerprint = "test";
    return ck;
}

bool same(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void require_identical(const ExchangeResult& a, const ExchangeResult& b) {
    REQUIRE(a.series.size() == b.series.size());
    for (std::size_t k = 0; k < a.series.size(); ++k) {
        REQUIRE(same(a.series[k].E, b.series[k].E));
        REQUIRE(same(a.series[k].E_jammed, b.series[k].E_jammed));
        REQUIRE(a.series[k].replica == b.series[k].replica);
    }
    REQUIRE(a.visits == b.visits);
    REQUIRE(a.round_trips == b.round_trips);
    REQUIRE(a.states.size() == b.states.size());
}

}  // namespace

TEST_CASE("run_exchange: the same numbers on 1 and 2 threads") {
    const System& s = system6();
    const ExchangeResult one = run_exchange(small_params(1), s.starts, s.box, hertz);
    const ExchangeResult two = run_exchange(small_params(2), s.starts, s.box, hertz);
    require_identical(one, two);
    CHECK(one.series[0].E.size() == 30);
    CHECK(one.visits[0].size() == 30);
}

TEST_CASE("run_exchange: a run stopped, checkpointed and resumed is bitwise the uninterrupted one") {
    const System& s = system6();
    const ExchangeParams prm = small_params(2);
    const ExchangeResult whole = run_exchange(prm, s.starts, s.box, hertz);
    test::ScratchDir dir("exchange_resume");
    std::atomic<bool> stop{false};
    CheckpointOptions ck = stop_checkpoint(dir, stop);
    // Stop after round 77 (mid-production, between two samples).
    CHECK_THROWS_AS(run_exchange(prm, s.starts, s.box, hertz, [&](long done, long) { stop = done >= 77; }, &ck),
                    Interrupted);
    REQUIRE(std::filesystem::exists(dir.path / "exchange.ckpt"));
    stop = false;
    ck.resume = true;
    const ExchangeResult resumed = run_exchange(prm, s.starts, s.box, hertz, nullptr, &ck);
    CHECK(resumed.rounds_resumed == 77);
    require_identical(whole, resumed);
    ck.fingerprint = "other scene";
    CHECK_THROWS_AS(run_exchange(prm, s.starts, s.box, hertz, nullptr, &ck), InputError);
}

TEST_CASE("run_exchange: E_jammed at the bottom rung is equipartitioned over the 3N - 3 modes") {
    // Near a balanced state E_jammed = c dx^T H^2 dx over 3N - 3 non-zero modes, so the canonical
    // <E_jammed> / T_aux = (3N - 3) / 2 = 7.5 for N = 6 (to O(T_aux / (c lambda T*)) ~ 1e-3). A wrong force
    // (2cHF) or a wrong velocity rescale after swaps shifts it by far more than the 4 sigma allowed.
    const System& s = system6();
    ExchangeParams prm = small_params(2);
    prm.ladder = geometric_ladder({1e-3}, 1e-5, 1e-3, 8);
    prm.rounds = 3000;
    prm.sample_every = 2;
    const ExchangeResult r = run_exchange(prm, s.starts, s.box, hertz);
    for (std::size_t row : {0u, 1u, 2u}) {
        std::vector<double> x;
        const double Ta = prm.ladder.point(row).T_aux;
        for (double e : r.series[row].E_jammed) x.push_back(e / Ta);
        const BlockingResult b = blocking_analysis(x);
        INFO("row " << row << ": " << b.mean << " +- " << b.standard_error);
        CHECK(std::abs(b.mean - 7.5) < 4 * b.standard_error + 0.02);
    }
    // Every bottom-rung sample was classified (a rigid state, a saddle, ...), none left unassigned.
    std::size_t classified = 0;
    for (auto v : r.visits[0]) classified += v >= visit_rattlers;
    CHECK(classified == r.visits[0].size());
}

TEST_CASE("run_exchange: a run extended by more_rounds is bitwise the run of its final rounds, and the budget clips it") {
    const System& s = system6();
    ExchangeParams prm = small_params(2);  // 120 production rounds
    prm.max_rounds = 400;
    std::vector<long> looked_at;  // production rounds of the result each look saw
    auto more = [&](const ExchangeResult& r) -> long {
        looked_at.push_back(r.rounds_done - prm.equilibration_rounds);
        CHECK(r.series[0].E.size() == static_cast<std::size_t>(looked_at.back() / prm.sample_every));
        CHECK(r.states.size() > 0);  // the look sees the catalogue
        return looked_at.size() <= 2 ? 60 : 0;
    };
    const ExchangeResult extended = run_exchange(prm, s.starts, s.box, hertz, nullptr, nullptr, more);
    CHECK(looked_at == std::vector<long>{120, 180, 240});
    CHECK(extended.extension_blocks == 2);
    CHECK(extended.rounds_done == 20 + 240);
    ExchangeParams longer = small_params(1);
    longer.rounds = 240;
    require_identical(extended, run_exchange(longer, s.starts, s.box, hertz));

    // A look that asks for more than the budget gets what is left, and none once it is spent.
    looked_at.clear();
    prm.max_rounds = 200;
    const ExchangeResult clipped =
        run_exchange(prm, s.starts, s.box, hertz, nullptr, nullptr, [&](const ExchangeResult& r) -> long {
            looked_at.push_back(r.rounds_done - prm.equilibration_rounds);
            return 1000;
        });
    CHECK(looked_at == std::vector<long>{120});
    CHECK(clipped.rounds_done == 20 + 200);
    CHECK(clipped.extension_blocks == 1);
}

TEST_CASE("run_exchange: an extended run stopped inside an extension block resumes it bitwise") {
    const System& s = system6();
    ExchangeParams prm = small_params(2);
    prm.max_rounds = 300;
    auto more = [](const ExchangeResult& r) -> long { return r.rounds_done < 20 + 240 ? 60 : 0; };
    const ExchangeResult whole = run_exchange(prm, s.starts, s.box, hertz, nullptr, nullptr, more);
    REQUIRE(whole.rounds_done == 20 + 240);
    test::ScratchDir dir("exchange_extend_resume");
    std::atomic<bool> stop{false};
    CheckpointOptions ck = stop_checkpoint(dir, stop);
    // Stop after round 190: production 170, inside the first extension (120 -> 180).
    CHECK_THROWS_AS(run_exchange(prm, s.starts, s.box, hertz, [&](long done, long) { stop = done >= 190; }, &ck, more),
                    Interrupted);
    stop = false;
    ck.resume = true;
    const ExchangeResult resumed = run_exchange(prm, s.starts, s.box, hertz, nullptr, &ck, more);
    CHECK(resumed.rounds_resumed == 190);
    CHECK(resumed.extension_blocks == whole.extension_blocks);
    CHECK(resumed.rounds_done == whole.rounds_done);
    require_identical(whole, resumed);
}
