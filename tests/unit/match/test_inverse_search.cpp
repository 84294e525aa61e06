// The inverse search on synthetic noisy monotone objectives: root, unreachable target, budget.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/match/InverseSearch.hpp"

using namespace edwards;

namespace {
// E(T*) = a T*^{0.6} with replica noise of relative size `noise`; replica k uses seed k at
// every T* (common random numbers), as the annealing objective does.
ReplicaObjective synthetic(double a, double noise, int replicas, int* calls = nullptr) {
    return [=](double T) {
        if (calls) ++*calls;
        std::vector<double> e;
        for (int k = 0; k < replicas; ++k) {
            Random rng(1000 + k);
            e.push_back(a * std::pow(T, 0.6) * (1.0 + noise * rng.normal()));
        }
        return e;
    };
}
}  // namespace

TEST_CASE("Inverse search converges to the known root within its error bar") {
    const double a = 2.0, T_true = 3.0e-5;
    const double E_t = a * std::pow(T_true, 0.6);
    for (double noise : {0.0, 0.02}) {
        InverseSearchOptions o;
        o.E_target = E_t;
        o.E_target_err = 0.01 * E_t;
        const auto r = inverse_search(synthetic(a, noise, 8), o);
        INFO("noise " << noise << " outcome " << r.outcome);
        REQUIRE(r.converged);
        // With common random numbers the replica noise shifts the root by a deterministic
        // amount of order noise / (0.6 sqrt(8)) in ln T*; the reported error covers it.
        CHECK(std::abs(std::log(r.T_star / T_true)) < 3 * r.T_star_err / r.T_star + 1e-3);
        // Error of ln T* from the target alone: 0.01 / 0.6; with replica noise it is larger.
        CHECK(r.T_star_err / r.T_star > 0.5 * 0.01 / 0.6);
        CHECK(r.T_star_err / r.T_star < 4 * std::hypot(0.01, noise / std::sqrt(8.0)) / 0.6);
        CHECK(r.slope > 0);
        CHECK(r.evaluations <= o.max_evaluations + 2);
    }
}

TEST_CASE("A target outside the reachable range is reported, not searched") {
    InverseSearchOptions o;
    o.E_target = 10.0;  // E(T_max = 1e-2) = 2 * 0.063 = 0.127
    o.E_target_err = 0.1;
    int calls = 0;
    const auto r = inverse_search(synthetic(2.0, 0.0, 4, &calls), o);
    CHECK_FALSE(r.converged);
    CHECK(r.outcome.rfind("target outside reachable range", 0) == 0);
    CHECK(calls == 2);
    CHECK(r.E_max == Approx(2.0 * std::pow(1e-2, 0.6)));
}

TEST_CASE("Budget exhaustion is reported as an outcome, not thrown") {
    InverseSearchOptions o;
    o.E_target = 2.0 * std::pow(3e-5, 0.6);
    o.E_target_err = 1e-9 * o.E_target;  // an unresolvably tight target
    o.max_evaluations = 4;
    InverseSearchResult r;
    REQUIRE_NOTHROW(r = inverse_search(synthetic(2.0, 0.05, 4), o));
    CHECK_FALSE(r.converged);
    CHECK(r.outcome == "budget exhausted");
    CHECK(r.evaluations == 4);
}

TEST_CASE("A flat objective (annealing that never leaves one basin) is reported, not converged") {
    InverseSearchOptions o;
    o.E_target = 3.0e-4;
    o.E_target_err = 4e-5;  // the target's error covers the flat value
    const auto flat = [](double) { return std::vector<double>{3.05e-4, 3.05e-4, 3.05e-4}; };
    const auto r = inverse_search(flat, o);
    CHECK_FALSE(r.converged);
    CHECK(r.outcome.rfind("failed: flat objective", 0) == 0);
    CHECK(r.evaluations == 2);
}

TEST_CASE("A stop request (Interrupted) inside the search leaves it as Interrupted, not as an outcome") {
    const double a = 2.0, E_t = a * std::pow(3.0e-5, 0.6);
    InverseSearchOptions o;
    o.E_target = E_t;
    o.E_target_err = 0.01 * E_t;
    // Call 1-2: the bounds (outside NLopt); call 3 and later: inside NLopt's optimiser.
    for (int stop_at : {1, 3, 5}) {
        int calls = 0;
        const ReplicaObjective f = synthetic(a, 0.0, 4);
        const ReplicaObjective stopping = [&](double T) {
            if (++calls == stop_at) throw Interrupted("stop requested");
            return f(T);
        };
        INFO("stop at call " << stop_at);
        CHECK_THROWS_AS(inverse_search(stopping, o), Interrupted);
    }
}
