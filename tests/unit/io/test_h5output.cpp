// Tests of H5Output: read back with the HDF5 C API (shapes, values, units, the H5MD root, the file's life).
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "H5Reader.hpp"
#include "support/ScratchDir.hpp"
#include "edwards/io/H5Output.hpp"

namespace fs = std::filesystem;
using edwards::H5Output;
using edwards::Mat3;
using edwards::Vec3;

using edwards::test::H5Reader;
using edwards::test::ScratchDir;
using edwards::test::entries;
using Shape = std::vector<hsize_t>;

TEST_CASE("H5Output round-trips series, matrices and attributes", "[io][h5]") {
    ScratchDir dir("h5_roundtrip");
    const fs::path target = dir.path / "run.h5";
    {
        H5Output out(target);
        CHECK(out.final_path() == target);
        CHECK(out.temp_path() == dir.path / fmt::format("run.h5.tmp.{}", ::getpid()));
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
    CHECK(in.doubles("at_root") == std::vector<double>{42.0});
    CHECK(in.string_attr("at_root", "unit") == "d_L");

    CHECK(in.shape("analysis/stiffness") == Shape{2, 3});
    CHECK(in.doubles("analysis/stiffness") == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(in.string_attr("analysis/stiffness", "unit") == "G");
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
