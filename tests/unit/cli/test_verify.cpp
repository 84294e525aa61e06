// The verification pipeline end to end (a shrunk verify_anneal_quick.toml) writes every key of its summary.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;

TEST_CASE("verify_anneal_quick.toml, shrunk, runs end to end and writes all summary keys") {
    edwards::test::ScratchDir tmp("verify");  // per process: parallel suites on one machine do not collide
    const fs::path out = tmp.path / "out";
    const std::string cmd = std::string(EDWARDS_CLI) + " run " + EDWARDS_SOURCE_DIR +
                            "/protocols/verify_anneal_quick.toml --out " + out.string() +
                            " --quiet --set verify.n=32 --set verify.shear.measure_strain=2 --set verify.shear.samples=500"
                            " --set verify.shear.replicas=2 --set verify.anneal.steps_scale=2e-5"
                            " --set verify.anneal.replicas=2 --set verify.search.max_evaluations=4 > " +
                            (out.string() + ".log") + " 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    REQUIRE(in.good());
    const nlohmann::json s = nlohmann::json::parse(in);
    const nlohmann::json& r = s.at("results");
    for (const char* key : {"T_eff", "T_eff_err", "X_E", "X_E_err", "ratio", "ratio_err", "E_target", "E_target_err",
                            "path1_E", "path1_percentile", "evaluations", "wall_seconds", "stages", "verdict"})
        CHECK(r.contains(key));
    CHECK(r.at("T_eff").is_number());
    CHECK(r.at("E_target").get<double>() > 0);
    CHECK(r.at("evaluations").get<int>() >= 2);
    // X_E is a number exactly when the search converged; otherwise null with the outcome stated.
    CHECK(r.at("X_E").is_number() == (r.at("search_outcome") == "converged"));
    // The quenched sheared states (the target): their range brackets their mean, and all are jammed.
    const nlohmann::json& is = r.at("stages").at("shear").at("inherent_structures");
    CHECK(is.at("E_min").get<double>() > 0);
    CHECK(is.at("E_min").get<double>() <= is.at("E_mean").get<double>());
    CHECK(is.at("E_mean").get<double>() <= is.at("E_max").get<double>());
    // The anneal runs at the sheared system's volume fraction (verify.anneal.at_shear_phi).
    CHECK(r.at("anneal_phi").get<double>() == r.at("stages").at("shear").at("phi_mean").get<double>());
    // Both shear replicas run at one volume fraction: the mean of the volumes their pre-shears reached.
    const auto& sh = r.at("stages").at("shear");
    CHECK(sh.at("common_phi") == true);
    const auto pre = sh.at("phi_after_preshear").get<std::vector<double>>();
    REQUIRE(pre.size() == 2);
    CHECK(pre[0] != pre[1]);  // different packings reach different volumes
    for (double phi : sh.at("phi_replicas").get<std::vector<double>>())
        CHECK(phi == Approx((pre[0] + pre[1]) / 2).epsilon(1e-12));
    // The shared volume's own run-to-run error: the standard error of the two pre-shear volumes.
    CHECK(sh.at("phi_common_err").get<double>() == Approx(std::abs(pre[0] - pre[1]) / 2).epsilon(1e-9));
    CHECK_THAT(sh.at("errors_condition").get<std::string>(), Catch::Contains("conditional"));
    // The anneals start from the prepared packing rescaled to that volume and force balanced (its
    // measured phi, from its box, not the requested one).
    const auto& pk = r.at("anneal_packing");
    CHECK(pk.at("rescaled_to_phi") == true);
    CHECK(pk.at("phi").get<double>() == Approx((pre[0] + pre[1]) / 2).epsilon(1e-12));
    CHECK(pk.at("pressure_Pa").get<double>() > 0);
    CHECK(pk.at("residual_force").get<double>() <= 1e-9 * 1.0001);  // prepare's force_tol
    CHECK(fs::exists(out / "run.h5"));
    fs::remove_all(out);
}

namespace {
// <E>_X over the counted states of a summary with the flat weights 48 / |Aut s|.
double flat_average(const nlohmann::json& states, double X) {
    double E0 = 1e300;
    for (const auto& s : states) E0 = std::min(E0, s.at("E").get<double>());
    double num = 0, den = 0;
    for (const auto& s : states) {
        const double E = s.at("E").get<double>(), w = s.at("flat_weight").get<double>() * std::exp(-(E - E0) / X);
        num += w * E;
        den += w;
    }
    return num / den;
}
}  // namespace

TEST_CASE("verify_quick.toml (the count), shrunk to N = 6: X_E solves the flat average of the counted states") {
    edwards::test::ScratchDir tmp("verify_count");
    const fs::path out = tmp.path / "out";
    const std::string cmd = std::string(EDWARDS_CLI) + " run " + EDWARDS_SOURCE_DIR + "/protocols/verify_quick.toml --out " +
                            out.string() +
                            " --quiet --set verify.n=6 --set verify.shear.measure_strain=4 --set verify.shear.samples=800"
                            " --set verify.shear.replicas=8 --set verify.count.quenches=4000 --set verify.count.bootstrap=50 > " +
                            (out.string() + ".log") + " 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    REQUIRE(in.good());
    const nlohmann::json r = nlohmann::json::parse(in).at("results");
    const nlohmann::json& states = r.at("count").at("states");
    REQUIRE(states.size() >= 2);
    // The sheared copies are quenched in the counted (cubic) box: each quenched energy is one of the
    // counted states' (to the quench's force tolerance, ~1e-9 relative). In the sheared box at its
    // offset they are other states altogether (at N = 6, E_min 6.6e-3 against 1.86e-2 for the count).
    const nlohmann::json& is = r.at("stages").at("shear").at("inherent_structures");
    for (const char* key : {"E_min", "E_max"}) {
        const double E = is.at(key).get<double>();
        double nearest = 1e300;
        for (const auto& s : states) nearest = std::min(nearest, std::abs(s.at("E").get<double>() - E) / E);
        INFO(key << " = " << E);
        CHECK(nearest < 1e-7);
    }
    // The count is complete at N = 6 (13 states): X_E is given, and it solves <E>_flat(X_E) = E_target.
    REQUIRE(r.at("diagnostics_pass") == true);
    REQUIRE(r.at("X_E").is_number());
    const double X = r.at("X_E").get<double>(), T = r.at("T_eff").get<double>();
    CHECK(flat_average(states, X) == Approx(r.at("E_target").get<double>()).epsilon(1e-9));
    CHECK(r.at("ratio").get<double>() == Approx(X / T).epsilon(1e-12));
    CHECK(r.at("X_E_err").get<double>() > 0);
    CHECK(r.at("ratio_err").get<double>() > 0);
    // Not only the extremes: the canonical test matched every quenched energy to a counted state.
    REQUIRE_FALSE(r.at("canonical_fits").empty());
    for (const auto& f : r.at("canonical_fits")) CHECK(f.at("unmatched").get<int>() == 0);
    // Every target x measure is reported; the flat quenched one is X_E.
    CHECK(r.at("estimates").size() == 6);
    CHECK(r.at("estimates").at(0).at("X_E").get<double>() == X);
    CHECK(fs::exists(out / "states.xyz"));
}

TEST_CASE("verify_exchange.toml, shrunk below equilibration: no X_E, the reason, the count beside it, and a target "
          "its budget stops") {
    edwards::test::ScratchDir tmp("verify_exchange");
    const fs::path out = tmp.path / "out";
    const std::string cmd = std::string(EDWARDS_CLI) + " run " + EDWARDS_SOURCE_DIR +
                            "/protocols/verify_exchange.toml --out " + out.string() +
                            " --quiet --set verify.shear.measure_strain=3 --set verify.shear.samples=600"
                            " --set verify.shear.replicas=4 --set verify.exchange.rounds=400"
                            " --set verify.exchange.equilibration_rounds=50 --set verify.exchange.reference_quenches=3000"
                            " --set verify.exchange.T_aux_over_T_star=[1e-5,1e-3] --set verify.exchange.rows=6"
                            " --set verify.exchange.target_rel_error_X_E=0.05 --set verify.exchange.max_rounds=600 > " +
                            (out.string() + ".log") + " 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    REQUIRE(in.good());
    const nlohmann::json r = nlohmann::json::parse(in).at("results");
    // 400 rounds on a ladder that stops at T_aux / T* = 1e-3: no replica gets round trips enough.
    CHECK(r.at("diagnostics_pass") == false);
    CHECK(r.at("X_E").is_null());  // NaN is written as null
    CHECK(r.at("verdict").get<std::string>().rfind("no X_E: the exchange's diagnostics fail", 0) == 0);
    // Both measures for both targets from the sampler, and the three of the reference count.
    CHECK(r.at("estimates").size() == 4);
    CHECK(r.at("reference_estimates").size() == 6);
    CHECK(r.at("exchange").contains("diagnostics"));
    CHECK(fs::exists(out / "states.xyz"));
    // X_E to 5%: without a round trip there is no error to meet it, so the run extends to its budget
    // (400 + a block of 400 cut to 200 rounds), says so beside X_E, and costs 650 rounds x 10 steps x 24 rungs.
    const nlohmann::json& t = r.at("exchange").at("target");
    CHECK(t.at("target_met") == false);
    CHECK(t.at("stopped_by") == "max_rounds");
    CHECK(t.at("blocks") == 1);
    CHECK(t.at("production_rounds") == 600);
    CHECK(r.at("target_met") == false);
    CHECK(t.at("cost").at("steps") == 650L * 10 * 24);
    CHECK(r.at("cost").at("steps") == t.at("cost").at("steps"));
    CHECK(r.at("exchange").at("rounds") == 650);
}
