// The verification pipeline end to end (a shrunk verify_quick.toml) writes every key of its summary.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;

TEST_CASE("verify_quick.toml, shrunk, runs end to end and writes all summary keys") {
    edwards::test::ScratchDir tmp("verify");  // per process: parallel suites on one machine do not collide
    const fs::path out = tmp.path / "out";
    const std::string cmd = std::string(EDWARDS_CLI) + " run " + EDWARDS_SOURCE_DIR +
                            "/protocols/verify_quick.toml --out " + out.string() +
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
