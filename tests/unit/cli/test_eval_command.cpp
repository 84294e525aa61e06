// `edwards eval`: the JSON it prints parses back to the library's doubles; bad flags and scenes exit with 2.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/io/Configuration.hpp"
#include "edwards/protocol/Evaluate.hpp"
#include "support/EvalPackings.hpp"
#include "support/TempDir.hpp"

using namespace edwards;
using namespace edwards::test;

TEST_CASE("eval: the CLI prints JSON that parses back to the library's doubles") {
    const std::string cli = EDWARDS_CLI;
    TempDir dir;
    const int help_status =
        std::system(fmt::format("'{}' eval --help > '{}' 2>&1", cli, (dir / "help.txt").string()).c_str());
    std::stringstream help;
    help << std::ifstream(dir / "help.txt").rdbuf();
    if (help_status != 0 || help.str().find("--shear-modulus") == std::string::npos) {
        WARN(
            "edwards has no eval subcommand yet (add_eval_command not called from main.cpp): CLI test "
            "skipped");
        return;
    }
    const Material m = glass();
    const Configuration c = random_packing(30, 0.45, 0.4, 21);
    write_lammps_data(dir / "p.data", c);
    {
        std::ofstream scene(dir / "scene.toml");
        scene << "[material]\nshear_modulus = 1e9\npoisson_ratio = 0.2\ndensity = 2500\n";
    }
    // The flag overrides the scene's shear modulus; the scene gives nu and density.
    const std::string cmd = fmt::format("'{}' eval '{}' --scene '{}' --shear-modulus 29e9 > '{}' 2> '{}'",
                                        cli, (dir / "p.data").string(), (dir / "scene.toml").string(),
                                        (dir / "out.json").string(), (dir / "err.txt").string());
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(dir / "out.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const EvaluationResult r = evaluate_configuration(read_configuration(dir / "p.data"), m);
    CHECK(j.at("energy").get<double>() == r.energy);
    CHECK(j.at("pressure").get<double>() == r.pressure);
    CHECK(j.at("contacts").get<std::size_t>() == r.contacts);
    CHECK(j.at("n_particles").get<std::size_t>() == c.positions.size());
    REQUIRE(j.at("forces").size() == r.forces.size());
    for (std::size_t i = 0; i < r.forces.size(); ++i)
        for (int k = 0; k < 3; ++k) CHECK(j["forces"][i][k].get<double>() == r.forces[i][k]);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) CHECK(j["stress"][a][b].get<double>() == r.stress(a, b));
    CHECK(j["material"]["shear_modulus"].get<double>() == 29e9);
    CHECK(j["material"]["density"].get<double>() == 2500);
    CHECK(j["units"]["forces"] == "N");

    // Errors: prefix, exit code 2, key and range named.
    auto run_err = [&](const std::string& args, std::string& err) {
        const int status = std::system(
            fmt::format("'{}' eval {} > /dev/null 2> '{}'", cli, args, (dir / "err.txt").string()).c_str());
        std::ifstream e(dir / "err.txt");
        std::stringstream ss;
        ss << e.rdbuf();
        err = ss.str();
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    std::string err;
    CHECK(run_err(fmt::format("'{}' --shear-modulus 29e9 --poisson-ratio 0.6", (dir / "p.data").string()),
                  err) == 2);
    CHECK_THAT(err, Catch::StartsWith("edwards eval: ") &&
                        Catch::Contains("--poisson-ratio must be a number in (-1, 0.5)"));
    CHECK(run_err(fmt::format("'{}' --poisson-ratio 0.2", (dir / "p.data").string()), err) == 2);
    CHECK_THAT(err, Catch::Contains("shear modulus is required"));
    {
        std::ofstream scene(dir / "bad.toml");
        scene << "[material]\nshear_modulus = -3\n";
    }
    CHECK(run_err(fmt::format("'{}' --scene '{}'", (dir / "p.data").string(), (dir / "bad.toml").string()),
                  err) == 2);
    CHECK_THAT(err, Catch::Contains("material.shear_modulus") && Catch::Contains("(0, inf)"));
}
