// Tests of the H5MD trajectory of H5Output: read back with the HDF5 C API (layout, shapes, values, units).
#include <catch2/catch.hpp>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "H5TestNames.hpp"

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
    const auto image_of = [](int frame, std::size_t i) {
        return Eigen::Vector3i(frame, -static_cast<int>(i), 2);
    };
    // d_L = 2 nm, t0 = 0.5 ps: the writer's factors d_L * 1e9 and t0 * 1e12 are exact to a
    // rounding or two, so values are compared to 4 ulp.
    constexpr double nm = 2.0, ps = 0.5;
    const auto near = [](double written, double expected) {
        return written == Approx(expected).epsilon(1e-15).margin(1e-300);
    };
    {
        H5Output out(target);
        auto& all = out.trajectory();
        CHECK(&all == &out.trajectory("all"));
        std::vector<Vec3> x0(n, Vec3::Zero());
        CHECK_THROWS_AS(all.append(0, 0.0, x0, nullptr, box_of(0)), std::logic_error);  // no scale yet
        out.set_reduced_units(2e-9, 0.5e-12, 1.0);
        auto& tracer = out.trajectory("tracer");  // no velocities, no images
        CHECK_THROWS_AS(all.set_particles({0, 1}, {0.5, 0.4, 0.3}), std::invalid_argument);
        all.set_particles({0, 1, 0, 1}, {0.5, 0.4, 0.5, 0.4});
        CHECK_THROWS_AS(all.set_particles({0, 1, 0, 1}, {0.5, 0.4, 0.5, 0.4}), std::invalid_argument);
        for (int f = 0; f < frames; ++f) {
            std::vector<Vec3> x(n), v(n);
            std::vector<Eigen::Vector3i> img(n);
            for (std::size_t i = 0; i < n; ++i) {
                x[i] = position_of(f, i);
                v[i] = velocity_of(f, i);
                img[i] = image_of(f, i);
            }
            all.append(100 * f, 0.5 * f, x, &v, box_of(f), &img);
            tracer.append(100 * f, 0.5 * f, {x[0]}, nullptr, box_of(f));
        }
        CHECK(all.frames() == 3);
        CHECK_THROWS_AS(tracer.set_particles({0, 1}, {0.5, 0.4}), std::invalid_argument);  // N = 1

        std::vector<Vec3> x(n, Vec3::Zero()), v(n, Vec3::Zero());
        std::vector<Eigen::Vector3i> img(n, Eigen::Vector3i::Zero());
        CHECK_THROWS_AS(all.append(100, 9.0, x, &v, box_of(0), &img),
                        std::invalid_argument);  // step repeats
        CHECK_THROWS_AS(all.append(900, 9.0, x, nullptr, box_of(0), &img), std::invalid_argument);
        CHECK_THROWS_AS(all.append(900, 9.0, x, &v, box_of(0)), std::invalid_argument);  // no image
        std::vector<Vec3> short_x(n - 1, Vec3::Zero());
        CHECK_THROWS_AS(all.append(900, 9.0, short_x, &v, box_of(0), &img), std::invalid_argument);
        std::vector<Eigen::Vector3i> short_img(n - 1, Eigen::Vector3i::Zero());
        CHECK_THROWS_AS(all.append(900, 9.0, x, &v, box_of(0), &short_img), std::invalid_argument);
        CHECK_THROWS_AS(out.trajectory("a/b"), std::invalid_argument);
        CHECK(all.frames() == 3);  // rejected frames wrote nothing
        out.close();
        CHECK_THROWS_AS(all.append(900, 9.0, x, &v, box_of(0), &img), std::logic_error);
    }

    const H5Reader in(target);
    const std::string p = "particles/all";
    CHECK(in.numeric_attribute(p + "/box", "dimension") == std::vector<double>{3});
    CHECK(in.string_attribute(p + "/box", "boundary") ==
          std::vector<std::string>{"periodic", "periodic", "periodic"});

    CHECK(in.shape(p + "/position/value") == Shape{frames, n, 3});
    CHECK(in.max_shape(p + "/position/value") == Shape{H5S_UNLIMITED, n, 3});
    CHECK(in.shape(p + "/velocity/value") == Shape{frames, n, 3});
    CHECK(in.shape(p + "/image/value") == Shape{frames, n, 3});
    CHECK(in.dataset_type(p + "/image/value") == std::make_pair(H5T_INTEGER, std::size_t{4}));
    CHECK(in.shape(p + "/box/edges/value") == Shape{frames, 3, 3});
    CHECK(in.shape(p + "/position/step") == Shape{frames});
    CHECK(in.shape(p + "/position/time") == Shape{frames});
    CHECK(in.max_shape(p + "/position/step") == Shape{H5S_UNLIMITED});
    CHECK(in.dataset_type(p + "/position/step") == std::make_pair(H5T_INTEGER, std::size_t{8}));
    CHECK(in.dataset_type(p + "/position/time") == std::make_pair(H5T_FLOAT, std::size_t{8}));

    CHECK(in.int64s(p + "/position/step") == std::vector<std::int64_t>{0, 100, 200});
    const auto times = in.doubles(p + "/position/time");
    REQUIRE(times.size() == 3);
    for (int f = 0; f < frames; ++f) CHECK(near(times[static_cast<std::size_t>(f)], 0.5 * f * ps));
    for (const char* element : {"/velocity", "/box/edges", "/image"}) {
        CHECK(in.same_object(p + element + "/step", p + "/position/step"));
        CHECK(in.same_object(p + element + "/time", p + "/position/time"));
    }

    const auto x = in.doubles(p + "/position/value");
    const auto v = in.doubles(p + "/velocity/value");
    const auto img = in.int32s(p + "/image/value");
    const auto edges = in.doubles(p + "/box/edges/value");
    for (int f = 0; f < frames; ++f) {
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < 3; ++d) {
                const std::size_t k =
                    (static_cast<std::size_t>(f) * n + i) * 3 + static_cast<std::size_t>(d);
                CHECK(near(x[k], position_of(f, i)[d] * nm));
                CHECK(near(v[k], velocity_of(f, i)[d] * nm / ps));
                CHECK(img[k] == image_of(f, i)[d]);
            }
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                CHECK(near(edges[static_cast<std::size_t>(f * 9 + r * 3 + c)], box_of(f)(r, c) * nm));
    }
    CHECK(near(edges[1 * 9 + 3], 0.7 * nm));  // frame 1, row 1 (second box vector), x: the tilt

    CHECK(in.string_attr(p + "/position/value", "unit") == "nm");
    CHECK(in.string_attr(p + "/velocity/value", "unit") == "nm ps-1");
    CHECK(in.string_attr(p + "/box/edges/value", "unit") == "nm");
    CHECK(in.string_attr(p + "/position/time", "unit") == "ps");
    CHECK_FALSE(in.has_attribute(p + "/image/value", "unit"));
    CHECK(in.int32s(p + "/species") == std::vector<std::int32_t>{0, 1, 0, 1});
    const auto radius = in.doubles(p + "/radius");
    REQUIRE(radius.size() == n);
    CHECK(near(radius[1], 0.4 * nm));
    CHECK(in.string_attr(p + "/radius", "unit") == "nm");

    const std::string t = "particles/tracer";
    CHECK(in.shape(t + "/position/value") == Shape{frames, 1, 3});
    CHECK_FALSE(in.exists(t + "/velocity"));
    CHECK_FALSE(in.exists(t + "/image"));
    CHECK_FALSE(in.exists(t + "/species"));
}

TEST_CASE("H5mdTrajectory appends beyond one chunk", "[io][h5][h5md]") {
    ScratchDir dir("h5_many_frames");
    const fs::path target = dir.path / "run.h5";
    constexpr int frames = 1500;  // more than the 1024-frame chunk of step/time
    {
        H5Output out(target);
        out.set_reduced_units(1e-9, 1e-12, 1.0);  // d_L = 1 nm, t0 = 1 ps
        auto& all = out.trajectory();
        std::vector<Vec3> x(2, Vec3::Zero());
        for (int f = 0; f < frames; ++f) {
            x[1] = Vec3(f, 0, 0);
            all.append(f, 0.1 * f, x, nullptr, Mat3::Identity());
        }
        out.close();
    }
    const H5Reader in(target);
    CHECK(in.shape("particles/all/position/value") == Shape{frames, 2, 3});
    const auto steps = in.int64s("particles/all/position/step");
    REQUIRE(steps.size() == frames);
    CHECK(steps.back() == frames - 1);
    const auto x = in.doubles("particles/all/position/value");
    // 1e-9 m * 1e9 nm/m is 1 to one rounding: frames - 1 in nm to a few ulp.
    CHECK(x[(static_cast<std::size_t>(frames - 1) * 2 + 1) * 3] == Approx(frames - 1).epsilon(1e-15));
}
