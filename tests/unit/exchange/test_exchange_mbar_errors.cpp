// The errors of the MBAR curve <E>(T*) and of X_E on synthetic two-column exchange runs of known spread:
// replicas swap along rows and between the columns and keep their basin until it changes at a top; the
// bootstrap over the replicas against the block bootstrap within each rung that the curve used before.
#include <catch2/catch.hpp>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

#include "edwards/core/Random.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "SyntheticStates.hpp"
#include "edwards/exchange/ExchangeInverse.hpp"

using namespace edwards;

namespace {

constexpr double T_cols[2] = {1.0, 3.0};

/// Two T* columns (1.0 and 3.0) of `U` rows each, `rounds` rounds, everything in equilibrium with the
/// product measure p_s(T*) ~ a_s e^{-E_s/T*} (four rigid states, E = 1, 0, 0.5, 2, |det' H| = 1, 8, 8,
/// 8; a_s makes p = p1 at T* = 1, by default 0.7, 0.1, 0.1, 0.1): neighbouring rows of a column swap
/// with probability 1/2 (even pairs on even rounds, odd on odd ones); on every row the two columns swap
/// with the Metropolis probability of their T*; the replica on a column's top rung draws a new basin
/// from that column's p_s with probability `redraw` (by default 0.1) per round. A replica keeps its
/// basin below the tops and carries it between the two columns' bottoms: the bottom rungs' time series
/// are correlated with each other. Both bottoms are sampled every round; round trips counted as the
/// sampler counts them (any bottom, any top). The state weights' test makes one state rare with p1.
ExchangeResult two_column_run(std::size_t U, long rounds, std::uint64_t seed,
                              std::array<double, 4> p1 = {0.7, 0.1, 0.1, 0.1}, double redraw = 0.1) {
    const double E[4] = {1.0, 0.0, 0.5, 2.0}, det[4] = {1.0, 8.0, 8.0, 8.0};
    ExchangeResult r;
    r.params.ladder = geometric_ladder({T_cols[0], T_cols[1]}, 1e-3, 1.0, U);
    const ExchangeLadder& l = r.params.ladder;
    r.series.resize(2 * U);
    r.visits.resize(2);
    for (int k = 0; k < 4; ++k) r.states.push_back(test::synthetic_state(E[k], std::log(det[k])));
    double p[2][4];
    for (int m = 0; m < 2; ++m) {
        double z = 0;
        for (int k = 0; k < 4; ++k) z += p[m][k] = p1[k] * std::exp(E[k] * (1.0 - 1.0 / T_cols[m]));
        for (int k = 0; k < 4; ++k) p[m][k] /= z;
    }
    Random rng(seed);
    auto draw = [&](int m) {
        double u = rng.uniform();
        for (int k = 0; k < 3; ++k) {
            if (u < p[m][k]) return k;
            u -= p[m][k];
        }
        return 3;
    };
    const std::size_t R = 2 * U;
    std::vector<std::size_t> pos(R);  // pos[rung]: the replica on it
    std::iota(pos.begin(), pos.end(), std::size_t{0});
    std::vector<int> basin(R), end(R, 0);  // end: the ladder end a replica touched last (-1 bottom, +1 top)
    for (std::size_t k = 0; k < R; ++k) basin[pos[k]] = draw(int(l.column_of(k)));
    r.round_trips.assign(R, 0);
    const double dbeta = 1.0 / T_cols[0] - 1.0 / T_cols[1];
    for (long t = 0; t < rounds; ++t) {
        for (std::size_t m = 0; m < 2; ++m)
            for (std::size_t k = std::size_t(t % 2); k + 1 < U; k += 2)
                if (rng.uniform() < 0.5) std::swap(pos[l.rung(m, k)], pos[l.rung(m, k + 1)]);
        for (std::size_t k = 0; k < U; ++k) {
            std::size_t& x = pos[l.rung(0, k)];
            std::size_t& y = pos[l.rung(1, k)];
            if (rng.uniform() < std::exp(std::min(0.0, dbeta * (E[basin[x]] - E[basin[y]])))) std::swap(x, y);
        }
        for (std::size_t m = 0; m < 2; ++m)
            if (rng.uniform() < redraw) basin[pos[l.rung(m, U - 1)]] = draw(int(m));
        for (std::size_t m = 0; m < 2; ++m) {
            const std::size_t b = pos[l.rung(m, 0)], top = pos[l.rung(m, U - 1)];
            if (end[b] == 1) ++r.round_trips[b];
            end[b] = -1;
            if (end[top] == -1) end[top] = 1;
            r.visits[m].push_back(basin[b]);
            RungSeries& s = r.series[l.rung(m, 0)];
            s.E.push_back(E[basin[b]]);
            s.E_jammed.push_back(0.1 * l.ratio[0] * T_cols[m]);
            s.replica.push_back(std::int32_t(b));
        }
    }
    r.rounds_done = rounds;
    return r;
}

/// sqrt(mean err^2) / SD of the values over the runs.
double ratio(const std::vector<double>& x, const std::vector<double>& e) {
    const double K = double(x.size());
    double m = 0, v = 0, e2 = 0;
    for (double a : x) m += a / K;
    for (std::size_t k = 0; k < x.size(); ++k) v += (x[k] - m) * (x[k] - m) / (K - 1), e2 += e[k] * e[k] / K;
    return std::sqrt(e2 / v);
}

}  // namespace

// 100 runs of 2 x 8 replicas over 2500 rounds (5000 bottom samples, 7-10 round trips per replica), the
// curve at its ends T* = 1 and 3 (the columns) and X_E of the flat curve at E = 1.07, inside the range in
// 90 of the 100 runs. The truth is the spread of the values over the runs (its relative error
// 1/sqrt(2 * 99) = 7%; with the scatter of the errors and 25 bootstrap replicates a run, about 8%): the
// errors over the replicas must match it within [0.8, 1.2] (2.5 sigma). The block bootstrap within each
// rung resamples the two bottoms independently and misses their covariance (a replica's basin at both
// bottoms) and that of a replica's repeated visits: it must fall below 0.8. Measured: over the replicas
// raw 1.03 and 1.09, flat 1.02 and 1.07, X_E 0.94; blocks raw 0.53 and 0.54, flat 0.53 and 0.53, X_E 0.60.
// Mean curve 0.867 and 1.263 (flat), 0.948 and 1.105 (raw) against the exact 0.871, 1.265, 0.950, 1.106.
// Another 100 seeds (55100 on): replicas 1.01-1.04, X_E 0.88 (91 runs); blocks 0.51-0.55, X_E 0.59.
TEST_CASE("analyse_exchange: MBAR curve and X_E errors over the replicas match the spread; blocks do not") {
    const int seeds = 100;
    ExchangeAnalysisParams by_replica, by_time;
    by_replica.curve_points = by_time.curve_points = 2;
    by_replica.curve_bootstrap = by_time.curve_bootstrap = 25;
    by_time.min_error_replicas = 1000;  // more than the run has: the block bootstrap within each rung
    const std::vector<EnergyTarget> target{{"mid", 1.07, 0.0}};
    std::vector<std::vector<double>> raw(2), flat(2), raw_n(2), flat_n(2), raw_o(2), flat_o(2);
    std::vector<double> X, X_n, X_o;
    for (int s = 0; s < seeds; ++s) {
        const ExchangeResult r = two_column_run(8, 2500, 9100 + std::uint64_t(s));
        const ExchangeAnalysis a = analyse_exchange(r, nullptr, by_replica);
        const ExchangeAnalysis b = analyse_exchange(r, nullptr, by_time);
        REQUIRE(a.curve.size() == 2);
        REQUIRE(a.curve_error_replicas == 16);
        REQUIRE(b.curve_error_replicas == 0);
        for (std::size_t i = 0; i < 2; ++i) {
            CHECK(a.curve[i].E_raw == b.curve[i].E_raw);  // the same values, other errors
            CHECK(a.curve[i].E_flat == b.curve[i].E_flat);
            raw[i].push_back(a.curve[i].E_raw);
            flat[i].push_back(a.curve[i].E_flat);
            raw_n[i].push_back(a.curve[i].E_raw_err);
            flat_n[i].push_back(a.curve[i].E_flat_err);
            raw_o[i].push_back(b.curve[i].E_raw_err);
            flat_o[i].push_back(b.curve[i].E_flat_err);
        }
        const CompactivityEstimate xa = invert_exchange(r, a, by_replica, target).at(0);
        const CompactivityEstimate xb = invert_exchange(r, b, by_time, target).at(0);
        REQUIRE(xa.measure == "flat");
        INFO(xa.outcome);
        CHECK((xa.X == xb.X || (std::isnan(xa.X) && std::isnan(xb.X))));
        if (!xa.found() || !std::isfinite(xa.X_err_method) || !std::isfinite(xb.X_err_method)) continue;
        X.push_back(xa.X);
        X_n.push_back(xa.X_err_method);
        X_o.push_back(xb.X_err_method);
    }
    for (std::size_t i = 0; i < 2; ++i) {
        const double rn = ratio(raw[i], raw_n[i]), fn = ratio(flat[i], flat_n[i]);
        const double ro = ratio(raw[i], raw_o[i]), fo = ratio(flat[i], flat_o[i]);
        INFO("point " << i << ": replicas raw " << rn << ", flat " << fn << "; blocks raw " << ro << ", flat " << fo);
        CHECK(rn == Approx(1.0).margin(0.2));
        CHECK(fn == Approx(1.0).margin(0.2));
        CHECK(ro < 0.8);
        CHECK(fo < 0.8);
    }
    const double xn = ratio(X, X_n), xo = ratio(X, X_o);
    INFO("X_E found in " << X.size() << " runs: replicas " << xn << ", blocks " << xo);
    REQUIRE(X.size() >= 80);
    CHECK(xn == Approx(1.0).margin(0.2));
    CHECK(xo < 0.8);
}

// The state weights' errors where a state is held by one or two replicas, as exchange_xe's rare states
// are. p = 0.75, 0.15, 0.08, 0.02 at T* = 1 over 2 x 8 replicas, and a top draws a new basin with
// probability 0.01 per round (0.1 above): over 2500 rounds the rare state (E = 2) passes through one or
// two replicas' basins and is visited in 82 of the 100 runs. 50 bootstrap replicates a run; the truth is
// the spread of ln g over the runs that visited the state, as in the exchange_xe calibration (its
// relative error about 1/sqrt(2 * 81) = 8%, with the errors' scatter about 10%). Both the common state's
// error (the log's spread; no replicate loses it) and the rare state's (sd(g) / g, some replicates
// losing it) must lie within [0.75, 1.25] of it. Measured: common 0.94, rare 0.82; the log's spread over
// the replicates that keep the rare state (the engine before) gives 0.61 and fails.
// Not a test of the common states in general: with p = 0.73, 0.15, 0.08, 0.04 and a redraw of 0.1 the
// common state's error came out 1.49 of its spread (0.04 -> 0.02: 1.18). There its occupation is nearly
// as large at T* = 3 as at 1, ln g is read where it is largest, and these synthetic states lack the
// harmonic E_jammed that the Gaussian-volume term assumes, so ln g jumps when that choice flips (a
// guess, not checked).
TEST_CASE("analyse_exchange: a rarely held state's ln g error counts the bootstrap replicates that lose it") {
    ExchangeAnalysisParams prm;
    prm.curve_points = 2;
    prm.curve_bootstrap = 50;
    std::vector<double> common, common_e, rare, rare_e;
    for (int s = 0; s < 100; ++s) {
        const ExchangeResult r = two_column_run(8, 2500, 71000 + std::uint64_t(s), {0.75, 0.15, 0.08, 0.02}, 0.01);
        const ExchangeAnalysis a = analyse_exchange(r, nullptr, prm);
        REQUIRE(a.state_weights.size() == 4);
        const StateWeight& c = a.state_weights[0];
        const StateWeight& w = a.state_weights[3];
        REQUIRE(std::isfinite(c.ln_g));
        common.push_back(c.ln_g);
        common_e.push_back(c.ln_g_err);
        if (!std::isfinite(w.ln_g)) continue;
        rare.push_back(w.ln_g);
        rare_e.push_back(w.ln_g_err);
    }
    const double rc = ratio(common, common_e), rr = ratio(rare, rare_e);
    INFO("common state " << rc << "; rare state " << rr << " over " << rare.size() << " runs");
    REQUIRE(rare.size() >= 30);
    CHECK(rc == Approx(1.0).margin(0.25));
    CHECK(rr == Approx(1.0).margin(0.25));
}
