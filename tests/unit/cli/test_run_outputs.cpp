// `edwards run` outputs: an existing summary.json kept without --overwrite, a tiny valid run writing
// complete outputs with the resolved scene, and the same scene and seed giving identical results.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "RunCli.hpp"

using namespace edwards::test;
namespace fs = std::filesystem;

namespace {

/// Strips every "wall_seconds" member (timings differ between identical runs).
nlohmann::json without_wall_times(nlohmann::json j) {
    if (j.is_object()) {
        j.erase("wall_seconds");
        for (auto& [k, v] : j.items()) v = without_wall_times(v);
    } else if (j.is_array()) {
        for (auto& v : j) v = without_wall_times(v);
    }
    return j;
}

std::vector<std::string> leftover_temporaries(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos)
            found.push_back(e.path().string());
    return found;
}

const std::vector<std::string> k_tiny = {"--set",  "prepare.n=16",
                                         "--set",  "prepare.replicas=1",
                                         "--set",  "prepare.pressures_MPa=[10]",
                                         "--set",  "prepare.frictional=false",
                                         "--quiet"};

}  // namespace

TEST_CASE("edwards run keeps an existing summary.json unless --overwrite is given") {
    TempDir tmp("overwrite");
    const fs::path scene = tmp / "scene.toml";
    write_text(scene, SceneParts{}.text());
    const fs::path out = tmp / "out";
    fs::create_directories(out);
    const std::string sentinel = "{\"sentinel\": \"an earlier run\"}\n";
    write_text(out / "summary.json", sentinel);
    const auto before = snapshot(out);

    const CliResult refused = run_cli({"run", scene.string(), "--out", out.string(), "--quiet"}, tmp);
    INFO("stderr: " << refused.err);
    CHECK(refused.status == 2);
    CHECK(refused.err.find("--overwrite") != std::string::npos);
    CHECK(refused.err.find(out.string()) != std::string::npos);
    CHECK(read_text(out / "summary.json") == sentinel);
    CHECK(snapshot(out) == before);  // no run.h5, no packings/

    const CliResult replaced =
        run_cli({"run", scene.string(), "--out", out.string(), "--quiet", "--overwrite"}, tmp);
    INFO("stderr: " << replaced.err);
    REQUIRE(replaced.status == 0);
    const std::string text = read_text(out / "summary.json");
    CHECK(text != sentinel);
    const auto summary = nlohmann::json::parse(text);
    CHECK(summary.at("protocol") == "prepare");
    CHECK_FALSE(summary.contains("sentinel"));
    CHECK(fs::exists(out / "run.h5"));
    CHECK(leftover_temporaries(out).empty());
}

TEST_CASE("edwards run: a tiny valid run writes summary.json with resolved defaults and run.h5") {
    TempDir tmp("valid");
    // Only the protocol in the file: everything else is a default or a --set.
    const fs::path scene = tmp / "minimal.toml";
    write_text(scene, "protocol = \"prepare\"\n");
    const fs::path out = tmp / "out";
    const CliResult r = run_cli(concat({"run", scene.string(), "--out", out.string()}, k_tiny), tmp);
    INFO("stderr: " << r.err);
    REQUIRE(r.status == 0);
    REQUIRE(fs::is_regular_file(out / "summary.json"));
    CHECK(fs::is_regular_file(out / "run.h5"));
    CHECK(fs::file_size(out / "run.h5") > 0);
    CHECK(fs::is_regular_file(out / "packings" / "frictionless_10MPa_r0.xyz"));
    CHECK(fs::is_regular_file(out / "packings" / "frictionless_10MPa_r0.data"));
    const auto left = leftover_temporaries(out);
    INFO("leftover temporaries: " << left.size());
    CHECK(left.empty());
    CHECK(r.err.empty());  // --quiet: no progress line, no warnings

    const auto s = nlohmann::json::parse(read_text(out / "summary.json"));
    CHECK(s.at("protocol") == "prepare");
    CHECK(s.at("scene_file") == scene.string());
    CHECK(s.contains("engine"));
    CHECK(s.at("wall_seconds").get<double>() >= 0);
    const auto& packings = s.at("results").at("packings");
    REQUIRE(packings.size() == 1);
    const auto& pk = packings[0];
    CHECK(pk.at("model") == "frictionless");
    CHECK(pk.at("replicas") == 1);
    const double phi = pk.at("phi").at("value").get<double>();
    CHECK(phi > 0.5);
    CHECK(phi < 0.75);
    CHECK(pk.at("pressure").at("unit") == "Pa");
    const double P = pk.at("pressure").at("value").get<double>();
    CHECK(std::abs(P / 1e7 - 1) < 1e-3);
    CHECK(pk.at("target_pressure").at("value").get<double>() == Approx(1e7));
    CHECK(pk.at("packings").at(0).at("converged") == true);

    // The resolved scene: overrides and every default the protocol read.
    const auto& sc = s.at("scene");
    CHECK(sc.at("material").at("shear_modulus").get<double>() == Approx(29e9));
    CHECK(sc.at("material").at("poisson_ratio").get<double>() == Approx(0.2));
    CHECK(sc.at("material").at("density").get<double>() == Approx(2600));
    CHECK(sc.at("material").at("radius_large").get<double>() == Approx(1e-4));
    CHECK(sc.at("material").at("radius_ratio").get<double>() == Approx(0.818));
    CHECK(sc.at("prepare").at("n") == 16);
    CHECK(sc.at("prepare").at("replicas") == 1);
    CHECK(sc.at("prepare").at("frictional") == false);
    CHECK(sc.at("prepare").at("frictionless") == true);
    CHECK(sc.at("prepare").at("pressures_MPa").size() == 1);
    CHECK(sc.at("prepare").at("pressures_MPa")[0].get<double>() == Approx(10));
    CHECK(sc.at("prepare").at("mu").get<double>() == Approx(0.3));
    CHECK(sc.at("prepare").at("skin").get<double>() == Approx(0.1));
    CHECK(sc.at("prepare").at("pressure_tol").get<double>() == Approx(1e-4));
    CHECK(sc.at("prepare").at("route") == "sequential");
    CHECK(sc.at("seed") == 1);
}

TEST_CASE("edwards run: the same scene and --seed give identical results") {
    TempDir tmp("repro");
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/prepare.toml";
    auto run = [&](const std::string& dir, const std::string& seed) {
        const fs::path out = tmp / dir;
        const CliResult r =
            run_cli(concat({"run", scene, "--out", out.string(), "--seed", seed}, k_tiny), tmp);
        INFO("stderr: " << r.err);
        REQUIRE(r.status == 0);
        return nlohmann::json::parse(read_text(out / "summary.json"));
    };
    const auto a = run("a", "7");
    const auto b = run("b", "7");
    CHECK(a.at("scene").at("seed") == 7);
    // Bitwise on purpose: the same inputs must give the same numbers.
    CHECK(without_wall_times(a.at("results")).dump() == without_wall_times(b.at("results")).dump());
    CHECK(a.at("scene") == b.at("scene"));
    // And the seed does reach the computation.
    const auto c = run("c", "8");
    CHECK(without_wall_times(a.at("results")).dump() != without_wall_times(c.at("results")).dump());
}
