// Tests of H5Output: read back with the HDF5 C API (shapes, values, units, H5MD layout).
#include <hdf5.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "support/ScratchDir.hpp"
#include "edwards/io/H5Output.hpp"

namespace fs = std::filesystem;
using edwards::H5Output;
using edwards::Mat3;
using edwards::Vec3;

using edwards::test::ScratchDir;
using edwards::test::entries;

namespace {

/// A read-only HDF5 file and small typed readers; every id is closed.
class Reader {
public:
    explicit Reader(const fs::path& path)
        : m_file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
        if (m_file < 0) throw std::runtime_error("Reader: cannot open " + path.string());
    }
    ~Reader() { H5Fclose(m_file); }
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    bool exists(const std::string& path) const {
        // Walk component by component: H5Lexists needs existing parents.
        std::string so_far;
        std::size_t begin = 0;
        while (begin < path.size()) {
            const std::size_t end = std::min(path.find('/', begin), path.size());
            if (!so_far.empty()) so_far += '/';
            so_far.append(path, begin, end - begin);
            if (H5Lexists(m_file, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
            begin = end + 1;
        }
        return true;
    }

    std::vector<hsize_t> shape(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
        H5Sclose(space);
        H5Dclose(dataset);
        return dims;
    }

    /// Maximum dims (H5S_UNLIMITED where extendible).
    std::vector<hsize_t> max_shape(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
        std::vector<hsize_t> max_dims(dims.size());
        H5Sget_simple_extent_dims(space, dims.data(), max_dims.data());
        H5Sclose(space);
        H5Dclose(dataset);
        return max_dims;
    }

    std::vector<double> doubles(const std::string& path) const {
        return read<double>(path, H5T_NATIVE_DOUBLE);
    }
    std::vector<std::int64_t> int64s(const std::string& path) const {
        return read<std::int64_t>(path, H5T_NATIVE_INT64);
    }

    /// File datatype class and size of a dataset (e.g. H5T_INTEGER, 8).
    std::pair<H5T_class_t, std::size_t> dataset_type(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t type = H5Dget_type(dataset);
        const auto out = std::make_pair(H5Tget_class(type), H5Tget_size(type));
        H5Tclose(type);
        H5Dclose(dataset);
        return out;
    }

    /// String attribute (scalar) or string array attribute, variable or fixed length.
    std::vector<std::string> string_attribute(const std::string& object,
                                              const std::string& name) const {
        const hid_t attribute = open_attribute(object, name);
        const hid_t file_type = H5Aget_type(attribute);
        REQUIRE(H5Tget_class(file_type) == H5T_STRING);
        const hid_t space = H5Aget_space(attribute);
        const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
        std::vector<std::string> out;
        if (H5Tis_variable_str(file_type) > 0) {
            const hid_t mem_type = H5Tcopy(H5T_C_S1);
            H5Tset_size(mem_type, H5T_VARIABLE);
            H5Tset_cset(mem_type, H5Tget_cset(file_type));
            std::vector<char*> raw(n, nullptr);
            REQUIRE(H5Aread(attribute, mem_type, raw.data()) >= 0);
            for (char* text : raw) {
                out.emplace_back(text);
                H5free_memory(text);
            }
            H5Tclose(mem_type);
        } else {
            const std::size_t size = H5Tget_size(file_type);
            std::vector<char> raw(n * size);
            REQUIRE(H5Aread(attribute, file_type, raw.data()) >= 0);
            for (std::size_t i = 0; i < n; ++i)
                out.emplace_back(raw.data() + i * size, strnlen(raw.data() + i * size, size));
        }
        H5Sclose(space);
        H5Tclose(file_type);
        H5Aclose(attribute);
        return out;
    }

    std::string string_attr(const std::string& object, const std::string& name) const {
        const auto values = string_attribute(object, name);
        REQUIRE(values.size() == 1);
        return values[0];
    }

    /// Numeric attribute as doubles, with the number of dimensions of its dataspace.
    std::vector<double> numeric_attribute(const std::string& object, const std::string& name,
                                          int* rank = nullptr,
                                          H5T_class_t* type_class = nullptr) const {
        const hid_t attribute = open_attribute(object, name);
        const hid_t space = H5Aget_space(attribute);
        if (rank != nullptr) *rank = H5Sget_simple_extent_ndims(space);
        const hid_t file_type = H5Aget_type(attribute);
        if (type_class != nullptr) *type_class = H5Tget_class(file_type);
        std::vector<double> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
        REQUIRE(H5Aread(attribute, H5T_NATIVE_DOUBLE, out.data()) >= 0);
        H5Tclose(file_type);
        H5Sclose(space);
        H5Aclose(attribute);
        return out;
    }

    /// Whether two paths are the same object (hard links).
    bool same_object(const std::string& a, const std::string& b) const {
        const hid_t oa = H5Oopen(m_file, a.c_str(), H5P_DEFAULT);
        const hid_t ob = H5Oopen(m_file, b.c_str(), H5P_DEFAULT);
        H5O_info_t ia{};
        H5O_info_t ib{};
        H5Oget_info(oa, &ia);
        H5Oget_info(ob, &ib);
        H5Oclose(oa);
        H5Oclose(ob);
        return ia.fileno == ib.fileno && ia.addr == ib.addr;
    }

private:
    hid_t open_dataset(const std::string& path) const {
        const hid_t dataset = H5Dopen2(m_file, path.c_str(), H5P_DEFAULT);
        REQUIRE(dataset >= 0);
        return dataset;
    }

    hid_t open_attribute(const std::string& object, const std::string& name) const {
        const hid_t attribute =
            H5Aopen_by_name(m_file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        REQUIRE(attribute >= 0);
        return attribute;
    }

    template <typename T>
    std::vector<T> read(const std::string& path, hid_t mem_type) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
        if (!out.empty())
            REQUIRE(H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
        H5Sclose(space);
        H5Dclose(dataset);
        return out;
    }

    hid_t m_file;
};

using Shape = std::vector<hsize_t>;

}  // namespace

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

    const Reader in(target);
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
    const Reader in(target);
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

TEST_CASE("H5Output writes a 3-frame H5MD trajectory", "[io][h5][h5md]") {
    ScratchDir dir("h5_trajectory");
    const fs::path target = dir.path / "run.h5";
    constexpr std::size_t n = 4;
    constexpr int frames = 3;
    const auto position_of = [](int frame, std::size_t i) {
        return Vec3(0.5 * static_cast<double>(i) + frame, 0.25 * static_cast<double>(i),
                    -1.0 * frame);
    };
    const auto velocity_of = [](int frame, std::size_t i) {
        return Vec3(static_cast<double>(frame), static_cast<double>(i), 0.125);
    };
    // Lees-Edwards: rows are box vectors; row 1 carries the shear offset along x.
    const auto box_of = [](int frame) {
        Mat3 box;
        // clang-format off
        box << 10.0, 0.0, 0.0,
               0.7 * frame, 11.0, 0.0,
               0.0, 0.0, 12.0;
        // clang-format on
        return box;
    };
    {
        H5Output out(target);
        auto& all = out.trajectory();
        CHECK(&all == &out.trajectory("all"));
        all.set_units("d_L", "t0", "d_L/t0");
        auto& tracer = out.trajectory("tracer");  // no velocities, custom units
        tracer.set_units("m", "s", "m/s");
        for (int f = 0; f < frames; ++f) {
            std::vector<Vec3> x(n), v(n);
            for (std::size_t i = 0; i < n; ++i) {
                x[i] = position_of(f, i);
                v[i] = velocity_of(f, i);
            }
            all.append(100 * f, 0.5 * f, x, &v, box_of(f));
            tracer.append(100 * f, 0.5 * f, {x[0]}, nullptr, box_of(f));
        }
        CHECK(all.frames() == 3);
        tracer.set_units("mm", "ms", "mm/ms");  // rewritten after creation

        std::vector<Vec3> x(n, Vec3::Zero()), v(n, Vec3::Zero());
        CHECK_THROWS_AS(all.append(100, 9.0, x, &v, box_of(0)),
                        std::invalid_argument);  // step repeats
        CHECK_THROWS_AS(all.append(900, 9.0, x, nullptr, box_of(0)), std::invalid_argument);
        std::vector<Vec3> short_x(n - 1, Vec3::Zero());
        CHECK_THROWS_AS(all.append(900, 9.0, short_x, &v, box_of(0)), std::invalid_argument);
        CHECK_THROWS_AS(out.trajectory("a/b"), std::invalid_argument);
        CHECK(all.frames() == 3);  // rejected frames wrote nothing
        out.close();
        CHECK_THROWS_AS(all.append(900, 9.0, x, &v, box_of(0)), std::logic_error);
    }

    const Reader in(target);
    const std::string p = "particles/all";
    CHECK(in.numeric_attribute(p + "/box", "dimension") == std::vector<double>{3});
    CHECK(in.string_attribute(p + "/box", "boundary") ==
          std::vector<std::string>{"periodic", "periodic", "periodic"});

    CHECK(in.shape(p + "/position/value") == Shape{frames, n, 3});
    CHECK(in.max_shape(p + "/position/value") == Shape{H5S_UNLIMITED, n, 3});
    CHECK(in.shape(p + "/velocity/value") == Shape{frames, n, 3});
    CHECK(in.shape(p + "/box/edges/value") == Shape{frames, 3, 3});
    CHECK(in.shape(p + "/position/step") == Shape{frames});
    CHECK(in.shape(p + "/position/time") == Shape{frames});
    CHECK(in.max_shape(p + "/position/step") == Shape{H5S_UNLIMITED});
    CHECK(in.dataset_type(p + "/position/step") == std::make_pair(H5T_INTEGER, std::size_t{8}));
    CHECK(in.dataset_type(p + "/position/time") == std::make_pair(H5T_FLOAT, std::size_t{8}));

    CHECK(in.int64s(p + "/position/step") == std::vector<std::int64_t>{0, 100, 200});
    CHECK(in.doubles(p + "/position/time") == std::vector<double>{0.0, 0.5, 1.0});
    for (const char* element : {"/velocity", "/box/edges"}) {
        CHECK(in.same_object(p + element + "/step", p + "/position/step"));
        CHECK(in.same_object(p + element + "/time", p + "/position/time"));
    }

    const auto x = in.doubles(p + "/position/value");
    const auto v = in.doubles(p + "/velocity/value");
    const auto edges = in.doubles(p + "/box/edges/value");
    for (int f = 0; f < frames; ++f) {
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < 3; ++d) {
                const std::size_t k =
                    (static_cast<std::size_t>(f) * n + i) * 3 + static_cast<std::size_t>(d);
                CHECK(x[k] == position_of(f, i)[d]);  // exact: doubles stored as doubles
                CHECK(v[k] == velocity_of(f, i)[d]);
            }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                CHECK(edges[static_cast<std::size_t>(f * 9 + r * 3 + c)] == box_of(f)(r, c));
    }
    CHECK(edges[1 * 9 + 3] == 0.7);  // frame 1, row 1 (second box vector), x component

    CHECK(in.string_attr(p + "/position/value", "unit") == "d_L");
    CHECK(in.string_attr(p + "/velocity/value", "unit") == "d_L/t0");
    CHECK(in.string_attr(p + "/box/edges/value", "unit") == "d_L");
    CHECK(in.string_attr(p + "/position/time", "unit") == "t0");

    const std::string t = "particles/tracer";
    CHECK(in.shape(t + "/position/value") == Shape{frames, 1, 3});
    CHECK_FALSE(in.exists(t + "/velocity"));
    CHECK(in.string_attr(t + "/position/value", "unit") == "mm");
    CHECK(in.string_attr(t + "/position/time", "unit") == "ms");
}

TEST_CASE("H5mdTrajectory appends beyond one chunk", "[io][h5][h5md]") {
    ScratchDir dir("h5_many_frames");
    const fs::path target = dir.path / "run.h5";
    constexpr int frames = 1500;  // more than the 1024-frame chunk of step/time
    {
        H5Output out(target);
        auto& all = out.trajectory();
        std::vector<Vec3> x(2, Vec3::Zero());
        for (int f = 0; f < frames; ++f) {
            x[1] = Vec3(f, 0, 0);
            all.append(f, 0.1 * f, x, nullptr, Mat3::Identity());
        }
        out.close();
    }
    const Reader in(target);
    CHECK(in.shape("particles/all/position/value") == Shape{frames, 2, 3});
    const auto steps = in.int64s("particles/all/position/step");
    REQUIRE(steps.size() == frames);
    CHECK(steps.back() == frames - 1);
    const auto x = in.doubles("particles/all/position/value");
    CHECK(x[(static_cast<std::size_t>(frames - 1) * 2 + 1) * 3] == frames - 1);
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
    const Reader in(target);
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
    const Reader in(target);
    CHECK(in.doubles("s/a") == std::vector<double>{1.0});
    CHECK(in.doubles("s/b") == std::vector<double>{2.0});
}
