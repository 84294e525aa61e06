// The exchange target's look at a run so far (ExchangeTarget.hpp): the ratios it computes from X_E and the
// prediction check, the next block's rounds, and the outcome the summary reports.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "edwards/protocol/ExchangeTarget.hpp"

using namespace edwards;

namespace {

const double inf = std::numeric_limits<double>::infinity();

/// An estimate whose method error is `X_err_method`; its total error (with a target energy's own,
/// through the slope) is twice that, which the target must not use.
CompactivityEstimate estimate(const char* measure, double X, double X_err_method, bool found = true) {
    CompactivityEstimate e;
    e.measure = measure;
    e.X = X;
    e.X_err_method = X_err_method;
    e.X_err = 2 * X_err_method;
    e.outcome = found ? "found" : "target below the range";
    return e;
}

/// Columns whose raw prediction checks have the z `z` and whose flat ones `z_flat` (0 where not given).
ExchangeAnalysis columns_with_z(const std::vector<double>& z, double sigma, const std::vector<double>& z_flat = {}) {
    ExchangeAnalysis a;
    a.prediction_sigma = sigma;
    for (std::size_t k = 0; k < z.size(); ++k) {
        ColumnEstimate c;
        c.E_raw_predicted_z = z[k];
        c.prediction_ok = !(std::abs(z[k]) > sigma);
        c.E_flat_predicted_z = k < z_flat.size() ? z_flat[k] : 0.0;
        c.flat_prediction_ok = !(std::abs(c.E_flat_predicted_z) > sigma);
        a.columns.push_back(c);
    }
    return a;
}

}  // namespace

TEST_CASE("exchange_target_ratios: flat X_E's relative method error over its target, |z| over the prediction threshold") {
    const std::vector<CompactivityEstimate> c = {estimate("flat", 2.0e-5, 0.4e-5), estimate("raw", 1.0e-5, 0.9e-5),
                                               estimate("flat", 3.0e-5, 0.3e-5)};
    const ExchangeAnalysis a = columns_with_z({1.0, -3.0}, 2.5);
    ExchangeTarget t;
    t.rel_error_X_E = 0.1;
    // 20% and 10% relative on the flat measure (the raw one is not a target): 2 and 1.
    std::vector<double> r = exchange_target_ratios(t, a, c);
    REQUIRE(r.size() == 2);
    CHECK(r[0] == Approx(2.0));
    CHECK(r[1] == Approx(1.0));
    t.prediction = true;
    r = exchange_target_ratios(t, a, c);
    REQUIRE(r.size() == 4);
    CHECK(r[2] == Approx(0.4));
    CHECK(r[3] == Approx(1.2));
    // A column's ratio is its larger |z| of the raw and the flat check.
    r = exchange_target_ratios(t, columns_with_z({1.0, -3.0}, 2.5, {-2.0, 0.5}), c);
    REQUIRE(r.size() == 4);
    CHECK(r[2] == Approx(0.8));
    CHECK(r[3] == Approx(1.2));
    // No root, or a column without either z: not met (nothing to claim yet).
    t.rel_error_X_E = 0;
    r = exchange_target_ratios(t, columns_with_z({NAN}, 2.5), {});
    REQUIRE(r.size() == 1);
    CHECK(r[0] == inf);
    r = exchange_target_ratios(t, columns_with_z({0.5}, 2.5, {NAN}), {});
    REQUIRE(r.size() == 1);
    CHECK(r[0] == inf);
    t.rel_error_X_E = 0.1;
    t.prediction = false;
    r = exchange_target_ratios(t, a, {estimate("flat", NAN, NAN, false)});
    REQUIRE(r.size() == 1);
    CHECK(r[0] == inf);
}

TEST_CASE("next_block_rounds: the missing rounds at error ~ rounds^-1/2, clamped to [rounds / 4, rounds]") {
    CHECK(next_block_rounds({0.5, 1.0}, 30000, 30000, 4) == 0);                 // met
    CHECK(next_block_rounds({1.2}, 30000, 30000, 4) == 13200);                  // 30000 (1.44 - 1)
    CHECK(next_block_rounds({1.05}, 30000, 30000, 4) == 7500);                  // 3075, raised to rounds / 4
    CHECK(next_block_rounds({3.0}, 30000, 30000, 4) == 30000);                  // 240000, cut to rounds
    CHECK(next_block_rounds({inf}, 30000, 30000, 4) == 30000);                  // no error yet: a full block
    CHECK(next_block_rounds({1.2, NAN}, 60000, 30000, 4) == 26400);             // NaN ignored; 60000 x 0.44
    CHECK(next_block_rounds({1.01}, 16, 16, 10) == 10);                         // at least a sample interval
}

TEST_CASE("exchange_target_outcome: met only where every ratio is, with the rounds and cost of the run") {
    ExchangeResult r;
    r.params.ladder = geometric_ladder({1e-3, 2e-3}, 1e-5, 1.0, 3);  // 6 rungs
    r.params.equilibration_rounds = 100;
    r.params.rounds = 1000;
    r.params.max_rounds = 4000;
    r.params.steps_per_round = 10;
    r.rounds_done = 100 + 2500;
    r.extension_blocks = 2;
    r.atom_steps = 6.0 * 2600 * 10 * 6;  // N = 6
    r.wall_seconds = 12.5;
    ExchangeTarget t;
    t.rel_error_X_E = 0.1;
    t.prediction = true;
    const std::vector<CompactivityEstimate> c = {estimate("flat", 2.0e-5, 0.15e-5)};
    ExchangeTargetOutcome o = exchange_target_outcome(t, r, columns_with_z({1.0, 2.0}, 2.5), c);
    CHECK(o.met);
    CHECK(o.stopped_by == "target");
    CHECK(o.rel_error_X_E == Approx(0.075));
    CHECK(o.prediction_ok);
    CHECK(o.blocks == 2);
    CHECK(o.production_rounds == 2500);
    CHECK(o.max_rounds == 4000);
    CHECK(o.cost.steps == 2600 * 10 * 6);
    CHECK(o.cost.atom_steps == 6L * 2600 * 10 * 6);
    CHECK(o.cost.wall_seconds == 12.5);
    // The flat check alone off (the raw one within): not met.
    const ExchangeTargetOutcome flat_off = exchange_target_outcome(t, r, columns_with_z({1.0, 2.0}, 2.5, {0.3, 2.7}), c);
    CHECK_FALSE(flat_off.met);
    CHECK_FALSE(flat_off.prediction_ok);
    o = exchange_target_outcome(t, r, columns_with_z({1.0, -2.6}, 2.5), c);
    CHECK_FALSE(o.met);
    CHECK_FALSE(o.prediction_ok);
    CHECK(o.stopped_by == "max_rounds");
    nlohmann::json j = nlohmann::json::array({{{"measure", "flat"}}, {{"measure", "raw"}}});
    annotate_estimates(j, {estimate("flat", 2.0e-5, 0.3e-5), estimate("raw", 1.0e-5, 0.01e-5)}, o);
    CHECK(j[0].at("target_met") == false);
    CHECK(j[0].at("rel_error").get<double>() == Approx(0.15));
    CHECK(j[0].at("cost").at("steps") == 2600 * 10 * 6);
    CHECK_FALSE(j[1].contains("target_met"));  // the raw measure is not a target
    const nlohmann::json s = exchange_target_json(o);
    CHECK(s.at("target_met") == false);
    CHECK(s.at("stopped_by") == "max_rounds");
    CHECK(s.at("production_rounds") == 2500);
}
