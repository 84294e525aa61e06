// The tracer CSV reader: accepted layouts, and one clear error (file, line, column) per kind of bad input.
#include <fmt/format.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "SyntheticTracers.hpp"
#include "edwards/analysis/TracerCsv.hpp"
#include "edwards/core/Error.hpp"

using edwards::parse_tracer_csv;
using edwards::TracerCsvOptions;

namespace {

/// Two particles a, b with n rows each at t = 0, 1, ..., interleaved frame by frame.
std::string two_particles(std::size_t n, const std::string& header = "particle,t,z") {
    std::string s = header + "\n";
    for (std::size_t k = 0; k < n; ++k) {
        s += "a," + std::to_string(k) + "," + std::to_string(0.001 * k) + "\n";
        s += "b," + std::to_string(k) + "," + std::to_string(-0.002 * k) + "\n";
    }
    return s;
}

edwards::TracerCsvData parse(const std::string& text, TracerCsvOptions o = {}) {
    std::istringstream in(text);
    return parse_tracer_csv(in, "data.csv", o);
}

/// The message of the InputError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text, TracerCsvOptions o = {}) {
    try {
        parse(text, o);
    } catch (const edwards::InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("tracer CSV: t column, interleaved rows, comments, quotes, CRLF, x/y and extra columns") {
    std::string text = "# tracking output\n\n\"particle\", t ,z,x,y,r\r\n";
    for (int k = 0; k < 20; ++k)
        for (const char* id : {"p1", "p2", "p3"})
            text += fmt::format("{},{},{},0.1,0.2,0.3\r\n", id, 0.5 * k, 0.01 * k);
    const auto d = parse(text);
    CHECK(d.ids == std::vector<std::string>{"p1", "p2", "p3"});
    CHECK(d.trajectories.dt == Approx(0.5));
    CHECK(d.dt_inferred);
    CHECK(d.has_xy);
    CHECK(d.ignored_columns == std::vector<std::string>{"r"});
    CHECK(d.total_rows == 60);
    CHECK(d.time_column == "t");
    REQUIRE(d.trajectories.z.size() == 3);
    CHECK(d.trajectories.z[1].size() == 20);
    CHECK(d.trajectories.z[1][19] == Approx(0.19));
    CHECK(d.first_line[0] == 4);
}

TEST_CASE("tracer CSV: frame column with an interval, gaps as missing samples, jitter within tolerance") {
    std::string text = "frame,particle,z\n";
    for (int k = 0; k < 30; ++k) {
        if (k != 7 && k != 8) text += fmt::format("{},a,{}\n", 100 + k, 0.1 * k);
        text += fmt::format("{},b,{}\n", k, 0.2 * k);
    }
    TracerCsvOptions o;
    o.frame_interval = 2.0;
    const auto d = parse(text, o);
    CHECK(d.trajectories.dt == 2.0);
    CHECK(d.time_column == "frame");
    CHECK(d.missing_samples == 2);
    CHECK(d.trajectories.z[0].size() == 30);
    CHECK(std::isnan(d.trajectories.z[0][7]));
    CHECK(d.t_start[0] == Approx(200.0));
    // Steps off by 0.8% of dt (timestamp jitter) are accepted and rounded onto the grid.
    std::string jitter = "particle,t,z\n";
    for (int k = 0; k < 20; ++k)
        jitter += fmt::format("a,{},{}\nb,{},{}\n", 10.0 * k + 0.04 * (k % 2), k, 10.0 * k, k);
    const auto j = parse(jitter);
    CHECK(j.trajectories.dt == Approx(10.0).epsilon(0.01));
    CHECK(j.missing_samples == 0);
}

TEST_CASE("tracer CSV errors name the file, the line and the column") {
    SECTION("missing columns") {
        CHECK_THAT(error_of("particle,t\na,0\n"), Catch::Contains("data.csv:1: missing column 'z'") &&
                                                      Catch::Contains("the header has: particle, t"));
        CHECK_THAT(error_of("id,t,z\n"), Catch::Contains("missing column 'particle'"));
        CHECK_THAT(error_of("particle,time,z\n"), Catch::Contains("missing column 't' (or 'frame')"));
        CHECK_THAT(error_of("particle,t,frame,z\n"), Catch::Contains("both 't' and 'frame'"));
        CHECK_THAT(error_of("particle,t,z,x\n"), Catch::Contains("column 'x' without 'y'"));
        CHECK_THAT(error_of("particle,t,z,z\n"), Catch::Contains("column 'z' appears twice"));
        CHECK_THAT(error_of("# only a comment\n"), Catch::Contains("no header line"));
        CHECK_THAT(error_of("particle,t,z\n"), Catch::Contains("no data rows"));
    }
    SECTION("frame without an interval") {
        CHECK_THAT(
            error_of("particle,frame,z\na,1,0\n"),
            Catch::Contains("data.csv:1: column 'frame' needs") && Catch::Contains("--frame-interval"));
        TracerCsvOptions o;
        o.frame_interval = 1.0;
        CHECK_THAT(error_of("particle,frame,z\na,1.5,0\n", o),
                   Catch::Contains("data.csv:2: column 'frame': '1.5' is "
                                   "not a frame number"));
    }
    SECTION("non-numeric, NaN, infinite and empty values") {
        std::string text = two_particles(20);
        CHECK_THAT(error_of(text + "a,20,abc\n"),
                   Catch::Contains("data.csv:42: column 'z': 'abc' is not a number"));
        CHECK_THAT(error_of(text + "a,20,1.5e\n"),
                   Catch::Contains("data.csv:42: column 'z': '1.5e' is not a number"));
        CHECK_THAT(error_of(text + "a,2o,1\n"),
                   Catch::Contains("data.csv:42: column 't': '2o' is not a number"));
        CHECK_THAT(error_of(text + "a,20,nan\n"),
                   Catch::Contains("data.csv:42: column 'z': NaN is not allowed"));
        CHECK_THAT(error_of(text + "a,20,NaN\n"), Catch::Contains("NaN is not allowed"));
        CHECK_THAT(error_of(text + "a,20,inf\n"),
                   Catch::Contains("data.csv:42: column 'z': 'inf' is not finite"));
        CHECK_THAT(error_of(text + "a,20,\n"), Catch::Contains("data.csv:42: column 'z': empty value"));
        CHECK_THAT(error_of(text + ",20,1\n"),
                   Catch::Contains("data.csv:42: column 'particle': empty particle label"));
        CHECK_THAT(error_of(two_particles(20, "particle,t,z,x,y") + "a,20,1,0,x\n"),
                   Catch::Contains("data.csv:2: 3 fields, but the header (line 1) has 5 columns"));
        CHECK_THAT(error_of(text + "a,20,1,2\n"), Catch::Contains("data.csv:42: 4 fields"));
    }
    SECTION("non-monotonic and off-grid times") {
        std::string text = two_particles(20);
        CHECK_THAT(
            error_of(text + "a,19,1\n"),
            Catch::Contains("data.csv:42: column 't': time 19 of particle 'a' is not after 19 (line 40)"));
        CHECK_THAT(error_of(text + "b,3,1\n"), Catch::Contains("particle 'b' is not after 19 (line 41)"));
        CHECK_THAT(error_of(text + "a,20.5,1\n"),
                   Catch::Contains(
                       "data.csv:42: column 't': time 20.5 s of particle 'a' is off the uniform grid: the "
                       "step from line 40 (t = 19 s) is 1.5 dt, dt = 1 s (the median step)"));
        TracerCsvOptions o;
        o.frame_interval = 0.3;
        CHECK_THAT(error_of(text, o),
                   Catch::Contains("data.csv:4: column 't'") && Catch::Contains("is 3.333 dt"));
    }
    SECTION("a gap longer than the grid can hold (found by fuzz_tracer_csv: 1e80 s, cast to an index)") {
        const std::string text = two_particles(20);
        CHECK_THAT(error_of(text + "a,1e80,1\n"),
                   Catch::Contains("data.csv:42: column 't': the tracks span more than 1e+08 sampling "
                                   "intervals in all (particle 'a' reaches 1e+80 dt here, after line 40)"));
        CHECK_THAT(error_of(text + "a,100000018,1\n"), Catch::Contains("span more than 1e+08"));
        CHECK(error_of(text + "a,1000000,1\n").empty());  // a long gap within the limit is a gap
    }
    SECTION("too-short trajectories and too few tracers") {
        std::string text = two_particles(20) + "c,0,0\nc,1,0\nc,2,0\n";
        CHECK_THAT(error_of(text),
                   Catch::Contains("data.csv: particle 'c' (lines 42-44) has 3 samples; at least 16 "
                                   "are needed"));
        TracerCsvOptions o;
        o.min_samples = 3;
        CHECK(error_of(text, o).empty());
        std::string one = "particle,t,z\n";
        for (int k = 0; k < 20; ++k) one += fmt::format("a,{},0\n", k);
        CHECK_THAT(error_of(one), Catch::Contains("1 particle found ('a'); at least 2 tracers are needed"));
    }
    SECTION("a file that cannot be opened") {
        CHECK_THROWS_WITH(edwards::read_tracer_csv("/nonexistent/tracers.csv"),
                          Catch::Contains("/nonexistent/tracers.csv: cannot open"));
    }
}
