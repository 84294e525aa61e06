// Test support for the configuration readers and writers: text files, InputError messages, bit-for-bit
// comparison and a configuration with awkward values.
#pragma once
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"
#include "support/TempDir.hpp"

namespace edwards::test {

namespace fs = std::filesystem;

inline fs::path write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    return path;
}

/// The InputError message of f(); fails the test if f does not throw one.
inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    FAIL("expected an InputError");
    return {};
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

inline bool same_bits(const Vec3& a, const Vec3& b) {
    return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

/// Every double identical bit for bit, every int equal.
inline void require_identical(const Configuration& a, const Configuration& b) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) REQUIRE(same_bits(a.box(i, j), b.box(i, j)));
    REQUIRE(a.positions.size() == b.positions.size());
    REQUIRE(a.radii.size() == b.radii.size());
    REQUIRE(a.types == b.types);
    REQUIRE(a.densities.size() == b.densities.size());
    REQUIRE(a.velocities.size() == b.velocities.size());
    for (std::size_t i = 0; i < a.positions.size(); ++i) {
        REQUIRE(same_bits(a.positions[i], b.positions[i]));
        REQUIRE(same_bits(a.radii[i], b.radii[i]));
        if (!a.densities.empty()) REQUIRE(same_bits(a.densities[i], b.densities[i]));
        if (!a.velocities.empty()) REQUIRE(same_bits(a.velocities[i], b.velocities[i]));
    }
}

/// A sheared, tilted box of ~1 mm grains with full-mantissa values and awkward cases
/// (0.1, 1/3, -0.0, subnormal, huge and tiny magnitudes).
inline Configuration random_configuration(std::size_t n, bool with_optional) {
    std::mt19937_64 rng(20240601);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> normal(0.0, 1e-2);
    Configuration c;
    c.box.col(0) = Vec3(0.0123456789012345678, 0.0, 0.0);
    c.box.col(1) = Vec3(0.00271828182845904, 0.0131415926535897, 0.0);  // Lees-Edwards offset
    c.box.col(2) = Vec3(-0.001, 0.0007, 0.0099999999999999985);         // general tilt
    for (std::size_t i = 0; i < n; ++i) {
        c.positions.push_back(c.box * Vec3(unit(rng), unit(rng), unit(rng)));
        c.radii.push_back(5e-4 + 2e-4 * unit(rng));
        c.types.push_back(1 + static_cast<int>(i % 3));
        if (with_optional) {
            c.densities.push_back(2500.0 + 200.0 * unit(rng));
            c.velocities.push_back(Vec3(normal(rng), normal(rng), normal(rng)));
        }
    }
    c.positions[0] = Vec3(0.1, 1.0 / 3.0, -0.0);
    c.positions[1] = Vec3(1e-300, std::nextafter(0.01, 1.0), 0.0);
    c.radii[0] = 0.1;
    c.radii[1] = std::numeric_limits<double>::denorm_min() * 4;
    if (with_optional) {
        c.velocities[0] = Vec3(-0.0, std::numeric_limits<double>::denorm_min(), DBL_MAX);
        c.densities[0] = 1.0 / 3.0;
    }
    return c;
}

}  // namespace edwards::test
