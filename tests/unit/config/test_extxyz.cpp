// The extended XYZ reader and writer: exact round trips, ASE and OVITO conventions, every error class.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "ConfigurationFiles.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"

using namespace edwards;
using namespace edwards::test;
namespace fs = std::filesystem;

// ------------------------------------------------------------------ round trip

TEST_CASE("extended XYZ round trip is bitwise exact", "[config]") {
    TempDir dir;
    for (const bool with_optional : {true, false}) {
        const Configuration c = random_configuration(200, with_optional);
        const fs::path path = dir / "a.xyz";
        write_extxyz(path, c);
        const Configuration back = read_extxyz(path);
        require_identical(c, back);
        REQUIRE(back.densities.empty() == !with_optional);
        REQUIRE(back.velocities.empty() == !with_optional);
        require_identical(c, read_configuration(path));
        // A second trip gives the same bytes.
        write_extxyz(dir / "b.xyz", back);
        std::ifstream f1(path), f2(dir / "b.xyz");
        REQUIRE(std::string(std::istreambuf_iterator<char>(f1), {}) ==
                std::string(std::istreambuf_iterator<char>(f2), {}));
    }
}

// ------------------------------------------------------------------ conventions

TEST_CASE("extended XYZ: species strings become types in order of first appearance", "[config]") {
    TempDir dir;
    const fs::path path = write_text(dir / "ase.xyz",
                                     "4\n"
                                     "Lattice=\"10.0 0.0 0.0 0.0 10.0 0.0 0.0 0.0 10.0\" "
                                     "Properties=species:S:1:pos:R:3:radius:R:1 energy=-1.5 pbc=\"T T T\"\n"
                                     "Si 1 2 3 0.5\n"
                                     "O  4 5 6 0.25\n"
                                     "Si 7 8 9 0.5\n"
                                     "C  1 1 1 0.75\n");
    const Configuration c = read_extxyz(path);
    REQUIRE(c.types == std::vector<int>{1, 2, 1, 3});
    REQUIRE(c.radii == std::vector<double>{0.5, 0.25, 0.5, 0.75});
    REQUIRE(c.positions[2] == Vec3(7, 8, 9));
    REQUIRE(c.box == Mat3::Identity() * 10.0);
    REQUIRE(c.densities.empty());
    REQUIRE(c.velocities.empty());
}

TEST_CASE("extended XYZ: an integer type column wins over species and other columns are skipped", "[config]") {
    TempDir dir;
    const fs::path path =
        write_text(dir / "ovito.extxyz",
                   "2\n"
                   "pbc=\"True True True\"   Properties=pos:R:3:id:I:1:species:S:1:fixed:L:1:velo:R:3:"
                   "type:I:1:radius:R:1:density:R:1 Origin=\"1 2 3\" Lattice=\"4 0 0  1 5 0  0.5 -0.5 6\" "
                   "Time=3.5 flag\n"
                   "1.5 2.5 3.5 7 Si T 0.1 0.2 0.3 5 0.01 2600\n"
                   "2 3 4 8 O F -1e-3 +2E-3 0 9 0.02 1000.5\n");
    const Configuration c = read_extxyz(path);
    REQUIRE(c.types == std::vector<int>{5, 9});
    REQUIRE(c.positions[0] == Vec3(0.5, 0.5, 0.5));  // Origin subtracted
    REQUIRE(c.positions[1] == Vec3(1, 1, 1));
    REQUIRE(c.velocities[1] == Vec3(-1e-3, 2e-3, 0));
    REQUIRE(c.densities == std::vector<double>{2600, 1000.5});
    REQUIRE(c.radii == std::vector<double>{0.01, 0.02});
    REQUIRE(c.box.col(1) == Vec3(1, 5, 0));
    REQUIRE(c.box.col(2) == Vec3(0.5, -0.5, 6));
}

TEST_CASE("extended XYZ: no species and no type column means type 1", "[config]") {
    TempDir dir;
    const fs::path path = write_text(dir / "a.xyz",
                                     "1\nProperties=pos:R:3:radius:R:1 Lattice=\"1 0 0 0 1 0 0 0 1\"\n"
                                     "0.5 0.5 0.5 0.1\r\n\n\n");
    const Configuration c = read_extxyz(path);
    REQUIRE(c.types == std::vector<int>{1});
}

// ------------------------------------------------------------------ errors

TEST_CASE("extended XYZ errors name the file and line and what was expected", "[config][errors]") {
    TempDir dir;
    const std::string head = "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1\n";
    auto error = [&](const std::string& text) {
        const fs::path path = write_text(dir / "a.xyz", text);
        return error_of([&] { read_extxyz(path); });
    };
    const std::string where = fmt::format("config '{}' line ", (dir / "a.xyz").string());

    SECTION("column count") {
        REQUIRE(error("2\n" + head + "A 0 0 0 0.1\nA 0 0 0\n") ==
                where + "4: expected 5 columns (species pos radius), got 4");
        REQUIRE_THAT(error("1\n" + head + "A 0 0 0 0.1 7\n"), Catch::Contains(where + "3: expected 5 columns"));
    }
    SECTION("N mismatch") {
        REQUIRE_THAT(error("3\n" + head + "A 0 0 0 0.1\nA 0 0 0 0.1\n"),
                     Catch::Contains(where + "5: expected atom 3 of 3") && Catch::Contains("file ends"));
        REQUIRE_THAT(error("1\n" + head + "A 0 0 0 0.1\nA 0 0 0 0.1\n"),
                     Catch::Contains(where + "4: expected end of file after 1 atoms"));
        REQUIRE_THAT(error("two\n" + head), Catch::Contains(where + "1: expected the atom count N"));
        REQUIRE_THAT(error("-1\n" + head), Catch::Contains(where + "1: expected the atom count N"));
        REQUIRE_THAT(error("1\n"), Catch::Contains(where + "2: expected the key=value line"));
        // A huge N is refused at the first missing atom line, not by a failed allocation (fuzz_configuration).
        REQUIRE_THAT(error("77777777777778\n" + head + "A 0 0 0 0.1\n"),
                     Catch::Contains(where + "4: expected atom 2 of 77777777777778") && Catch::Contains("file ends"));
        REQUIRE_THAT(error(""), Catch::Contains("empty file"));
    }
    SECTION("non-finite and malformed numbers") {
        REQUIRE_THAT(error("1\n" + head + "A 0 nan 0 0.1\n"), Catch::Contains(where + "3: pos y must be finite"));
        REQUIRE_THAT(error("1\n" + head + "A 0 0 inf 0.1\n"), Catch::Contains(where + "3: pos z must be finite"));
        REQUIRE_THAT(error("1\n" + head + "A 0 0 1e999 0.1\n"), Catch::Contains("out of the range"));
        REQUIRE_THAT(error("1\n" + head + "A 0 0x1 0 0.1\n"),
                     Catch::Contains(where + "3: expected a number for pos y"));
        REQUIRE_THAT(error("1\n" + head + "A 0 1,5 0 0.1\n"), Catch::Contains("expected a number"));
        REQUIRE_THAT(error("1\nLattice=\"1 0 0 0 1 0 0 0 nan\" Properties=pos:R:3:radius:R:1\n0 0 0 1\n"),
                     Catch::Contains(where + "2: Lattice must be finite"));
    }
    SECTION("radius <= 0") {
        REQUIRE_THAT(error("1\n" + head + "A 0 0 0 0\n"), Catch::Contains(where + "3: radius must be > 0, got '0'"));
        REQUIRE_THAT(error("1\n" + head + "A 0 0 0 -0.1\n"), Catch::Contains("radius must be > 0"));
    }
    SECTION("degenerate box") {
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 0\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains(where + "2: degenerate box"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 -1 0 0 0 1\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains(where + "2: degenerate box"));
    }
    SECTION("box not upper triangular with a along x") {
        REQUIRE_THAT(error("0\nLattice=\"1 0.1 0 0 1 0 0 0 1\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains(where + "2: box is not upper triangular with a along x"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0.5 0 0 1\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains("not upper triangular"));
        REQUIRE_THAT(error("0\nLattice=\"-1 0 0 0 -1 0 0 0 1\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains("must be > 0 (the LAMMPS form)"));
    }
    SECTION("key=value line") {
        REQUIRE_THAT(error("0\nProperties=pos:R:3:radius:R:1\n"), Catch::Contains(where + "2: expected Lattice="));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\"\n"), Catch::Contains(where + "2: expected Properties="));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3\n"),
                     Catch::Contains("must include pos:R:3 and radius:R:1"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=pos:R:2:radius:R:1\n"),
                     Catch::Contains("property 'pos' must be pos:R:3, got pos:R:2"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=pos:R:3:radius:X:1\n"),
                     Catch::Contains("expected type S, R, I or L"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=pos:R:3:radius:R\n"),
                     Catch::Contains("multiple of 3"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0\" Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains("(9 numbers), got 8"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1 Properties=pos:R:3:radius:R:1\n"),
                     Catch::Contains(where + "2: unterminated \" quote"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Lattice=\"1 0 0 0 1 0 0 0 1\"\n"),
                     Catch::Contains("appears twice"));
        REQUIRE_THAT(error("0\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=pos:R:3:radius:R:1 pbc=\"T T F\"\n"),
                     Catch::Contains(where + "2: expected pbc=\"T T T\""));
    }
    SECTION("type column") {
        REQUIRE_THAT(error("1\nLattice=\"1 0 0 0 1 0 0 0 1\" Properties=pos:R:3:radius:R:1:type:I:1\n0 0 0 1 1.5\n"),
                     Catch::Contains(where + "3: expected an integer for type, got '1.5'"));
    }
}
