// Scene values that used to be clamped or to fail only at the end are refused when read, naming the key.
#include <catch2/catch.hpp>

#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/ExchangeProtocol.hpp"
#include "edwards/protocol/ShearProtocol.hpp"

using namespace edwards;

namespace {
std::string shipped(const std::string& name) { return std::string(EDWARDS_SOURCE_DIR) + "/protocols/" + name; }

template <class F>
std::string error_of(F f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("anneal: a step count times steps_scale past 1e15 is refused, not clamped to one step") {
    Scene s = Scene::from_file(shipped("anneal_seed.toml"));
    s.set_override("anneal.steps_scale=100");
    s.set_override("anneal.trunk.equilibrate.steps=1000000000000000000");
    const std::string msg = error_of([&] { read_anneal_scene(s); });
    CHECK_THAT(msg, Catch::Contains("anneal_seed.toml") && Catch::Contains("anneal.trunk.equilibrate.steps") &&
                        Catch::Contains("anneal.steps_scale") && Catch::Contains("at most 1e+15"));
    Scene ok = Scene::from_file(shipped("anneal_seed.toml"));
    ok.set_override("anneal.steps_scale=100");  // 4e7 x 100 = 4e9 steps: long, but a number a run can hold
    CHECK_NOTHROW(read_anneal_scene(ok));
}

TEST_CASE("shear: fewer samples than the response estimator needs are refused when the scene is read") {
    const std::size_t needed = ResponseOptions{}.min_samples();
    CHECK(needed == 80);  // 8 lags at a largest lag of a tenth of the trajectory
    Scene s = Scene::from_file(shipped("shear_200.toml"));
    s.set_override("shear.samples=" + std::to_string(needed - 1));
    const std::string msg = error_of([&] { read_shear_scene(s); });
    CHECK_THAT(msg, Catch::Contains("shear.samples") && Catch::Contains("[80, 10000000]"));
    Scene ok = Scene::from_file(shipped("shear_200.toml"));
    ok.set_override("shear.samples=" + std::to_string(needed));
    CHECK_NOTHROW(read_shear_scene(ok));
}

TEST_CASE("exchange: a bad ladder or too few samples is refused when the scene is read, naming the key") {
    auto msg_for = [](const std::string& override_text) {
        Scene s = Scene::from_file(shipped("exchange_quick.toml"));
        s.set_override(override_text);
        return error_of([&] { read_exchange_scene(s); });
    };
    CHECK_THAT(msg_for("exchange.T_star=[2e-3, 1e-3]"),
               Catch::Contains("exchange_quick.toml") && Catch::Contains("exchange.T_star") && Catch::Contains("ascending"));
    CHECK_THAT(msg_for("exchange.T_aux_over_T_star=[1.0, 1e-5]"),
               Catch::Contains("exchange.T_aux_over_T_star") && Catch::Contains("bottom < top"));
    CHECK_THAT(msg_for("exchange.rows=1"), Catch::Contains("exchange.rows") && Catch::Contains("at least 2"));
    CHECK_THAT(msg_for("exchange.sample_every=10000"),
               Catch::Contains("exchange.rounds") && Catch::Contains("exchange.sample_every") && Catch::Contains("16"));
    CHECK_THAT(msg_for("exchange.n=300"), Catch::Contains("exchange.n") && Catch::Contains("[2, 256]"));
    // N = 2 has 3 modes, whose harmonic estimate cannot fall below 0.11: a target of 0.05 is refused.
    Scene two = Scene::from_file(shipped("exchange_quick.toml"));
    two.set_override("exchange.n=2");
    two.set_override("exchange.target_acceptance=0.05");
    CHECK_THAT(error_of([&] { read_exchange_scene(two); }),
               Catch::Contains("exchange_quick.toml") && Catch::Contains("exchange.target_acceptance") &&
                   Catch::Contains("floor") && Catch::Contains("exchange.rows"));
    Scene ok = Scene::from_file(shipped("exchange_quick.toml"));
    const ExchangeScene c = read_exchange_scene(ok);
    CHECK(c.exchange.ladder.rows() == 28);  // from target_acceptance 0.4 over 15 modes and 5 decades
    CHECK(c.exchange.ladder.columns() == 2);
}
