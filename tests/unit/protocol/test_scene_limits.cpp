// Scene values that used to be clamped or to fail only at the end are refused when read, naming the key.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/EnumerateProtocol.hpp"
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

TEST_CASE("exchange: the target keys are read only when given, need what they target, and bound their budget") {
    auto scene = [](const std::vector<std::string>& overrides) {
        Scene s = Scene::from_file(shipped("exchange_quick.toml"));
        for (const auto& o : overrides) s.set_override(o);
        return s;
    };
    auto msg_for = [&](const std::vector<std::string>& overrides) {
        Scene s = scene(overrides);
        return error_of([&] { read_exchange_scene(s); });
    };
    CHECK_THAT(msg_for({"exchange.target_rel_error_X_E=0.1"}),
               Catch::Contains("exchange_quick.toml") && Catch::Contains("exchange.target_rel_error_X_E") &&
                   Catch::Contains("exchange.E_target"));
    CHECK_THAT(msg_for({"exchange.E_target=[0.0189]", "exchange.target_rel_error_X_E=1.5"}),
               Catch::Contains("exchange.target_rel_error_X_E") && Catch::Contains("(0, 1)"));
    CHECK_THAT(msg_for({"exchange.max_rounds=100000"}),
               Catch::Contains("exchange.max_rounds") && Catch::Contains("budget") &&
                   Catch::Contains("exchange.target_prediction"));
    CHECK_THAT(msg_for({"exchange.target_prediction=true", "exchange.max_rounds=20000"}),
               Catch::Contains("exchange.max_rounds") && Catch::Contains("[30000, 1000000000]"));
    Scene plain = scene({});
    const ExchangeScene p = read_exchange_scene(plain);
    CHECK_FALSE(p.target.active());
    CHECK(p.exchange.max_rounds == 0);
    CHECK_FALSE(plain.resolved().at("exchange").contains("max_rounds"));  // scenes without a target resolve as before
    Scene t = scene({"exchange.target_prediction=true"});
    const ExchangeScene c = read_exchange_scene(t);
    CHECK(c.target.prediction);
    CHECK(c.exchange.max_rounds == 4 * 30000);  // the default budget
}

TEST_CASE("enumerate: the coverage target is read only when given, and its budget needs it and is bounded") {
    auto scene = [](const std::vector<std::string>& overrides) {
        Scene s = Scene::from_file(shipped("enumerate_quick.toml"));
        for (const auto& o : overrides) s.set_override(o);
        return s;
    };
    auto msg_for = [&](const std::vector<std::string>& overrides) {
        Scene s = scene(overrides);
        return error_of([&] { read_enumerate_scene(s); });
    };
    CHECK_THAT(msg_for({"enumerate.max_quenches=100000"}),
               Catch::Contains("enumerate_quick.toml") && Catch::Contains("enumerate.max_quenches") &&
                   Catch::Contains("enumerate.target_coverage"));
    CHECK_THAT(msg_for({"enumerate.target_coverage=1.0"}),
               Catch::Contains("enumerate.target_coverage") && Catch::Contains("(0, 1)"));
    Scene plain = scene({});
    const EnumerateScene p = read_enumerate_scene(plain);
    CHECK(p.config.target_coverage == 0);
    CHECK_FALSE(plain.resolved().at("enumerate").contains("target_coverage"));
    Scene t = scene({"enumerate.target_coverage=0.999"});
    const EnumerateScene c = read_enumerate_scene(t);
    CHECK(c.config.target_coverage == 0.999);
    CHECK(c.config.max_quenches == 10 * c.config.quenches);  // the default budget
    CHECK_THAT(msg_for({"enumerate.target_coverage=0.999", "enumerate.max_quenches=1"}),
               Catch::Contains("enumerate.max_quenches"));
}
