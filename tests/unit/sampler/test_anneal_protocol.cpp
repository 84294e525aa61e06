// The anneal protocol: scene keys and their validation, a small run end to end (series, end states, results).
#include <catch2/catch.hpp>
#include <filesystem>

#include "edwards/io/H5Output.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "support/ScratchDir.hpp"
#include "support/SmallAnnealScene.hpp"

using namespace edwards;
using Catch::Matchers::Contains;

namespace {

const std::string small_scene = test::small_anneal_scene(4, R"(T_eff = 2.8e-5
steps_scale = 0.0001
threads = 2
)", R"([anneal.branches.path3]
descent = false
[anneal.branches.path3.cool]
steps = 20_000_000
T_aux_over_T_star = 1e-9
interpolation = "linear"
)");

/// Run the protocol in a scratch directory (removed afterwards); the results, with run.h5 checked written.
nlohmann::json run_in_scratch(const AnnealScene& a, const std::string& tag) {
    const test::ScratchDir dir(tag);
    nlohmann::json r;
    {
        H5Output h5(dir.path / "run.h5");
        RunContext ctx{dir.path, h5, true};
        r = run_anneal_protocol(a, ctx).to_json();
        h5.close();
    }
    CHECK(std::filesystem::exists(dir.path / "run.h5"));
    return r;
}

}  // namespace

TEST_CASE("AnnealProtocol: scene keys map to a schedule in the stated unit, steps scaled") {
    Scene s = Scene::from_string(small_scene, "small");
    s.get_string("protocol", std::nullopt);
    const AnnealScene a = read_anneal_scene(s);
    s.finish();
    const AnnealConfig& c = a.config;
    CHECK(c.energy_unit == EnergyUnit::seed);
    CHECK(c.trunk_start.T_star == 3.4e-2);
    REQUIRE(c.trunk.size() == 2);
    CHECK(c.trunk[0].steps == 4000);
    CHECK(c.trunk[0].to.T_aux == 3e-8);  // a segment without T keys keeps the previous point
    CHECK(c.trunk[1].to.T_star == 3.4e-4);
    REQUIRE(c.branches.size() == 2);
    CHECK(c.branches[0].name == "path1");
    CHECK(c.branches[0].descent);
    CHECK(c.branches[0].segments[0].to.T_star == Approx(2.8e-5));  // T_star_over_T_eff = 1
    CHECK(c.branches[1].segments[0].to.T_star == 3.4e-4);          // T* kept
    CHECK(c.branches[1].segments[0].to.T_aux == Approx(3.4e-13));  // relative to T*
    CHECK(c.branches[1].segments[0].T_aux_interpolation == Interpolation::linear);
    CHECK_FALSE(c.branches[1].descent);
    REQUIRE(a.sheared_mean_energy);
    CHECK(*a.sheared_mean_energy == 8.4e-4);  // the seed's sheared <E> in the seed unit
}

TEST_CASE("AnnealProtocol: bad schedules are refused before anything runs") {
    auto refuse = [](const std::string& extra, const std::string& what) {
        Scene s = Scene::from_string(std::string(small_scene) + extra, "bad");
        s.get_string("protocol", std::nullopt);
        CHECK_THROWS_WITH(read_anneal_scene(s), Contains(what));
    };
    refuse("[anneal.branches.path4.cool]\nsteps = 10\nT_star = 1e-3\nT_star_over_T_eff = 2.0\n",
           "both T_star");
    refuse("[anneal.branches.path4.cool]\nsteps = 10\nT_aux = 0.0\n", "linear");
    Scene s = Scene::from_string("protocol = \"anneal\"\n[anneal]\nsteps_scale = 1.0\n", "empty");
    CHECK_THROWS_WITH(read_anneal_scene(s), Contains("anneal.trunk"));
}

TEST_CASE("AnnealProtocol: a small run writes series, end states and per-path results") {
    Scene s = Scene::from_string(small_scene, "small");
    s.get_string("protocol", std::nullopt);
    const AnnealScene a = read_anneal_scene(s);
    s.finish();
    const nlohmann::json r = run_in_scratch(a, "anneal");
    REQUIRE(r["paths"].size() == 2);
    const auto& p1 = r["paths"][0];
    CHECK(p1["name"] == "path1");
    CHECK(p1["E_final"]["unit"] == "seed");
    CHECK(p1["replicas"].size() == 2);
    for (const auto& rep : p1["replicas"]) {
        CHECK(rep["descent"]["at_round_off_floor"] == true);
        CHECK(rep["descent"]["residual_end"].get<double>() < 1e-9);
        CHECK(rep["hessian"]["zero_modes"] == 3);
    }
    // This short anneal keeps a force-bearing network in every end state (the full-length seed
    // path unjams the packing: then unjammed_replicas counts the replicas without one).
    CHECK(p1["unjammed_replicas"] == 0);
    CHECK(r["paths"][1]["replicas"][0]["descent"].is_null());
    // The prepared packing's energy is seed_mean_energy seed units by construction.
    CHECK(r["prepared"]["E"]["value"].get<double>() == Approx(8.4e-4));
    CHECK(r["md_steps"].get<long>() == 2 * (4000 + 4000 + 4000 + 2000));
}

TEST_CASE("AnnealProtocol: prepare.phi brings the packing to that volume fraction before sampling") {
    std::string text = small_scene;
    const std::string at = "pressure_MPa = 10\n";
    text.insert(text.find(at) + at.size(), "phi = 0.665\n");
    Scene s = Scene::from_string(text, "at_phi");
    s.get_string("protocol", std::nullopt);
    AnnealScene a = read_anneal_scene(s);
    s.finish();
    CHECK(a.config.target_phi == 0.665);  // the key reaches the configuration
    a.config.trunk[0].steps = a.config.trunk[1].steps = 200;  // only the packing is under test here
    for (auto& b : a.config.branches) b.segments[0].steps = 200;
    AnnealScene plain = a;  // the same run without the rescale: the packing at the pressure
    plain.config.target_phi = 0;
    const nlohmann::json r0 = run_in_scratch(plain, "anneal_plain");
    CHECK(r0["prepared"]["rescaled_to_phi"] == false);
    const double phi0 = r0["prepared"]["phi"].get<double>(), P0 = r0["prepared"]["pressure"]["value"].get<double>();
    a.config.target_phi = phi0 + 0.01;
    const nlohmann::json r = run_in_scratch(a, "anneal_phi");
    CHECK(r["prepared"]["rescaled_to_phi"] == true);
    CHECK(r["prepared"]["phi"].get<double>() == Approx(phi0 + 0.01).epsilon(1e-12));
    // Denser is stiffer: as in the rescale_to_phi test, +0.01 in phi more than 1.5 times P.
    CHECK(r["prepared"]["pressure"]["value"].get<double>() > 1.5 * P0);
    CHECK(r["prepared"]["residual_force"].get<double>() <= 1e-9 * 1.0001);

    Scene bad = Scene::from_string(text.replace(text.find("phi = 0.665"), 11, "phi = 1.200"), "bad_phi");
    bad.get_string("protocol", std::nullopt);
    CHECK_THROWS_WITH(read_anneal_scene(bad), Contains("prepare.phi") && Contains("(0, 1)") && Contains("1.2"));
}
