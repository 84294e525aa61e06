// Configuration readers and writers: exact round trips, file conventions, and every error class.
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

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"

using namespace edwards;
namespace fs = std::filesystem;

namespace {

/// A fresh directory under the system temp dir, removed at scope exit (ctest runs cases in parallel).
class TempDir {
public:
    TempDir() {
        std::random_device rd;
        m_path = fs::temp_directory_path() / fmt::format("edwards_config_{:016x}", (std::uint64_t(rd()) << 32) ^ rd());
        fs::create_directories(m_path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    fs::path operator/(const std::string& name) const { return m_path / name; }

private:
    fs::path m_path;
};

fs::path write_text(const fs::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    return path;
}

/// The InputError message of f(); fails the test if f does not throw one.
std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    FAIL("expected an InputError");
    return {};
}

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_bits(const Vec3& a, const Vec3& b) {
    return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

/// Every double identical bit for bit, every int equal.
void require_identical(const Configuration& a, const Configuration& b) {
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
Configuration random_configuration(std::size_t n, bool with_optional) {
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

}  // namespace

// ------------------------------------------------------------------ round trips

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

TEST_CASE("an empty configuration round-trips through both formats", "[config]") {
    TempDir dir;
    Configuration c;
    c.box = Mat3::Identity();
    write_extxyz(dir / "a.xyz", c);
    write_lammps_data(dir / "a.data", c);
    require_identical(c, read_extxyz(dir / "a.xyz"));
    require_identical(c, read_lammps_data(dir / "a.data"));
}

// ------------------------------------------------------------------ extended XYZ conventions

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

// ------------------------------------------------------------------ LAMMPS conventions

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
