// The LAMMPS data reader and writer (atom_style sphere): exact round trips, conventions, every error class.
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

// ------------------------------------------------------------------ round trips

TEST_CASE("LAMMPS data round trip is bitwise exact including the tilted box", "[config]") {
    TempDir dir;
    const Configuration c = random_configuration(200, true);
    const fs::path path = dir / "a.data";
    write_lammps_data(path, c);
    const Configuration back = read_lammps_data(path);
    require_identical(c, back);
    require_identical(c, read_configuration(path));
    REQUIRE(back.box(0, 1) == c.box(0, 1));  // xy: the Lees-Edwards offset survives
}

TEST_CASE("LAMMPS writer fills in default_density and omits Velocities when there are none", "[config]") {
    TempDir dir;
    Configuration c = random_configuration(10, false);
    write_lammps_data(dir / "a.lmp", c);
    Configuration back = read_configuration(dir / "a.lmp");
    REQUIRE(back.velocities.empty());
    REQUIRE(back.densities == std::vector<double>(10, 2600.0));
    write_lammps_data(dir / "b.lmp", c, 7850.0);
    REQUIRE(read_lammps_data(dir / "b.lmp").densities == std::vector<double>(10, 7850.0));
    back.densities.clear();
    require_identical(c, back);
}

TEST_CASE("an orthogonal box is written without a tilt line", "[config]") {
    TempDir dir;
    Configuration c;
    c.box = Mat3::Identity() * 2e-3;
    c.positions = {Vec3(1e-3, 1e-3, 1e-3)};
    c.radii = {1e-4};
    c.types = {2};
    write_lammps_data(dir / "a.data", c);
    std::ifstream in(dir / "a.data");
    const std::string text(std::istreambuf_iterator<char>(in), {});
    REQUIRE(text.find("xy xz yz") == std::string::npos);
    REQUIRE(text.find("2 atom types") != std::string::npos);
    Configuration back = read_lammps_data(dir / "a.data");
    REQUIRE(back.densities == std::vector<double>{2600.0});
    back.densities.clear();
    require_identical(c, back);
}

// ------------------------------------------------------------------ conventions

TEST_CASE("LAMMPS: atoms in any id order come back sorted by id and shifted to the origin", "[config]") {
    TempDir dir;
    const fs::path path = write_text(dir / "data.pour",
                                     "LAMMPS data file via write_data, timestep = 1000\n"
                                     "\n"
                                     "3 atoms   # three grains\n"
                                     "2 atom types\n"
                                     "0 bonds\n"
                                     "\n"
                                     "-0.5 0.5 xlo xhi\n"
                                     "-1 1 ylo yhi\n"
                                     "0.25 1.25 zlo zhi\n"
                                     "0.1 0 -0.2 xy xz yz\n"
                                     "\n"
                                     "Masses\n"
                                     "\n"
                                     "1 1.0\n"
                                     "2 2.0\n"
                                     "\n"
                                     "Velocities\n"
                                     "\n"
                                     "2 0.2 0 0 0 0 0\n"
                                     "30 0.3 0 0 1 1 1\n"
                                     "1 0.1 0 0 0 0 0\n"
                                     "\n"
                                     "Atoms # sphere\n"
                                     "\n"
                                     "30 2 0.02 2500 0.1 0.2 0.3 0 -1 2\n"
                                     "1 1 0.01 2600 -0.4 -0.9 0.3 0 0 0\n"
                                     "2 1 0.03 2700 0.4 0.9 1.2 1 1 1\n");
    const Configuration c = read_configuration(path);  // recognised by content
    REQUIRE(c.types == std::vector<int>{1, 1, 2});
    REQUIRE(c.radii == std::vector<double>{0.005, 0.015, 0.01});
    REQUIRE(c.densities == std::vector<double>{2600, 2700, 2500});
    const double x[3] = {-0.4, 0.4, 0.1}, y[3] = {-0.9, 0.9, 0.2}, z[3] = {0.3, 1.2, 0.3};
    const double vx[3] = {0.1, 0.2, 0.3};
    for (int i = 0; i < 3; ++i) {
        // Image flags are ignored: the position is the file's, minus (xlo, ylo, zlo).
        REQUIRE(same_bits(c.positions[i], Vec3(x[i] - -0.5, y[i] - -1.0, z[i] - 0.25)));
        REQUIRE(c.velocities[i] == Vec3(vx[i], 0, 0));
    }
    REQUIRE(c.box.col(0) == Vec3(1, 0, 0));
    REQUIRE(c.box.col(1) == Vec3(0.1, 2, 0));
    REQUIRE(c.box.col(2) == Vec3(0, -0.2, 1));
}

// ------------------------------------------------------------------ errors

TEST_CASE("LAMMPS data errors name the file and line and what was expected", "[config][errors]") {
    TempDir dir;
    const std::string path_text = (dir / "a.data").string();
    auto error = [&](const std::string& text) {
        const fs::path path = write_text(dir / "a.data", text);
        return error_of([&] { read_lammps_data(path); });
    };
    const std::string where = fmt::format("config '{}' line ", path_text);
    auto file = [](const std::string& header, const std::string& body) {
        return "title\n\n" + header + "\nAtoms # sphere\n\n" + body;
    };
    const std::string header = "2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n";  // lines 3-7
    const std::string good = "1 1 0.1 2600 0.5 0.5 0.5\n";                                        // line 11

    SECTION("column count") {
        REQUIRE(error(file(header, good + "2 1 0.1 2600 0.5 0.5\n")) ==
                where +
                    "12: expected 7 columns (atom-ID atom-type diameter density x y z) or 10 (with ix iy iz), got 6");
        REQUIRE_THAT(error(file(header, good + "2 0.1 0.1 0.1 0.1\n" + "\nVelocities\n\n1 0 0 0\n")),
                     Catch::Contains(where + "12: expected 7 columns"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5\n\nVelocities\n\n1 0 0 0\n2 0 0 0 0 0 0\n")),
                     Catch::Contains(where + "16: expected 7 columns (atom-ID vx vy vz wx wy wz), got 4"));
    }
    SECTION("N mismatch") {
        REQUIRE_THAT(error(file(header, good)),
                     Catch::Contains(where + "9: expected 2 atom lines ('2 atoms' on line 3), the section has 1"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5\n3 1 0.1 2600 0.5 0.5 0.5\n")),
                     Catch::Contains("the section has 3"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5\n\nVelocities\n\n1 0 0 0 0 0 0\n")),
                     Catch::Contains(where + "14: expected 2 velocity lines"));
        REQUIRE_THAT(error("title\n\n" + header), Catch::Contains("missing 'Atoms # sphere' section"));
    }
    SECTION("non-finite and malformed numbers") {
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 2600 0.5 -nan 0.5\n")),
                     Catch::Contains(where + "12: y must be finite"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 inf 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: density must be finite"));
        REQUIRE_THAT(error(file("2 atoms\n1 atom types\n0 inf xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n", good)),
                     Catch::Contains(where + "5: xhi must be finite"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5 0 0 0.5\n")),
                     Catch::Contains(where + "12: expected an integer for iz"));
        REQUIRE_THAT(
            error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5\n\nVelocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 nan 0\n")),
            Catch::Contains(where + "17: wy must be finite"));
    }
    SECTION("diameter <= 0") {
        REQUIRE_THAT(error(file(header, good + "2 1 0 2600 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: diameter must be > 0, got '0'"));
        REQUIRE_THAT(error(file(header, good + "2 1 0.1 -1 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: density must be > 0"));
    }
    SECTION("degenerate box") {
        REQUIRE_THAT(error(file("2 atoms\n1 atom types\n0 1 xlo xhi\n1 1 ylo yhi\n0 1 zlo zhi\n", good)),
                     Catch::Contains(where + "6: degenerate box: expected ylo < yhi"));
    }
    SECTION("box not upper triangular with a along x") {
        REQUIRE_THAT(error(file("2 atoms\n1 atom types\n1 0 0 avec\n0 1 0 bvec\n0 0 1 cvec\n0 0 0 abc origin\n", good)),
                     Catch::Contains(where + "5: general triclinic boxes") &&
                         Catch::Contains("upper triangular with a along x"));
    }
    SECTION("header") {
        REQUIRE_THAT(error(file("2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n", good)),
                     Catch::Contains(where + "8: expected header line 'K atom types' before the first section"));
        REQUIRE_THAT(error(file(header + "5 widgets\n", good)),
                     Catch::Contains(where + "8: unrecognised header line '5 widgets'"));
        REQUIRE_THAT(error(file(header + "3 atoms\n", good)),
                     Catch::Contains(where + "8: header line '3 atoms' appears twice"));
        REQUIRE_THAT(error(""), Catch::Contains("empty file"));
        REQUIRE_THAT(error("title\n2 atoms\n"), Catch::Contains("expected header line 'K atom types', file ends"));
    }
    SECTION("atoms") {
        REQUIRE_THAT(error(file(header, good + "1 1 0.1 2600 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: atom-ID 1 appears twice in Atoms (lines 11 and 12)"));
        REQUIRE_THAT(error(file(header, good + "2 2 0.1 2600 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: atom-type must be in [1, 1] ('1 atom types' on line 4), got 2"));
        REQUIRE_THAT(error(file(header, good + "0 1 0.1 2600 0.5 0.5 0.5\n")),
                     Catch::Contains(where + "12: atom-ID must be >= 1"));
        REQUIRE_THAT(
            error("title\n\n" + header + "\nAtoms # atomic\n\n1 1 0.5 0.5 0.5\n"),
            Catch::Contains(where + "9: expected 'Atoms # sphere' (atom_style sphere), got atom style 'atomic'"));
        REQUIRE_THAT(
            error(file(header, good + "2 1 0.1 2600 0.5 0.5 0.5\n\nVelocities\n\n2 0 0 0 0 0 0\n0 0 0 0 0 0 0\n")),
            Catch::Contains(where + "17: atom-ID 0 is not in the Atoms section"));
        REQUIRE_THAT(
            error(file(header, good + "5 1 0.1 2600 0.5 0.5 0.5\n\nVelocities\n\n1 0 0 0 0 0 0\n7 0 0 0 0 0 0\n")),
            Catch::Contains(where + "14: atom-ID 5 (line 12) has no line in Velocities"));
    }
}
