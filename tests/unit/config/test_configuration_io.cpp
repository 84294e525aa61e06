// Configuration files in either format: the empty configuration, format detection, what writers refuse.
#include <cmath>
#include <filesystem>
#include <string>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "ConfigurationFiles.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"

using namespace edwards;
using namespace edwards::test;
namespace fs = std::filesystem;

// ------------------------------------------------------------------ both formats

TEST_CASE("an empty configuration round-trips through both formats", "[config]") {
    TempDir dir;
    Configuration c;
    c.box = Mat3::Identity();
    write_extxyz(dir / "a.xyz", c);
    write_lammps_data(dir / "a.data", c);
    require_identical(c, read_extxyz(dir / "a.xyz"));
    require_identical(c, read_lammps_data(dir / "a.data"));
}

// ------------------------------------------------------------------ format detection

TEST_CASE("read_configuration chooses by extension then by content", "[config]") {
    TempDir dir;
    const Configuration c = random_configuration(5, true);
    write_extxyz(dir / "frame.txt", c);
    write_lammps_data(dir / "packing.in", c);
    require_identical(c, read_configuration(dir / "frame.txt"));
    require_identical(c, read_configuration(dir / "packing.in"));
    write_extxyz(dir / "a.EXTXYZ", c);
    require_identical(c, read_configuration(dir / "a.EXTXYZ"));
    const fs::path other = write_text(dir / "notes.txt", "hello\nworld\n");
    const std::string e = error_of([&] { read_configuration(other); });
    REQUIRE_THAT(e, Catch::Contains("notes.txt") && Catch::Contains("cannot tell the format"));
    REQUIRE_THAT(error_of([&] { read_configuration(dir / "missing.xyz"); }), Catch::Contains("cannot open"));
}

// ------------------------------------------------------------------ errors

TEST_CASE("writers refuse configurations that could not be read back", "[config][errors]") {
    TempDir dir;
    const fs::path xyz = dir / "a.xyz", data = dir / "a.data";
    const Configuration good = random_configuration(4, true);
    auto both = [&](const Configuration& c, const std::string& what) {
        REQUIRE_THAT(
            error_of([&] { write_extxyz(xyz, c); }),
            Catch::Contains(fmt::format("config '{}': cannot write: ", xyz.string())) && Catch::Contains(what));
        REQUIRE_THAT(error_of([&] { write_lammps_data(data, c); }), Catch::Contains(what));
    };
    Configuration c = good;
    c.radii.pop_back();
    both(c, "radii has 3 entries, positions has 4");
    c = good;
    c.velocities.pop_back();
    both(c, "velocities has 3 entries");
    c = good;
    c.radii[2] = 0.0;
    both(c, "radii[2] must be in (0, inf) m");
    c = good;
    c.positions[1].y() = std::nan("");
    both(c, "positions[1] must be finite");
    c = good;
    c.densities[3] = -1;
    both(c, "densities[3] must be in (0, inf)");
    c = good;
    c.box(1, 0) = 1e-3;
    both(c, "box is not upper triangular with a along x");
    c = good;
    c.box(2, 2) = 0;
    both(c, "degenerate box");

    c = good;
    c.types[0] = 0;
    write_extxyz(xyz, c);  // any integer label is fine in extended XYZ
    REQUIRE(read_extxyz(xyz).types[0] == 0);
    REQUIRE_THAT(error_of([&] { write_lammps_data(data, c); }), Catch::Contains("types[0] must be >= 1 for LAMMPS"));
    c = good;
    c.densities.clear();
    REQUIRE_THAT(error_of([&] { write_lammps_data(data, c, 0.0); }),
                 Catch::Contains("default_density must be in (0, inf)"));
    REQUIRE_THAT(error_of([&] { write_extxyz(dir / "no" / "such" / "dir.xyz", good); }),
                 Catch::Contains("cannot open for writing"));
}
