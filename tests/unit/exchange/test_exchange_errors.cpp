// The errors of the column averages on synthetic exchange runs of known spread: replicas swap along a
// ladder and keep their basin until it changes at the top; errors over the replicas (cluster_ratio_error)
// against the block bootstrap over time that the columns used before.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "edwards/core/Random.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "SyntheticStates.hpp"

using namespace edwards;

namespace {

/// One column of `U` rungs, `rounds` rounds: neighbouring rungs swap with probability 1/2 (even pairs on
/// even rounds, odd pairs on odd ones), the replica on the top rung draws a new basin with probability
/// 0.03 per round (four rigid states, raw probabilities 0.7, 0.1, 0.1, 0.1, E = 1, 0, 0.5, 2,
/// |det' H| = 1, 8, 8, 8), and the bottom rung's replica and basin are sampled every round. A replica
/// keeps its basin while it wanders below the top, so it brings the same basin to the bottom on several
/// visits, in several time blocks. The round trips are counted as the sampler counts them.
ExchangeResult ladder_run(std::size_t U, long rounds, std::uint64_t seed) {
    const double p[4] = {0.7, 0.1, 0.1, 0.1}, E[4] = {1.0, 0.0, 0.5, 2.0}, det[4] = {1.0, 8.0, 8.0, 8.0};
    ExchangeResult r;
    r.params.ladder = geometric_ladder({1.0}, 1e-3, 1.0, U);
    r.series.resize(U);
    r.visits.resize(1);
    for (int k = 0; k < 4; ++k) r.states.push_back(test::synthetic_state(E[k], std::log(det[k])));
    Random rng(seed);
    auto draw = [&] {
        double u = rng.uniform();
        for (int k = 0; k < 3; ++k) {
            if (u < p[k]) return k;
            u -= p[k];
        }
        return 3;
    };
    std::vector<std::size_t> pos(U);  // pos[rung]: the replica on it
    std::iota(pos.begin(), pos.end(), std::size_t{0});
    std::vector<int> basin(U), end(U, 0);  // end: the ladder end a replica touched last (-1 bottom, +1 top)
    for (auto& b : basin) b = draw();
    r.round_trips.assign(U, 0);
    for (long t = 0; t < rounds; ++t) {
        for (std::size_t k = std::size_t(t % 2); k + 1 < U; k += 2)
            if (rng.uniform() < 0.5) std::swap(pos[k], pos[k + 1]);
        if (rng.uniform() < 0.03) basin[pos[U - 1]] = draw();
        if (end[pos[0]] == 1) ++r.round_trips[pos[0]];
        end[pos[0]] = -1;
        if (end[pos[U - 1]] == -1) end[pos[U - 1]] = 1;
        r.visits[0].push_back(basin[pos[0]]);
        r.series[0].E.push_back(E[basin[pos[0]]]);
        r.series[0].E_jammed.push_back(0.1);
        r.series[0].replica.push_back(std::int32_t(pos[0]));
    }
    r.rounds_done = rounds;
    return r;
}

struct Calibration {
    double ratio_raw = 0, ratio_flat = 0;  ///< sqrt(mean err^2) / SD of the values over the seeds
    int covered_raw = 0, covered_flat = 0;  ///< runs within 1.96 errors of the mean over all seeds
};

Calibration calibrate(const std::vector<ColumnEstimate>& c) {
    const double K = double(c.size());
    double m_raw = 0, m_flat = 0, v_raw = 0, v_flat = 0, e_raw = 0, e_flat = 0;
    for (const auto& x : c) m_raw += x.E_raw / K, m_flat += x.E_flat / K;
    for (const auto& x : c) {
        v_raw += (x.E_raw - m_raw) * (x.E_raw - m_raw) / (K - 1);
        v_flat += (x.E_flat - m_flat) * (x.E_flat - m_flat) / (K - 1);
        e_raw += x.E_raw_err * x.E_raw_err / K;
        e_flat += x.E_flat_err * x.E_flat_err / K;
    }
    Calibration out{std::sqrt(e_raw / v_raw), std::sqrt(e_flat / v_flat), 0, 0};
    for (const auto& x : c) {
        out.covered_raw += std::abs(x.E_raw - m_raw) <= 1.96 * x.E_raw_err;
        out.covered_flat += std::abs(x.E_flat - m_flat) <= 1.96 * x.E_flat_err;
    }
    return out;
}

}  // namespace

// 400 runs of 24 replicas over 8000 rounds (about 6 round trips per replica, as exchange_quick.toml's
// 5). The truth is the spread of the 400 values (its relative error 1/sqrt(2 * 399) = 3.5%; with the
// scatter of the errors the ratio is good to about 5%): the errors over the replicas must match it within
// [0.85, 1.15] (3 sigma). The block bootstrap over time (8 blocks here) treats blocks that share the
// replicas' basins as independent and falls short. Measured: over the replicas raw 1.03, flat 0.99,
// 1.96-error intervals covering 380 and 367 of 400 (t_23 = 2.07 would give 95%); time blocks raw 0.64,
// flat 0.63, covering 305 and 292. (In exchange_quick.toml the time blocks erred the other way, flat
// errors 1.3-1.5 times the spread: ExchangeAnalysisParams::min_error_replicas.)
TEST_CASE("analyse_exchange: errors over the replicas match the spread of independent runs; time blocks do not") {
    const int seeds = 400;
    ExchangeAnalysisParams by_replica, by_time;
    by_time.min_error_replicas = 1000;  // more than the run has: the block bootstrap over time
    std::vector<ColumnEstimate> rep, blk;
    for (int s = 0; s < seeds; ++s) {
        const ExchangeResult r = ladder_run(24, 8000, 7000 + std::uint64_t(s));
        const ColumnEstimate a = analyse_exchange(r, nullptr, by_replica).columns.at(0);
        const ColumnEstimate b = analyse_exchange(r, nullptr, by_time).columns.at(0);
        REQUIRE(a.error_replicas == 24);
        REQUIRE(b.error_replicas == 0);
        CHECK(a.E_raw == b.E_raw);  // the same values, other errors
        CHECK(a.E_flat == b.E_flat);
        rep.push_back(a);
        blk.push_back(b);
    }
    const Calibration n = calibrate(rep), o = calibrate(blk);
    INFO("replicas: raw " << n.ratio_raw << ", flat " << n.ratio_flat << ", covered " << n.covered_raw << ", "
                          << n.covered_flat << "; time blocks: raw " << o.ratio_raw << ", flat " << o.ratio_flat
                          << ", covered " << o.covered_raw << ", " << o.covered_flat);
    CHECK(n.ratio_raw == Approx(1.0).margin(0.15));
    CHECK(n.ratio_flat == Approx(1.0).margin(0.15));
    CHECK(o.ratio_raw < 0.75);
    CHECK(o.ratio_flat < 0.75);
    // 95% intervals: 380 of 400 expected, binomial sd 4.4; 360 is 4.5 sd below.
    CHECK(n.covered_raw >= 360);
    CHECK(n.covered_flat >= 360);
    CHECK(o.covered_flat < 340);
}
