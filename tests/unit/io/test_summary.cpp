// Tests of summary.json writing and the value/unit helpers.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <system_error>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"
#include "edwards/io/Summary.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

using edwards::test::ScratchDir;
using edwards::test::entries;
using edwards::test::slurp;

TEST_CASE("value_with_error and value_with_unit build the documented objects", "[io][summary]") {
    const json p = edwards::value_with_error(1.5e6, 2.0e4, "Pa");
    CHECK(p == json{{"value", 1.5e6}, {"error", 2.0e4}, {"unit", "Pa"}});
    const json phi = edwards::value_with_unit(0.64, "1");
    CHECK(phi == json{{"value", 0.64}, {"unit", "1"}});
    CHECK(phi.size() == 2);
}

TEST_CASE("write_summary writes pretty JSON that reads back", "[io][summary]") {
    ScratchDir dir("summary_roundtrip");
    const fs::path out = dir.path / "run_1";  // created by write_summary
    json summary;
    summary["protocol"] = "prepare";
    summary["pressure"] = edwards::value_with_error(1.0e6, 3.0e3, "Pa");
    summary["packing_fraction"] = edwards::value_with_unit(0.6401, "1");
    summary["steps"] = 123456789012LL;
    edwards::write_summary(out, summary);

    const std::string text = slurp(out / "summary.json");
    CHECK(text.back() == '\n');
    CHECK(text.find("\n  \"packing_fraction\": {\n    \"unit\"") != std::string::npos);  // indent 2
    const json back = json::parse(text);
    CHECK(back == summary);
    CHECK(back["pressure"]["value"].get<double>() == Approx(1.0e6).epsilon(1e-15));
    CHECK(back["steps"].get<long long>() == 123456789012LL);

    int entries = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(out)) ++entries;
    CHECK(entries == 1);  // no temporary left behind
}

TEST_CASE("write_summary writes non-finite doubles as null", "[io][summary]") {
    ScratchDir dir("summary_nonfinite");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    json summary;
    summary["shear_modulus"] = edwards::value_with_error(nan, inf, "Pa");
    summary["ratio"] = -inf;
    summary["list"] = {1.0, nan, 3.0};
    edwards::write_summary(dir.path, summary);

    const json back = json::parse(slurp(dir.path / "summary.json"));  // must be valid JSON
    CHECK(back["shear_modulus"]["value"].is_null());
    CHECK(back["shear_modulus"]["error"].is_null());
    CHECK(back["shear_modulus"]["unit"] == "Pa");
    CHECK(back["ratio"].is_null());
    CHECK(back["list"][0] == 1.0);
    CHECK(back["list"][1].is_null());
}

TEST_CASE("write_summary replaces an existing summary", "[io][summary]") {
    ScratchDir dir("summary_replace");
    edwards::write_summary(dir.path, json{{"attempt", 1}});
    edwards::write_summary(dir.path, json{{"attempt", 2},
                                          {"bad_utf8", std::string("a\xff"
                                                                   "b")}});
    const json back = json::parse(slurp(dir.path / "summary.json"));
    CHECK(back["attempt"] == 2);
    CHECK(back["bad_utf8"] ==
          "a\xEF\xBF\xBD"
          "b");  // U+FFFD replacement
}
