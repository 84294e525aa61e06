// `prepare.from` end to end: a packing the prepare protocol exported starts a shear; the shear's end state
// is exported (tilted by the Lees-Edwards offset) and refused as a start.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "RunCli.hpp"
#include "edwards/io/Configuration.hpp"

using namespace edwards::test;

namespace {

/// A short shear of 32 spheres at 10 MPa that starts from the packing file `from` (prepare.from).
std::string shear_from(const fs::path& from) {
    return "protocol = \"shear\"\nseed = 1\n[material]\nshear_modulus = 29e9\npoisson_ratio = 0.2\n"
           "[prepare]\nfrom = \"" + from.string() + "\"\n"
           "[shear]\nn = 32\npressure_MPa = 10\ninertial_numbers = [1e-2]\npreshear_strain = 0.1\n"
           "equilibration_strain = 0.1\nmeasure_strain = 0.5\nsamples = 100\n"
           "[shear.tracers.all]\nfraction = 0.5\n";
}

}  // namespace

TEST_CASE("edwards run: a shear starts from a packing exported by prepare (prepare.from)") {
    TempDir work("start_from_file");
    SceneParts prep;
    prep.prepare = "n = 32\nreplicas = 1\npressures_MPa = [10]\nfrictional = false\n";
    write_text(work / "prepare.toml", prep.text());
    const CliResult p = run_cli({"run", (work / "prepare.toml").string(), "--out", (work / "p").string(), "--quiet"}, work);
    REQUIRE(p.status == 0);
    const fs::path packing = work / "p" / "packings" / "frictionless_10MPa_r0.data";
    REQUIRE(fs::exists(packing));

    const std::string shear = shear_from(packing);
    write_text(work / "shear.toml", shear);
    const CliResult s = run_cli({"run", (work / "shear.toml").string(), "--out", (work / "s").string(), "--quiet"}, work);
    INFO(s.err);
    REQUIRE(s.status == 0);
    // The shear's packing is the file's: the compression to 10 MPa from a packing already there changes
    // nothing, so phi before the pre-shear is the prepared phi (to the round-off of m -> d_L -> m).
    const auto ps = nlohmann::json::parse(read_text(work / "p" / "summary.json"));
    const auto ss = nlohmann::json::parse(read_text(work / "s" / "summary.json"));
    const double phi_prepared = ps["results"]["packings"][0]["packings"][0]["phi"].get<double>();
    CHECK(ss["results"]["phi_before_preshear"].get<double>() == Approx(phi_prepared).epsilon(1e-12));
    CHECK(ss["scene"]["prepare"]["from"] == packing.string());
    CHECK_FALSE(fs::exists(work / "s" / "trajectories"));  // no output.xyz_every: no extended XYZ trajectory

    // The end state, in both formats, with the sheared box: its xy tilt is the Lees-Edwards offset, in [0, Lx).
    for (const char* ext : {".xyz", ".data"}) {
        const fs::path end = work / "s" / "end_states" / (std::string("shear_frictionless_I0.01") + ext);
        REQUIRE(fs::exists(end));
        const edwards::Configuration c = edwards::read_configuration(end);
        CHECK(c.positions.size() == 32);
        CHECK(c.velocities.size() == 32);
        CHECK(c.box(0, 1) >= 0);
        CHECK(c.box(0, 1) < c.box(0, 0));
        CHECK(c.box(0, 1) > 0);  // sheared by 0.7 strain: the offset is not 0
    }
    // ... which cannot start a protocol (a periodic orthorhombic box is needed): exit 2, nothing written.
    std::string again = shear;
    again.replace(again.find(packing.string()), packing.string().size(),
                  (work / "s" / "end_states" / "shear_frictionless_I0.01.data").string());
    write_text(work / "again.toml", again);
    const CliResult a = run_cli({"run", (work / "again.toml").string(), "--out", (work / "a").string()}, work);
    CHECK(a.status == 2);
    CHECK_THAT(a.err, Catch::Contains("prepare.from = '") && Catch::Contains("the box is tilted"));
    CHECK_FALSE(fs::exists(work / "a"));
}

TEST_CASE("edwards run: an anneal starts from an exported packing and its end states start a shear") {
    TempDir work("start_from_anneal");
    SceneParts prep;
    prep.prepare = "n = 32\nreplicas = 1\npressures_MPa = [10]\nfrictional = false\n";
    write_text(work / "prepare.toml", prep.text());
    REQUIRE(run_cli({"run", (work / "prepare.toml").string(), "--out", (work / "p").string(), "--quiet"}, work).status == 0);
    const std::string anneal_scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/anneal_seed.toml";
    const CliResult a = run_cli({"run", anneal_scene, "--out", (work / "a").string(), "--quiet", "--set", "prepare.n=32",
                                 "--set", "prepare.from=" + (work / "p" / "packings" / "frictionless_10MPa_r0.xyz").string(),
                                 "--set", "anneal.steps_scale=0.0002"},
                                work);
    INFO(a.err);
    REQUIRE(a.status == 0);
    // The anneal's packing is the file's, and every (replica, path) end state is exported.
    const edwards::Configuration prepared = edwards::read_configuration(work / "a" / "end_states" / "anneal_prepared.data");
    const edwards::Configuration original = edwards::read_configuration(work / "p" / "packings" / "frictionless_10MPa_r0.data");
    REQUIRE(prepared.positions.size() == 32);
    CHECK(prepared.box(0, 0) == Approx(original.box(0, 0)).epsilon(1e-12));
    for (const char* path : {"path1", "path2", "path3"})
        for (int r = 0; r < 2; ++r)
            CHECK(fs::exists(work / "a" / "end_states" / ("anneal_r" + std::to_string(r) + "_" + path + ".data")));

    const std::string shear = shear_from(work / "a" / "end_states" / "anneal_r0_path1.data");
    write_text(work / "shear.toml", shear);
    const CliResult s = run_cli({"run", (work / "shear.toml").string(), "--out", (work / "s").string(), "--quiet"}, work);
    INFO(s.err);
    CHECK(s.status == 0);
}
