// The stopping rule of a shear measured to a target error: block sizes, the strain and seconds budgets.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "edwards/protocol/ShearTarget.hpp"

using namespace edwards;

TEST_CASE("next_block_strain: the strain error ~ strain^-1/2 projects, clamped to [measure/4, measure]") {
    const double M = 20;
    CHECK(next_block_strain(20, {1.0}, M) == 0);         // met exactly: no block
    CHECK(next_block_strain(20, {0.5, 0.9}, M) == 0);    // all met
    CHECK(next_block_strain(20, {1.1}, M) == Approx(0.25 * M));  // projected 4.2 < 5: the lower clamp
    CHECK(next_block_strain(20, {1.2}, M) == Approx(20 * (1.44 - 1)));  // 8.8: the projection itself
    CHECK(next_block_strain(20, {0.5, 2.0}, M) == Approx(M));  // projected 60: the upper clamp; the worst decides
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(next_block_strain(20, {inf}, M) == Approx(M));  // a zero or non-finite result: one full block
}

TEST_CASE("next_block_samples: in samples, clipped to the strain budget; seconds stop before a block") {
    ShearTarget tg;
    tg.rel_error_T_eff = 0.05;
    tg.max_measure_strain = 50;
    std::string why;
    // 0.01 strain per sample, 2000 done (strain 20), ratio 1.2: 8.8 strain = 880 samples.
    CHECK(next_block_samples(tg, 20, {1.2}, 0.01, 2000, 1.0, why) == 880);
    CHECK(why.empty());
    CHECK(next_block_samples(tg, 20, {0.99}, 0.01, 2000, 1.0, why) == 0);
    CHECK(why == "target");
    // 4700 done: the budget leaves 300 samples of the 2000 a full block would take.
    CHECK(next_block_samples(tg, 20, {3.0}, 0.01, 4700, 1.0, why) == 300);
    CHECK(next_block_samples(tg, 20, {3.0}, 0.01, 5000, 1.0, why) == 0);
    CHECK(why == "max_measure_strain");
    tg.max_wall_seconds = 10;
    CHECK(next_block_samples(tg, 20, {3.0}, 0.01, 2000, 9.9, why) == 2000);
    CHECK(next_block_samples(tg, 20, {3.0}, 0.01, 2000, 10.0, why) == 0);
    CHECK(why == "max_wall_seconds");
    CHECK(next_block_samples(tg, 20, {0.5}, 0.01, 2000, 10.0, why) == 0);
    CHECK(why == "target");  // a met target is reported as met even when the seconds ran out too
}

TEST_CASE("with_errors: relative errors as reported, target_met from them; a zero value cannot meet a target") {
    ShearTarget tg;
    tg.rel_error_T_eff = 0.05;
    const ShearTargetOutcome o = with_errors(tg, {}, 2e-3, 1e-4, 0.0, 0.0);
    REQUIRE(o.T_eff);
    CHECK_FALSE(o.E_mean);  // no target on <E>
    CHECK(o.T_eff->rel_error == Approx(0.05));
    CHECK(o.T_eff->met());  // 1e-4 / 2e-3 is 0.05 in doubles: a target reached exactly is met
    CHECK(o.met());
    tg.rel_error_E = 0.01;
    const ShearTargetOutcome z = with_errors(tg, {}, -2e-3, 2e-4, 0.0, 1e-6);
    CHECK(z.T_eff->rel_error == Approx(0.1));  // |value|
    CHECK_FALSE(z.T_eff->met());
    CHECK(std::isinf(z.E_mean->rel_error));
    CHECK_FALSE(z.met());
}
