// The shear_states protocol through the CLI: each state's results are bitwise those of the shear
// protocol run alone at that state (a pressure, or a volume fraction reached from the scene's pressure),
// its series and files carry the state's name, and the trends and verdicts are reported per model and rate.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "RunCli.hpp"
#include "unit/io/H5Reader.hpp"

using namespace edwards::test;

namespace {

/// A 32-grain frictionless shear, two rates, two replicas, strain 0.2 + 0.2 + 0.4 (about a second each).
std::string shear_keys(const std::string& protocol) {
    return "protocol = \"" + protocol + "\"\nseed = 3\n[shear]\nn = 32\npressure_MPa = 10.0\nreplicas = 2\n"
           "inertial_numbers = [1e-2, 2e-2]\nquasi_static_max_I = 1\npreshear_strain = 0.2\n"
           "equilibration_strain = 0.2\nmeasure_strain = 0.4\nsamples = 80\nquench_every = 10\n"
           "[shear.tracers.large]\nspecies = \"large\"\nfraction = 0.5\nforce_over_Pd2 = 0.2\n"
           "[shear.tracers.small]\nspecies = \"small\"\nfraction = 0.5\nforce_over_Pd2 = 0.2\n";
}

nlohmann::json without_clocks(const nlohmann::json& results) {
    nlohmann::json flat = results.flatten();
    for (auto it = flat.begin(); it != flat.end();)
        it = it.key().find("seconds") != std::string::npos || it.key() == "/table" ? flat.erase(it) : std::next(it);
    return flat;
}

nlohmann::json run_results(const TempDir& work, const std::string& name, const std::string& scene) {
    const fs::path file = work / (name + ".toml"), out = work / name;
    write_text(file, scene);
    const CliResult r = run_cli({"run", file.string(), "--out", out.string(), "--quiet"}, work);
    INFO(r.err);
    REQUIRE(r.status == 0);
    return nlohmann::json::parse(read_text(out / "summary.json")).at("results");
}

}  // namespace

TEST_CASE("edwards run: a shear_states scene gives, per state, the shear protocol's results at that state") {
    TempDir work("shear_states");
    const nlohmann::json states = run_results(
        work, "states", shear_keys("shear_states") + "[states.P10]\npressure_MPa = 10.0\n[states.P30]\npressure_MPa = 30.0\n"
                                                      "[states.loose]\nphi = 0.62\n");
    const nlohmann::json p10 = run_results(work, "p10", shear_keys("shear"));
    std::string p30_keys = shear_keys("shear");
    p30_keys.replace(p30_keys.find("pressure_MPa = 10.0"), 19, "pressure_MPa = 30.0");
    const nlohmann::json p30 = run_results(work, "p30", p30_keys);
    std::string loose_keys = shear_keys("shear");
    loose_keys.replace(loose_keys.find("replicas = 2"), 12, "replicas = 2\nphi = 0.62");
    const nlohmann::json loose = run_results(work, "loose", loose_keys);

    REQUIRE(states.at("states").size() == 3);
    const nlohmann::json& s0 = states.at("states")[0];
    CHECK(s0.at("name") == "P10");
    CHECK(s0.at("pressure_MPa") == 10.0);
    CHECK(s0.at("phi").is_null());
    CHECK(without_clocks(s0.at("results")) == without_clocks(p10));
    CHECK(without_clocks(states.at("states")[1].at("results")) == without_clocks(p30));
    const nlohmann::json& s2 = states.at("states")[2];
    CHECK(s2.at("phi") == 0.62);
    CHECK(s2.at("preparation_pressure_MPa").get<double>() == Approx(10.0));
    CHECK(without_clocks(s2.at("results")) == without_clocks(loose));
    CHECK(s2.at("results").at("phi").get<double>() == Approx(0.62).epsilon(1e-12));
    // The states differ (a test of the comparison itself).
    CHECK(without_clocks(s0.at("results")) != without_clocks(states.at("states")[1].at("results")));

    // One verdict per state and model (two rates each), one trend per model and rate over the three states.
    CHECK(states.at("rate_independence").size() == 3);
    REQUIRE(states.at("trends_against_phi").size() == 2);
    const nlohmann::json& t = states.at("trends_against_phi")[0];
    CHECK(t.at("model") == "frictionless");
    CHECK(t.at("inertial_number") == 0.01);
    CHECK(t.at("phi_mean").size() == 3);
    CHECK(t.at("phi_mean")[2].get<double>() == Approx(0.62).epsilon(1e-12));
    CHECK(t.at("T_eff")[1] == p30.at("runs")[0].at("T_eff"));
    // The log trend counts the states with T_eff > 0 and an error (a 32-grain run to strain 0.4 can
    // measure a negative T_eff); three such states leave one degree of freedom.
    std::size_t usable = 0;
    for (std::size_t k = 0; k < 3; ++k)
        usable += t.at("T_eff")[k].get<double>() > 0 && t.at("T_eff_err")[k].get<double>() > 0;
    INFO(t.dump());
    CHECK(usable >= 2);
    CHECK(t.at("T_eff_against_phi").at("dof") == usable - 2);
    CHECK(std::isfinite(t.at("T_eff_against_phi").at("dlnT_dphi").get<double>()));
    CHECK_THAT(states.at("table").get<std::string>(),
               Catch::Contains("state P10 (P = 10 MPa)") && Catch::Contains("state loose (phi = 0.62)") &&
                   Catch::Contains("d ln T_eff / d phi"));

    // Each state's series and files under its name.
    const H5Reader h5(work / "states" / "run.h5");
    CHECK(h5.exists("observables/shear_P30_frictionless_I0.02_energy/value"));
    CHECK(h5.exists("observables/shear_loose_frictionless_I0.01_energy/value"));
    CHECK(h5.exists("shear/P10_frictionless_I0.01/msd_dz"));
    CHECK(fs::exists(work / "states" / "end_states" / "shear_loose_frictionless_I0.02.xyz"));
    CHECK(h5.doubles("observables/shear_P30_frictionless_I0.02_energy/value") ==
          H5Reader(work / "p30" / "run.h5").doubles("observables/shear_frictionless_I0.02_energy/value"));
    CHECK_FALSE(t.at("one_shear_rate").get<bool>());

    SECTION("shear.rate_pressure_MPa: every state at one shear rate per I; the state at that pressure unchanged") {
        std::string keys = shear_keys("shear_states");
        keys.replace(keys.find("replicas = 2"), 12, "replicas = 2\nrate_pressure_MPa = 10.0");
        const nlohmann::json one = run_results(work, "one_rate", keys + "[states.P10]\npressure_MPa = 10.0\n"
                                                                        "[states.P30]\npressure_MPa = 30.0\n");
        CHECK(without_clocks(one.at("states")[0].at("results")) == without_clocks(p10));
        const nlohmann::json& r30 = one.at("states")[1].at("results").at("runs");
        CHECK(r30[0].at("shear_rate").at("value") == p10.at("runs")[0].at("shear_rate").at("value"));
        CHECK(r30[1].at("shear_rate").at("value") == p10.at("runs")[1].at("shear_rate").at("value"));
        CHECK(r30[0].at("shear_rate").at("value") != p30.at("runs")[0].at("shear_rate").at("value"));
        CHECK(one.at("trends_against_phi")[0].at("one_shear_rate").get<bool>());
    }
}

TEST_CASE("edwards run: a shear_states sweep run one state at a time (only_state) and put back together (from) "
          "gives the one-run summary bitwise") {
    TempDir work("shear_states_pieces");
    const std::string states = "[states.P10]\npressure_MPa = 10.0\n[states.loose]\nphi = 0.62\n";
    const std::string scene = shear_keys("shear_states") + states;
    const nlohmann::json whole = run_results(work, "whole", scene);
    // Each piece: one state, its results and verdicts those of the whole run, no trends.
    // The P10 piece with a checkpoint interval the combining scene does not give (an execution-only key).
    std::string p10_scene = scene;
    p10_scene.replace(p10_scene.find("replicas = 2"), 12, "replicas = 2\ncheckpoint_seconds = 600");
    const nlohmann::json p10 = run_results(work, "piece_P10", "only_state = \"P10\"\n" + p10_scene);
    const nlohmann::json loose = run_results(work, "piece_loose", "only_state = \"loose\"\n" + scene);
    REQUIRE(p10.at("states").size() == 1);
    CHECK(p10.at("trends_against_phi").empty());
    CHECK(without_clocks(p10.at("states")[0]) == without_clocks(whole.at("states")[0]));
    CHECK(loose.at("rate_independence")[0] == whole.at("rate_independence")[1]);
    // Put back together, with the state's key after the piece's own; the threads are not part of it.
    std::string combined = shear_keys("shear_states");
    combined.replace(combined.find("replicas = 2"), 12, "replicas = 2\nthreads = 2");
    combined += "[states.P10]\npressure_MPa = 10.0\nfrom = \"" + (work / "piece_P10" / "summary.json").string() +
                "\"\n[states.loose]\nphi = 0.62\nfrom = \"" + (work / "piece_loose" / "summary.json").string() + "\"\n";
    const nlohmann::json back = run_results(work, "back", combined);
    REQUIRE(back.at("states").size() == 2);
    CHECK(back.at("states")[1].at("from").at("file") == (work / "piece_loose" / "summary.json").string());
    CHECK(back.at("states")[1].at("from").at("engine").at("git_hash").is_string());
    nlohmann::json without_from = back;
    for (auto& st : without_from.at("states")) st.erase("from");
    CHECK(without_clocks(without_from) == without_clocks(whole));
    CHECK(back.at("trends_against_phi") == whole.at("trends_against_phi"));  // to the bit, clocks have no part
    CHECK_THAT(back.at("table").get<std::string>(),
               Catch::Contains("state P10 (P = 10 MPa; from " + (work / "piece_P10" / "summary.json").string() +
                               ", engine "));
    // Loaded again from the combined summary: each state still names the piece that measured it.
    std::string again = combined;
    for (const char* piece : {"piece_P10", "piece_loose"}) {
        const std::string f = (work / piece / "summary.json").string();
        again.replace(again.find(f), f.size(), (work / "back" / "summary.json").string());
    }
    const nlohmann::json twice = run_results(work, "twice", again);
    CHECK(twice.at("states")[0].at("from").at("file") == (work / "piece_P10" / "summary.json").string());
    CHECK(twice.at("trends_against_phi") == whole.at("trends_against_phi"));

    SECTION("a piece of another scene, a state it does not hold, or only_state naming a loaded state are refused") {
        std::string other = combined;
        other.replace(other.find("seed = 3"), 8, "seed = 4");
        const fs::path file = work / "other.toml";
        write_text(file, other);
        CliResult r = run_cli({"run", file.string(), "--out", (work / "other").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("states.P10.from") && Catch::Contains("piece_P10") &&
                              Catch::Contains("another scene") && Catch::Contains("seed (3 then, 4 now)"));
        CHECK_FALSE(fs::exists(work / "other" / "summary.json"));
        std::string wrong = combined;
        wrong.replace(wrong.find("piece_loose"), 11, "piece_P10");
        write_text(file, wrong);
        r = run_cli({"run", file.string(), "--out", (work / "wrong").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("states.loose.from") && Catch::Contains("no state 'loose'"));
        std::string moved = combined;  // the state's own key
        moved.replace(moved.find("pressure_MPa = 10.0\nfrom"), 19, "pressure_MPa = 11.0");
        write_text(file, moved);
        r = run_cli({"run", file.string(), "--out", (work / "moved").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("states.P10.pressure_MPa (10.0 then, 11.0 now)"));
        std::string not_json = combined;  // a scene file where a summary is expected
        not_json.replace(not_json.find((work / "piece_loose" / "summary.json").string()),
                         (work / "piece_loose" / "summary.json").string().size(), file.string());
        write_text(file, not_json);
        r = run_cli({"run", file.string(), "--out", (work / "not_json").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("states.loose.from") && Catch::Contains("not JSON"));
        write_text(file, "only_state = \"P10\"\n" + combined);
        r = run_cli({"run", file.string(), "--out", (work / "only").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("only_state") && Catch::Contains("nothing would run"));
        write_text(file, "only_state = \"P30\"\n" + scene);
        r = run_cli({"run", file.string(), "--out", (work / "unknown").string(), "--quiet"}, work);
        CHECK(r.status != 0);
        CHECK_THAT(r.err, Catch::Contains("only_state") && Catch::Contains("P10") && Catch::Contains("loose"));
    }
}
