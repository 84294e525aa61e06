// Test support: frictionless packings jammed by the prepare protocol, prepared once per (N, seed).
#pragma once
#include <catch2/catch.hpp>

#include <cstdint>
#include <map>
#include <tuple>
#include <utility>

#include "edwards/protocol/Prepare.hpp"

namespace edwards::test {

/// A frictionless packing of `n` spheres compressed to `pressure_Pa` (default 10 MPa) from the random
/// start of `seed`, force balanced to the prepare protocol's default tolerance; cached per test binary.
inline const PreparedPacking& jammed_packing(std::size_t n, std::uint64_t seed, double pressure_Pa = 10e6) {
    static std::map<std::tuple<std::size_t, std::uint64_t, double>, PreparedPacking> cache;
    const auto key = std::make_tuple(n, seed, pressure_Pa);
    auto it = cache.find(key);
    if (it == cache.end()) {
        PrepareConfig cfg;
        cfg.n = n;
        cfg.pressures_Pa = {pressure_Pa};
        cfg.seed = seed;
        auto out = run_prepare(cfg);
        REQUIRE(out[0].report.converged);
        it = cache.emplace(key, std::move(out[0])).first;
    }
    return it->second;
}

}  // namespace edwards::test
