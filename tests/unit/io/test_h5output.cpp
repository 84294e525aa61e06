// Tests of H5Output: read back with the HDF5 C API (shapes, values, units, the H5MD root, the file's life).
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "H5TestNames.hpp"

TEST_CASE("H5Output round-trips series, matrices and attributes", "[io][h5]") {
    ScratchDir dir("h5_roundtrip");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        CHECK(out.final_path() == target);
        CHECK(out.temp_path() == dir.path / fmt::format("run.h5.tmp.{}", ::getpid()));
        // Powers of two: the reduced-to-SI factors are exact.
        out.set_reduced_units(0.5, 0.25, 4.0);
        out.write_series("observables/prepare_1MPa", "pressure", {1.0e6, 1.1e6, 0.9e6}, "Pa");
        out.write_series("observables/prepare_1MPa", "empty", {}, "1");
        out.write_series("", "at_root", {42.0}, "d_L");
        out.write_matrix("analysis", "stiffness", {1, 2, 3, 4, 5, 6}, 2, 3, "G");
        out.write_attribute("parameters", "protocol", "prepare");
        out.write_attribute("parameters", "dt", 0.01);
        out.write_attribute("parameters", "dt", 0.02);  // replaced
        out.write_attribute("observables/prepare_1MPa/pressure", "note", "on a dataset");
        out.write_attribute("/", "root_note", "at the root");

        CHECK_THROWS_AS(out.write_series("observables/prepare_1MPa", "pressure", {1.0}, "Pa"),
                        std::invalid_argument);
        CHECK_THROWS_AS(out.write_matrix("analysis", "bad", {1, 2, 3}, 2, 2, "G"),
                        std::invalid_argument);
        CHECK_THROWS_AS(out.write_series("observables", "a/b", {1.0}, "Pa"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_series("observables/prepare_1MPa/pressure", "x", {1.0}, "Pa"),
                        std::invalid_argument);  // a dataset is not a group
        CHECK_FALSE(fs::exists(target));         // nothing under the final name before close()
        out.close();
        out.close();  // idempotent
        CHECK_THROWS_AS(out.write_series("x", "y", {1.0}, "1"), std::logic_error);
    }
    REQUIRE(fs::exists(target));
    CHECK(entries(dir.path) == std::set<std::string>{"run.h5"});

    const H5Reader in(target);
    CHECK(in.shape("observables/prepare_1MPa/pressure") == Shape{3});
    CHECK(in.doubles("observables/prepare_1MPa/pressure") ==
          std::vector<double>{1.0e6, 1.1e6, 0.9e6});
    CHECK(in.string_attr("observables/prepare_1MPa/pressure", "unit") == "Pa");
    CHECK(in.string_attr("observables/prepare_1MPa/pressure", "note") == "on a dataset");
    CHECK(in.shape("observables/prepare_1MPa/empty") == Shape{0});
    CHECK_FALSE(in.has_attribute("observables/prepare_1MPa/empty", "unit"));  // dimensionless
    CHECK(in.doubles("at_root") == std::vector<double>{21.0});                 // 42 d_L, d_L = 0.5 m
    CHECK(in.string_attr("at_root", "unit") == "m");

    CHECK(in.shape("analysis/stiffness") == Shape{2, 3});
    CHECK(in.doubles("analysis/stiffness") == std::vector<double>{4, 8, 12, 16, 20, 24});  // G = 4 Pa
    CHECK(in.string_attr("analysis/stiffness", "unit") == "Pa");
    CHECK(in.dataset_type("analysis/stiffness") == std::make_pair(H5T_FLOAT, std::size_t{8}));

    CHECK(in.string_attr("parameters", "protocol") == "prepare");
    int rank = -1;
    H5T_class_t type_class = H5T_NO_CLASS;
    CHECK(in.numeric_attribute("parameters", "dt", &rank, &type_class) ==
          std::vector<double>{0.02});
    CHECK(rank == 0);
    CHECK(type_class == H5T_FLOAT);
    CHECK(in.string_attr("/", "root_note") == "at the root");
}

TEST_CASE("H5Output always writes the H5MD 1.1 root group", "[io][h5]") {
    ScratchDir dir("h5_h5md");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        out.set_author("A. Tester");
        out.close();
    }
    const H5Reader in(target);
    int rank = -1;
    H5T_class_t type_class = H5T_NO_CLASS;
    CHECK(in.numeric_attribute("h5md", "version", &rank, &type_class) == std::vector<double>{1, 1});
    CHECK(rank == 1);
    CHECK(type_class == H5T_INTEGER);
    CHECK(in.string_attr("h5md/author", "name") == "A. Tester");
    CHECK(in.string_attr("h5md/creator", "name") == "edwards");
    CHECK_FALSE(in.string_attr("h5md/creator", "version").empty());
    CHECK_FALSE(in.exists("particles"));
}

TEST_CASE("H5Output destroyed without close leaves no final file", "[io][h5]") {
    ScratchDir dir("h5_abandoned");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        out.set_reduced_units(1.0, 1.0, 1.0);
        out.write_series("observables", "pressure", {1.0, 2.0}, "Pa");
        std::vector<Vec3> x(3, Vec3::Zero());
        out.trajectory().append(0, 0.0, x, &x, Mat3::Identity());
        REQUIRE(fs::exists(out.temp_path()));
    }
    CHECK_FALSE(fs::exists(target));
    CHECK(entries(dir.path).empty());

    // An earlier complete run.h5 survives an abandoned rewrite.
    {
        H5Output first(target);
        first.write_series("observables", "pressure", {1.0}, "Pa");
        first.close();
    }
    {
        H5Output second(target);
        second.write_series("observables", "pressure", {2.0, 3.0}, "Pa");
    }
    CHECK(entries(dir.path) == std::set<std::string>{"run.h5"});
    const H5Reader in(target);
    CHECK(in.doubles("observables/pressure") == std::vector<double>{1.0});
}

TEST_CASE("H5Output creates the output directory and can be moved", "[io][h5]") {
    ScratchDir dir("h5_move");
    const fs::path target = dir.path / "nested" / "run.h5";
    H5Output out(target);
    out.write_series("s", "a", {1.0}, "1");
    H5Output moved(std::move(out));
    moved.write_series("s", "b", {2.0}, "1");
    moved.close();
    const H5Reader in(target);
    CHECK(in.doubles("s/a") == std::vector<double>{1.0});
    CHECK(in.doubles("s/b") == std::vector<double>{2.0});
}

TEST_CASE("H5Output writes SI: reduced units converted, unit strings in the H5MD grammar", "[io][h5]") {
    ScratchDir dir("h5_units");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        // No scale yet: reduced units are refused, SI ones are written as given.
        CHECK_THROWS_AS(out.write_series("r", "too_early", {1.0}, "G d_L^3"), std::logic_error);
        out.write_series("r", "pascal", {3.0}, "Pa");
        CHECK_THROWS_AS(out.set_reduced_units(0.0, 1.0, 1.0), std::invalid_argument);
        CHECK_THROWS_AS(out.set_reduced_units(1.0, -1.0, 1.0), std::invalid_argument);
        out.set_reduced_units(0.5, 0.25, 4.0);  // d_L = 0.5 m, t0 = 0.25 s, G = 4 Pa: exact factors
        out.set_reduced_units(0.5, 0.25, 4.0);  // the same scale again is fine
        CHECK_THROWS_AS(out.set_reduced_units(0.5, 0.25, 8.0), std::logic_error);
        CHECK_THROWS_AS(out.write_series("r", "bad", {1.0}, "d_L^4"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_series("r", "giga", {1.0}, "GPa"), std::invalid_argument);
        out.write_series("r", "energy", {1.0}, "G d_L^3");          // 4 * 0.125 J
        out.write_series("r", "density", {1.0}, "1/(G d_L^3)");     // 2 J-1
        out.write_series("r", "stiffness", {1.0}, "G d_L");         // 2 N m-1
        out.write_series("r", "area", {1.0}, "d_L^2");              // 0.25 m2
        out.write_series("r", "time", {1.0}, "t0");                 // 0.25 s
        out.write_series("r", "rate", {1.0}, "1/t0");               // 4 s-1
        out.write_series("r", "speed", {1.0}, "d_L/t0");            // 2 m s-1
        out.write_series("r", "count", {7.0}, "1");
        out.write_series("r", "ln_det", {5.0}, "ln (G d_L)^n");     // kept as given
        out.close();
    }
    const H5Reader in(target);
    const auto value_unit = [&](const std::string& name) {
        return std::make_pair(in.doubles("r/" + name).at(0), in.string_attr("r/" + name, "unit"));
    };
    CHECK(value_unit("pascal") == std::make_pair(3.0, std::string("Pa")));
    CHECK(value_unit("energy") == std::make_pair(0.5, std::string("J")));
    CHECK(value_unit("density") == std::make_pair(2.0, std::string("J-1")));
    CHECK(value_unit("stiffness") == std::make_pair(2.0, std::string("N m-1")));
    CHECK(value_unit("area") == std::make_pair(0.25, std::string("m2")));
    CHECK(value_unit("time") == std::make_pair(0.25, std::string("s")));
    CHECK(value_unit("rate") == std::make_pair(4.0, std::string("s-1")));
    CHECK(value_unit("speed") == std::make_pair(2.0, std::string("m s-1")));
    CHECK(in.doubles("r/count") == std::vector<double>{7.0});
    CHECK_FALSE(in.has_attribute("r/count", "unit"));
    CHECK(in.doubles("r/ln_det") == std::vector<double>{5.0});
    CHECK_FALSE(in.has_attribute("r/ln_det", "unit"));
    CHECK(in.string_attr("r/ln_det", "reduced_unit") == "ln (G d_L)^n");
    CHECK_FALSE(in.exists("r/too_early"));
    CHECK(in.numeric_attribute("parameters/units", "d_L") == std::vector<double>{0.5});
    CHECK(in.numeric_attribute("parameters/units", "t0") == std::vector<double>{0.25});
    CHECK(in.numeric_attribute("parameters/units", "G") == std::vector<double>{4.0});
    CHECK(in.string_attribute("parameters/units", "unit") == std::vector<std::string>{"m", "s", "Pa"});
}

TEST_CASE("H5Output writes H5MD observables as {step, time, value} groups", "[io][h5][h5md]") {
    ScratchDir dir("h5_observables");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        out.set_reduced_units(0.5, 0.25, 4.0);
        out.write_observable("shear_energy", {10, 20, 30}, {1.0, 2.0, 3.0}, {1.0, 2.0, 4.0}, "G d_L^3");
        out.write_observable("compression_phi", {0, 1}, {}, {0.3, 0.4}, "1");  // cycles: no time
        out.write_observable("never_sampled", {}, {}, {}, "G");
        CHECK_THROWS_AS(out.write_observable("short", {1, 2}, {1.0}, {1.0, 2.0}, "1"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_observable("short", {1, 2}, {1.0, 2.0}, {1.0}, "1"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_observable("back", {2, 2}, {}, {1.0, 2.0}, "1"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_observable("a/b", {1}, {}, {1.0}, "1"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_observable("shear_energy", {1}, {}, {1.0}, "1"), std::invalid_argument);
        out.close();
    }
    const H5Reader in(target);
    const std::string o = "observables/shear_energy";
    CHECK(in.dataset_type(o + "/step") == std::make_pair(H5T_INTEGER, std::size_t{8}));
    CHECK(in.int64s(o + "/step") == std::vector<std::int64_t>{10, 20, 30});
    CHECK(in.doubles(o + "/time") == std::vector<double>{0.25, 0.5, 0.75});
    CHECK(in.string_attr(o + "/time", "unit") == "s");
    CHECK(in.doubles(o + "/value") == std::vector<double>{0.5, 1.0, 2.0});
    CHECK(in.string_attr(o + "/value", "unit") == "J");
    CHECK(in.int64s("observables/compression_phi/step") == std::vector<std::int64_t>{0, 1});
    CHECK_FALSE(in.exists("observables/compression_phi/time"));
    CHECK_FALSE(in.has_attribute("observables/compression_phi/value", "unit"));
    CHECK_FALSE(in.exists("observables/never_sampled"));
    CHECK_FALSE(in.exists("observables/short"));
    CHECK_FALSE(in.exists("observables/back"));
}

TEST_CASE("H5Output writes the resolved scene under parameters/scene", "[io][h5]") {
    ScratchDir dir("h5_parameters");
    const fs::path target = dir.path / "run.h5";
    const std::string scene =
        R"({"protocol": "shear", "seed": 3, "material": {"density": 2600.5, "frictional": true},)"
        R"( "shear": {"rates": [0.01, 0.02], "names": ["a", "b"], "mixed": [1, "x"], "tracers": {"large": {"n": 2}}}})";
    {
        H5Output out(target);
        CHECK_THROWS_AS(out.write_parameters("[1, 2]"), std::invalid_argument);
        CHECK_THROWS_AS(out.write_parameters("{not json"), std::invalid_argument);
        out.write_parameters(scene);
        out.close();
    }
    const H5Reader in(target);
    const std::string p = "parameters/scene";
    CHECK(in.string_attr(p, "protocol") == "shear");
    H5T_class_t type_class = H5T_NO_CLASS;
    CHECK(in.numeric_attribute(p, "seed", nullptr, &type_class) == std::vector<double>{3});
    CHECK(type_class == H5T_INTEGER);
    CHECK(in.numeric_attribute(p + "/material", "density", nullptr, &type_class) == std::vector<double>{2600.5});
    CHECK(type_class == H5T_FLOAT);
    CHECK(in.numeric_attribute(p + "/material", "frictional", nullptr, &type_class) == std::vector<double>{1});
    CHECK(type_class == H5T_INTEGER);
    CHECK(in.numeric_attribute(p + "/shear", "rates") == std::vector<double>{0.01, 0.02});
    CHECK(in.string_attribute(p + "/shear", "names") == std::vector<std::string>{"a", "b"});
    CHECK(in.string_attr(p + "/shear", "mixed") == R"([1,"x"])");
    CHECK(in.numeric_attribute(p + "/shear/tracers/large", "n") == std::vector<double>{2});
    CHECK(in.string_attr(p, "json") == scene);
}
