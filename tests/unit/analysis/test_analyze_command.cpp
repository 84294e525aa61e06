// `edwards analyze tracers` end to end: seed-like lab trajectories reproduce D, chi, T_eff; bad flags and
// CSVs exit 2.
//
// The command is compiled into this test (src/cli is not part of the library), so it is tested as
// registered on a CLI::App, whether or not main.cpp has wired it yet.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../../../src/cli/AnalyzeCommand.cpp"
#include "SyntheticTracers.hpp"
#include "edwards/analysis/TracerAnalysis.hpp"

namespace fs = std::filesystem;
using edwards::test::TempDir;

namespace {

struct Outcome {
    int code = 0;
    std::string out, err;
};

Outcome run(std::vector<std::string> args) {
    std::ostringstream out, err;
    CLI::App app{"edwards"};
    app.require_subcommand(1);
    add_analyze_command(app, out, err);
    std::vector<const char*> argv{"edwards"};
    for (const auto& a : args) argv.push_back(a.c_str());
    Outcome o;
    try {
        app.parse(static_cast<int>(argv.size()), argv.data());
    } catch (const CLI::ParseError& e) {
        o.code = e.get_exit_code();
        if (o.err.empty()) o.err = e.what();
    }
    o.out = out.str();
    o.err = err.str() + o.err;
    return o;
}

// The seed's 3.97 mm nylon tracers (1.12 g/cm^3) in acrylic (1.19 g/cm^3): D = 1.1e-8 m^2/s,
// chi = 9.7e-2 s/kg, 20 tracers. Tracks of up to 8 h sampled every 10 s (a Couette cell sheared at
// 2.4 mHz turns once in 7 minutes), 0 to 30% shorter, starting at different frames, with 50 um
// tracking noise and 0.2% timing jitter: long enough for the seed's ~10% error bars.
constexpr double kD = 1.1e-8, kChi = 9.7e-2, kDiameter = 3.97e-3, kRhoT = 1120, kRhoA = 1190, kG = 9.81;
constexpr double kDt = 10.0;

double seed_force() { return (kRhoA - kRhoT) * std::numbers::pi * std::pow(kDiameter, 3) / 6 * kG; }

std::string seed_like_csv(std::uint64_t seed, bool frames) {
    edwards::Random rng(seed);
    const double v = kChi * seed_force();
    const std::size_t n_frames = 2880;
    struct Track {
        std::size_t first, last;
        double x;
    };
    std::vector<Track> tracks;
    for (int i = 0; i < 20; ++i) {
        const auto len = static_cast<std::size_t>(n_frames * (1 - 0.3 * rng.uniform()));
        const auto first = static_cast<std::size_t>((n_frames - len) * rng.uniform());
        tracks.push_back({first, first + len, 0.02 + 0.1 * rng.uniform()});
    }
    std::string csv = frames ? "frame,particle,z,x,y\n" : "particle,t,z,x,y\n";
    for (std::size_t k = 0; k < n_frames; ++k)
        for (int i = 0; i < 20; ++i) {
            Track& tr = tracks[i];
            if (k < tr.first || k >= tr.last) continue;
            const double z = tr.x + 5e-5 * rng.normal();
            const double r = 0.055 + 0.002 * rng.normal(), th = 0.01 * k;
            const double t =
                kDt * k + 0.02 * rng.normal();  // drawn for frames too: the same tracks either way
            if (frames)
                csv +=
                    fmt::format("{},n{},{:.9g},{:.6g},{:.6g}\n", k, i, z, r * std::cos(th), r * std::sin(th));
            else
                csv += fmt::format("n{},{:.6f},{:.9g},{:.6g},{:.6g}\n", i, t, z, r * std::cos(th),
                                   r * std::sin(th));
            tr.x += v * kDt + std::sqrt(2 * kD * kDt) * rng.normal();
        }
    return csv;
}

std::vector<std::string> seed_flags(const fs::path& csv, const fs::path& out) {
    return {"analyze",   "tracers",          csv.string(), "--tracer-diameter",
            "3.97e-3",   "--tracer-density", "1120",       "--background-density",
            "1190",      "--gravity",        "9.81",       "--out",
            out.string()};
}

/// |x - truth| within the 95% interval of x (Student's t for 20 tracers).
bool within(double x, double err, double truth) {
    return std::abs(x - truth) <= edwards::t_quantile_95(20) * err;
}

}  // namespace

TEST_CASE("analyze tracers reproduces the seed's D, chi and T_eff from seed-like lab trajectories") {
    TempDir dir("seed");
    edwards::test::write_text(dir / "tracers.csv", seed_like_csv(2024, false));
    const Outcome o = run(seed_flags(dir / "tracers.csv", dir / "out"));
    INFO(o.out << o.err);
    REQUIRE(o.code == 0);
    const auto s = nlohmann::json::parse(edwards::test::read_text(dir / "out" / "summary.json"));
    const double D = s["D"], D_err = s["D_err"], chi = s["chi"], chi_err = s["chi_err"];
    const double T = s["T_eff"], T_err = s["T_eff_err"], Tp = s["T_eff_parametric"],
                 Tp_err = s["T_eff_parametric_err"];
    CHECK(s["F"].get<double>() == Approx(seed_force()).epsilon(1e-12));
    CHECK(s["F"].get<double>() == Approx(2.25e-5).epsilon(0.01));
    CHECK(s["n_tracers"] == 20);
    CHECK(s["units"]["D"] == "m^2/s");
    CHECK(s["units"]["chi"] == "s/kg");
    CHECK(s["units"]["T_eff"] == "J");
    CHECK(s["units"]["F"] == "N");
    CHECK(s["input"]["has_xy"] == true);
    CHECK(s["input"]["dt"].get<double>() == Approx(kDt).epsilon(1e-3));
    CHECK(s["fit_window"]["unit"] == "s");
    CHECK(s["fit_window"]["linear"] == true);
    CHECK(s["kurtosis"].size() >= 2);
    CHECK(s["gaussian"]["consistent"] == true);
    // Against the generating values, within the estimator's own 95% intervals ...
    CHECK(within(D, D_err, kD));
    CHECK(within(chi, chi_err, kChi));
    CHECK(within(T, T_err, kD / kChi));
    CHECK(within(Tp, Tp_err, kD / kChi));
    // ... with errors of the seed's size (D 9%, chi 9%, T_eff 9%) ...
    CHECK(D_err / D == Approx(0.09).margin(0.05));
    CHECK(chi_err / chi == Approx(0.09).margin(0.05));
    CHECK(T_err / T == Approx(0.12).margin(0.07));
    // ... and against the seed's reported values (their errors and ours combined).
    CHECK(std::abs(D - 1.1e-8) <= 2 * std::hypot(D_err, 0.1e-8));
    CHECK(std::abs(chi - 9.7e-2) <= 2 * std::hypot(chi_err, 0.9e-2));
    CHECK(std::abs(T - 1.1e-7) <= 2 * std::hypot(T_err, 0.1e-7));
    CHECK(std::abs(Tp - T) < 0.2 * T_err);
    // The table.
    CHECK_THAT(o.out, Catch::Contains("20 tracers") && Catch::Contains("T_eff = D/chi") &&
                          Catch::Contains("(upward)") && Catch::Contains("summary.json"));
    // The same tracks as frames with --frame-interval.
    edwards::test::write_text(dir / "frames.csv", seed_like_csv(2024, true));
    std::vector<std::string> flags = seed_flags(dir / "frames.csv", dir / "out2");
    flags.insert(flags.end(), {"--frame-interval", "10"});
    const Outcome f = run(flags);
    INFO(f.err);
    REQUIRE(f.code == 0);
    const auto sf = nlohmann::json::parse(edwards::test::read_text(dir / "out2" / "summary.json"));
    CHECK(sf["input"]["time_column"] == "frame");
    CHECK(sf["D"].get<double>() == Approx(D).epsilon(1e-3));
    CHECK(sf["chi"].get<double>() == Approx(chi).epsilon(1e-3));
}

TEST_CASE("analyze tracers: an existing summary.json is kept unless --overwrite") {
    TempDir dir("overwrite");
    edwards::test::write_text(dir / "t.csv", seed_like_csv(7, false));
    fs::create_directories(dir / "out");
    edwards::test::write_text(dir / "out" / "summary.json", "{}\n");
    Outcome o = run(seed_flags(dir / "t.csv", dir / "out"));
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Catch::Contains("already holds a summary.json"));
    CHECK(edwards::test::read_text(dir / "out" / "summary.json") == "{}\n");
    std::vector<std::string> flags = seed_flags(dir / "t.csv", dir / "out");
    flags.push_back("--overwrite");
    o = run(flags);
    CHECK(o.code == 0);
    CHECK(nlohmann::json::parse(edwards::test::read_text(dir / "out" / "summary.json")).contains("T_eff"));
}

TEST_CASE("analyze tracers: bad flags exit 2 with the flag named, before anything is written") {
    TempDir dir("flags");
    edwards::test::write_text(dir / "t.csv", seed_like_csv(3, false));
    const fs::path csv = dir / "t.csv", out = dir / "out";
    auto with = [&](const std::string& flag, const std::string& value) {
        std::vector<std::string> f = seed_flags(csv, out);
        for (std::size_t k = 0; k + 1 < f.size(); ++k)
            if (f[k] == flag) {
                f[k + 1] = value;
                return f;
            }
        f.push_back(flag);
        f.push_back(value);
        return f;
    };
    struct Case {
        std::vector<std::string> args;
        const char* message;
    };
    std::vector<std::string> no_out = seed_flags(csv, out);
    no_out.resize(no_out.size() - 2);
    std::vector<std::string> no_gravity = seed_flags(csv, out);
    no_gravity.erase(no_gravity.begin() + 9, no_gravity.begin() + 11);
    const std::vector<Case> cases = {
        {with("--tracer-diameter", "-1"), "--tracer-diameter must be a finite number > 0 m, got -1"},
        {with("--tracer-diameter", "0"), "--tracer-diameter must be a finite number > 0 m"},
        {with("--tracer-density", "heavy"), "--tracer-density must be a finite number [KG_M3], got 'heavy'"},
        {with("--background-density", "nan"), "--background-density must be a finite number"},
        {with("--gravity", "-9.81"), "--gravity must be a finite number >= 0 m/s^2"},
        {with("--frame-interval", "0"), "--frame-interval must be a finite number > 0 s"},
        {with("--min-samples", "1"), "--min-samples must be an integer >= 2"},
        {with("--min-samples", "-3"), "--min-samples must be a non-negative integer, got '-3'"},
        {with("--bootstrap", "10"), "--bootstrap must be an integer in [100, 1000000], got 10"},
        // Aborted with std::bad_alloc (exit 134) before the bound.
        {with("--bootstrap", "99999999999999"), "--bootstrap must be an integer in [100, 1000000], got 99999999999999"},
        {with("--max-lag", "30"), "--max-lag 30 s is 3 frames"},
        {with("--seed", "x"), "--seed must be a non-negative integer"},
        {no_out, "--out DIR is required"},
        {no_gravity, "--gravity M_S2 is required"},
        {{"analyze", "tracers", "--out", out.string()}, "FILE.csv is required"},
    };
    for (const Case& c : cases) {
        std::string joined;
        for (const auto& a : c.args) joined += a + " ";
        INFO(joined);
        const Outcome o = run(c.args);
        CHECK(o.code == 2);
        CHECK_THAT(o.err, Catch::StartsWith("edwards analyze tracers: ") && Catch::Contains(c.message));
        CHECK_FALSE(fs::exists(out / "summary.json"));
    }
    // --fit-window takes two values; 0 < T1 < T2.
    std::vector<std::string> f = seed_flags(csv, out);
    f.insert(f.end(), {"--fit-window", "100", "50"});
    Outcome o = run(f);
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Catch::Contains("--fit-window T1 T2 must satisfy 0 < T1 < T2"));
    f = seed_flags(csv, out);
    f.insert(f.end(), {"--fit-window", "100"});
    o = run(f);
    CHECK(o.code != 0);  // CLI11: expected 2 values
    // Unknown flags are CLI11's.
    f = seed_flags(csv, out);
    f.push_back("--temperature");
    CHECK(run(f).code != 0);
    CHECK_FALSE(fs::exists(out / "summary.json"));
}

TEST_CASE("analyze tracers: CSV errors exit 2 with file, line and column, and F = 0 gives D only") {
    TempDir dir("csv");
    std::string csv = seed_like_csv(5, false);
    const std::size_t pos =
        csv.find('\n', csv.find('\n', csv.find('\n') + 1) + 1);  // after data line 2 (line 3)
    edwards::test::write_text(dir / "bad.csv",
                              csv.substr(0, pos + 1) + "n0,1e9,abc,0,0\n" + csv.substr(pos + 1));
    Outcome o = run(seed_flags(dir / "bad.csv", dir / "out"));
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Catch::Contains((dir / "bad.csv").string() + ":4: column 'z': 'abc' is not a number"));
    o = run(seed_flags(dir / "missing.csv", dir / "out"));
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Catch::Contains("missing.csv: cannot open"));
    edwards::test::write_text(dir / "frames.csv", seed_like_csv(5, true));
    o = run(seed_flags(dir / "frames.csv", dir / "out"));
    CHECK(o.code == 2);
    CHECK_THAT(o.err, Catch::Contains("column 'frame' needs the frame interval: give --frame-interval S"));
    CHECK_FALSE(fs::exists(dir / "out" / "summary.json"));

    // Equal densities: no force, D only, with a warning; chi and T_eff written as null.
    edwards::test::write_text(dir / "good.csv", csv);
    std::vector<std::string> f = seed_flags(dir / "good.csv", dir / "out");
    f[8] = "1120";  // --background-density = tracer density
    o = run(f);
    INFO(o.err);
    REQUIRE(o.code == 0);
    const auto s = nlohmann::json::parse(edwards::test::read_text(dir / "out" / "summary.json"));
    CHECK(s["F"] == 0.0);
    CHECK(s["chi"].is_null());
    CHECK(s["T_eff"].is_null());
    CHECK(s["D"].get<double>() == Approx(kD).epsilon(0.3));
    CHECK_THAT(s["warnings"][0].get<std::string>(), Catch::Contains("F = 0"));
    CHECK(edwards::buoyant_force(kDiameter, 1360, 1190, kG) < 0);  // delrin sinks
}
