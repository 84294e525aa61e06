// The analysis of an exchange run: raw and flat averages of the bottom visits, the verdict without round
// trips, the exact values from a reference count.
#include <catch2/catch.hpp>
#include <cmath>

#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "SyntheticStates.hpp"

using namespace edwards;

namespace {

/// A run whose bottom rung visited two rigid states (E 1 and 2, ln|det' H| 0 and ln 3) in turn.
ExchangeResult two_state_run(long trips) {
    ExchangeResult r;
    r.params.ladder = geometric_ladder({1.0}, 0.1, 1.0, 2);
    r.series.resize(2);
    r.visits.resize(1);
    for (int k = 0; k < 2; ++k) r.states.push_back(test::synthetic_state(1.0 + k, k == 0 ? 0.0 : std::log(3.0)));
    for (int t = 0; t < 400; ++t) {
        const int code = t % 4 == 3 ? visit_saddle : (t / 4) % 2;  // a saddle every 4th sample
        r.visits[0].push_back(code);
        r.series[0].E.push_back(code >= 0 ? 1.0 + code : 5.0);
        r.series[0].E_jammed.push_back(0.1);
        r.series[0].replica.push_back(0);
    }
    r.round_trips = {trips, trips};
    r.rounds_done = 400;
    return r;
}

}  // namespace

TEST_CASE("analyse_exchange: raw mean over rigid visits, flat mean weighed by |det' H|, saddles counted") {
    const ExchangeAnalysis a = analyse_exchange(two_state_run(10), nullptr, ExchangeAnalysisParams{});
    REQUIRE(a.columns.size() == 1);
    const ColumnEstimate& c = a.columns[0];
    CHECK(c.rigid == 300);
    CHECK(c.saddle == 100);
    CHECK(c.distinct_states == 2);
    // Equal visits of E = 1 and E = 2: raw 1.5; weights 1 and 3: flat (1 + 6) / 4 = 1.75.
    CHECK(c.E_raw == Approx(1.5).epsilon(1e-14));
    CHECK(c.E_flat == Approx(1.75).epsilon(1e-14));
    CHECK(std::isfinite(c.E_raw_err));
    CHECK(a.equilibrated);
}

TEST_CASE("analyse_exchange: without a round trip the verdict says so and gives no equilibrium number") {
    const ExchangeAnalysis a = analyse_exchange(two_state_run(0), nullptr, ExchangeAnalysisParams{});
    CHECK_FALSE(a.any_round_trip);
    CHECK(std::isnan(a.columns[0].E_raw));
    CHECK(std::isnan(a.columns[0].E_flat));
    CHECK(a.verdict.find("no round trip") != std::string::npos);
}

TEST_CASE("analyse_exchange: exact values from the reference count's weights") {
    const ExchangeResult r = two_state_run(10);
    EnumerationResult ref;
    ref.states = r.states;
    ref.states[0].automorphisms = 1;
    ref.states[1].automorphisms = 2;  // flat weights 48 and 24
    ref.outcome = {0, 1};
    const ExchangeAnalysis a = analyse_exchange(r, &ref, ExchangeAnalysisParams{});
    const ColumnEstimate& c = a.columns[0];
    // T* = 1: flat weights 48 e^-1 and 24 e^-2; raw ones divided by |det' H| = 1 and 3.
    const double w0 = 48 * std::exp(-1.0), w1 = 24 * std::exp(-2.0);
    CHECK(c.E_flat_exact == Approx((w0 + 2 * w1) / (w0 + w1)).epsilon(1e-12));
    CHECK(c.E_raw_exact == Approx((w0 + 2 * w1 / 3) / (w0 + w1 / 3)).epsilon(1e-12));
    CHECK(c.reference_visits == std::vector<std::size_t>{150, 150});
    CHECK(c.unknown == 0);
    // One column: 3 comparisons at 5% family-wise, each at 5% / 3 (two-sided for <E>: Phi^-1(1 - 0.05 / 6)).
    CHECK(a.exact_p_min == Approx(0.05 / 3).epsilon(1e-14));
    CHECK(a.exact_sigma == Approx(2.3939797998185104).epsilon(1e-10));
    CHECK(c.raw_ok == (std::abs(c.E_raw - c.E_raw_exact) <= a.exact_sigma * c.E_raw_err));
    CHECK(c.frequencies_ok == (c.chi2_p > a.exact_p_min));
    ExchangeAnalysisParams four;  // the family grows with the columns: 2 columns, 6 comparisons
    four.exact_alpha = 0.05;
    ExchangeResult r2 = r;
    r2.params.ladder = geometric_ladder({1.0, 2.0}, 0.1, 1.0, 2);
    r2.series.resize(4);
    r2.visits.resize(2);
    r2.visits[1] = r2.visits[0];
    r2.series[2] = r2.series[0];
    CHECK(analyse_exchange(r2, &ref, four).exact_sigma == Approx(2.6382572734767).epsilon(1e-10));
}

TEST_CASE("analyse_exchange: the top row's basins that the bottom never weighed, with their predicted share and shift") {
    ExchangeResult r = two_state_run(10);
    for (std::size_t t = 0; t < r.visits[0].size(); ++t)  // irregular visits, so that <E>_raw has an error
        if (r.visits[0][t] >= 0) {
            r.visits[0][t] = ((t * 2654435761u) >> 9) % 3 == 0 ? 1 : 0;
            r.series[0].E[t] = 1.0 + r.visits[0][t];
        }
    // The top row found the bottom's first state again and a third one, E = 3, that the bottom never
    // visited (ln|det' H| = ln 2, |Aut| = 2: flat weight 24).
    r.top_states = {r.states[0], test::synthetic_state(3.0, std::log(2.0))};
    r.top_states[1].automorphisms = 2;
    r.top_basins = {{0, 1, 0, 1, visit_saddle}};
    r.top_replicas = {{0, 0, 0, 0, 0}};
    ExchangeAnalysisParams prm;
    const ExchangeAnalysis a = analyse_exchange(r, nullptr, prm);
    const ColumnEstimate& c = a.columns[0];
    REQUIRE(c.top_unseen.size() == 1);
    // T* = 1, raw weights (48 / |Aut|) e^{-E} / |det' H|: 48 e^-1, 48 e^-2 / 3 seen, 24 e^-3 / 2 unseen.
    const double w0 = 48 * std::exp(-1.0), w1 = 16 * std::exp(-2.0), wx = 12 * std::exp(-3.0);
    const double p = wx / (w0 + w1 + wx);
    CHECK(c.top_unseen[0].E == 3.0);
    CHECK(c.top_unseen[0].predicted_share == Approx(p).epsilon(1e-12));
    CHECK(c.top_unseen[0].predicted_shift == Approx(p * (3.0 - c.E_raw)).epsilon(1e-12));
    CHECK(c.top_unseen_shift == c.top_unseen[0].predicted_shift);
    // The verdict names the column where the shift reaches the threshold (in errors of <E>_raw), only there.
    const double z = c.top_unseen_shift / c.E_raw_err;
    REQUIRE(z > 0);
    prm.unseen_shift_sigmas = 0.5 * z;
    CHECK(analyse_exchange(r, nullptr, prm).verdict.find("basin(s) its bottom never weighed") != std::string::npos);
    prm.unseen_shift_sigmas = 2 * z;
    CHECK(analyse_exchange(r, nullptr, prm).verdict.find("never weighed") == std::string::npos);
    // A top row that found only what the bottom weighed reports nothing.
    r.top_basins = {{0, 0, 0, 0, 0}};
    CHECK(analyse_exchange(r, nullptr, prm).columns[0].top_unseen.empty());
}

TEST_CASE("analyse_exchange: <E>_raw against what the basins found predict, and the verdict at its threshold") {
    ExchangeResult r = two_state_run(10);
    // Visits of E = 1 and E = 2 in the shares 0.75 / 0.25, irregular so that <E>_raw has an error.
    for (std::size_t t = 0; t < r.visits[0].size(); ++t)
        if (r.visits[0][t] >= 0) {
            r.visits[0][t] = ((t * 2654435761u) >> 9) % 4 == 0 ? 1 : 0;
            r.series[0].E[t] = 1.0 + r.visits[0][t];
        }
    // The top row found a third basin (E = 3, ln|det' H| = ln 2, |Aut| = 2) the bottom never weighed.
    r.top_states = {r.states[0], test::synthetic_state(3.0, std::log(2.0))};
    r.top_states[1].automorphisms = 2;
    r.top_basins = {{0, 1, visit_saddle}};
    r.top_replicas = {{0, 0, 0}};
    ExchangeAnalysisParams prm;
    const ExchangeAnalysis a = analyse_exchange(r, nullptr, prm);
    const ColumnEstimate& c = a.columns[0];
    // T* = 1, raw weights (48 / |Aut|) e^{-E} / |det' H| over the three: 48 e^-1, 16 e^-2, 12 e^-3.
    const double w0 = 48 * std::exp(-1.0), w1 = 16 * std::exp(-2.0), wx = 12 * std::exp(-3.0);
    CHECK(c.predicted_basins == 3);
    CHECK(c.E_raw_predicted == Approx((w0 + 2 * w1 + 3 * wx) / (w0 + w1 + wx)).epsilon(1e-12));
    // One column: the threshold is Phi^-1(1 - alpha / 2), 1.96 at 5%; four columns: 2.50.
    CHECK(a.prediction_sigma == Approx(1.959963984540054).epsilon(1e-10));
    const double z = (c.E_raw - c.E_raw_predicted) / c.E_raw_err;
    REQUIRE(std::isfinite(z));
    REQUIRE(std::abs(z) > 0.1);
    CHECK(c.E_raw_predicted_z == z);
    CHECK(c.prediction_ok == (std::abs(z) <= a.prediction_sigma));
    prm.prediction_alpha = std::erfc(0.5 * std::abs(z) / std::sqrt(2.0));  // threshold |z| / 2: flagged
    const ExchangeAnalysis flagged = analyse_exchange(r, nullptr, prm);
    CHECK(flagged.prediction_sigma == Approx(0.5 * std::abs(z)).epsilon(1e-9));
    CHECK(flagged.verdict.find("basins predict") != std::string::npos);
    CHECK_FALSE(flagged.columns[0].prediction_ok);
    prm.prediction_alpha = std::erfc(2 * std::abs(z) / std::sqrt(2.0));  // threshold 2 |z|: not flagged
    const ExchangeAnalysis quiet = analyse_exchange(r, nullptr, prm);
    CHECK(quiet.verdict.find("basins predict") == std::string::npos);
    CHECK(quiet.columns[0].prediction_ok);
    // Without top samples the prediction is over the bottom's own states: its visit shares against their
    // weights.
    r.top_basins.clear();
    r.top_replicas.clear();
    const ColumnEstimate own = analyse_exchange(r, nullptr, prm).columns[0];
    CHECK(own.predicted_basins == 2);
    CHECK(own.E_raw_predicted == Approx((w0 + 2 * w1) / (w0 + w1)).epsilon(1e-12));
    ExchangeResult r4 = r;  // the family grows with the columns
    r4.params.ladder = geometric_ladder({1.0, 2.0, 3.0, 4.0}, 0.1, 1.0, 2);
    r4.series.resize(8);
    r4.visits.assign(4, r.visits[0]);
    for (std::size_t m = 1; m < 4; ++m) r4.series[2 * m] = r4.series[0];
    CHECK(analyse_exchange(r4, nullptr, ExchangeAnalysisParams{}).prediction_sigma ==
          Approx(2.497705474412374).epsilon(1e-10));
}

TEST_CASE("analyse_exchange: <E>_flat against the flat weights of the same basins, which a stiff unseen basin moves") {
    ExchangeResult r = two_state_run(10);
    // Visits of E = 1 and E = 2 in the shares 0.75 / 0.25, and |det' H| of the second 3 / e, so that the
    // raw measure's shares, (48 e^-1) : (48 e^-2 e / 3), are 0.75 / 0.25 too: the raw check holds.
    r.states[1] = test::synthetic_state(2.0, std::log(3.0) - 1.0);
    for (std::size_t t = 0; t < r.visits[0].size(); ++t)
        if (r.visits[0][t] >= 0) {
            r.visits[0][t] = ((t * 2654435761u) >> 9) % 4 == 0 ? 1 : 0;
            r.series[0].E[t] = 1.0 + r.visits[0][t];
        }
    // The top row found a stiff basin (E = 1.5, |det' H| = 1e4) the bottom never weighed: it hardly moves
    // the raw prediction (its raw weight is 1e-4 of its flat one), but takes a third of the flat one.
    r.top_states = {r.states[0], test::synthetic_state(1.5, std::log(1e4))};
    r.top_basins = {{0, 1, visit_saddle}};
    r.top_replicas = {{0, 0, 0}};
    ExchangeAnalysisParams prm;
    const ExchangeAnalysis a = analyse_exchange(r, nullptr, prm);
    const ColumnEstimate& c = a.columns[0];
    REQUIRE(c.predicted_basins == 3);
    // T* = 1, flat weights 48 e^{-E} over the three basins.
    const double f0 = std::exp(-1.0), f1 = std::exp(-2.0), fx = std::exp(-1.5);
    CHECK(c.E_flat_predicted == Approx((f0 + 2 * f1 + 1.5 * fx) / (f0 + f1 + fx)).epsilon(1e-12));
    const double z_flat = (c.E_flat - c.E_flat_predicted) / c.E_flat_err;
    REQUIRE(std::isfinite(z_flat));
    CHECK(c.E_flat_predicted_z == z_flat);
    CHECK(c.flat_prediction_ok == (std::abs(z_flat) <= a.prediction_sigma));
    // The flat check sees what the raw one does not: a threshold between the two flags only the flat.
    const double z_raw = c.E_raw_predicted_z;
    REQUIRE(std::abs(z_flat) > 3 * std::abs(z_raw));
    const double between = std::sqrt(std::abs(z_flat * z_raw)) + 0.5 * std::abs(z_raw);
    prm.prediction_alpha = std::erfc(between / std::sqrt(2.0));
    const ExchangeAnalysis flagged = analyse_exchange(r, nullptr, prm);
    REQUIRE(flagged.prediction_sigma == Approx(between).epsilon(1e-9));
    CHECK(flagged.columns[0].prediction_ok);
    CHECK_FALSE(flagged.columns[0].flat_prediction_ok);
    CHECK(flagged.verdict.find("<E>_flat is") != std::string::npos);
    CHECK(flagged.verdict.find("<E>_raw is") == std::string::npos);
    // Without the top's basin the flat prediction is over the bottom's own states and holds as the raw one.
    r.top_basins = {{0, 0, 0}};
    const ColumnEstimate own = analyse_exchange(r, nullptr, prm).columns[0];
    CHECK(own.E_flat_predicted == Approx((f0 + 2 * f1) / (f0 + f1)).epsilon(1e-12));
    CHECK(own.flat_prediction_ok);
    // No round trip: both z withdrawn and neither check flags.
    const ColumnEstimate none = analyse_exchange(two_state_run(0), nullptr, prm).columns[0];
    CHECK(std::isnan(none.E_flat_predicted_z));
    CHECK(none.flat_prediction_ok);
}
