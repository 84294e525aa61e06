// `edwards run protocols/enumerate_quick.toml`: summary keys, and every state of states.xyz checked by `edwards eval`.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Configuration.hpp"
#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;
using namespace edwards;

namespace {
int run(const std::string& args, const fs::path& log) {
    const std::string cmd = std::string(EDWARDS_CLI) + " " + args + " > " + log.string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
/// key=value from an extended-XYZ comment line.
double comment_value(const std::string& line, const std::string& key) {
    const auto p = line.find(" " + key + "=");
    REQUIRE(p != std::string::npos);
    return std::stod(line.substr(p + key.size() + 2));
}
}  // namespace

TEST_CASE("enumerate_quick.toml: summary keys; each state of states.xyz has its E, max|F| at tolerance, and is rigid") {
    test::ScratchDir dir("enumerate_quick");
    const fs::path out = dir.path / "run";
    REQUIRE(run(fmt::format("run {}/protocols/enumerate_quick.toml --out {} --quiet", EDWARDS_SOURCE_DIR, out.string()),
                dir.path / "run.log") == 0);
    std::ifstream in(out / "summary.json");
    const nlohmann::json s = nlohmann::json::parse(in);
    const nlohmann::json& r = s.at("results");
    for (const char* key : {"n_states", "quenches", "coverage", "chao1", "chao1_ci", "canonical", "states",
                            "discovery_curve", "entropy", "convergence"})
        CHECK(r.contains(key));
    CHECK(r.at("quenches") == 400);
    const auto n_states = r.at("n_states").get<std::size_t>();
    CHECK(n_states >= 5);
    CHECK(r.at("states").size() == n_states);
    CHECK(r.at("chao1").get<double>() >= double(n_states));
    for (const auto& p : r.at("canonical"))
        for (const char* key : {"X", "E_flat", "E_basin", "E_detH"}) CHECK(p.at(key).is_number());
    CHECK(fs::exists(out / "run.h5"));

    // Split states.xyz into frames; evaluate each with `edwards eval` (SI, an independent force sum).
    std::ifstream xyz(out / "states.xyz");
    std::string line;
    std::size_t frames = 0;
    while (std::getline(xyz, line)) {
        const std::size_t n = std::stoul(line);
        std::string comment;
        std::getline(xyz, comment);
        std::ostringstream frame;
        frame << n << "\n" << comment << "\n";
        for (std::size_t i = 0; i < n; ++i) {
            std::getline(xyz, line);
            frame << line << "\n";
        }
        const fs::path f = dir.path / fmt::format("state{}.xyz", frames);
        std::ofstream(f) << frame.str();
        const fs::path json = dir.path / fmt::format("state{}.json", frames);
        REQUIRE(run(fmt::format("eval {} --shear-modulus 29e9 --poisson-ratio 0.2", f.string()), json) == 0);
        std::ifstream ej(json);
        const nlohmann::json e = nlohmann::json::parse(ej);
        INFO("state " << frames);
        // E agrees to 1e-12 relative (both sum the same ~20 contact energies; SI scaling adds one rounding).
        CHECK(e.at("energy").get<double>() == Approx(comment_value(comment, "E")).epsilon(1e-12));
        // max |F| at the tolerance: <= 1e-12 of the mean contact force, plus the round-off of eval's
        // uncompensated sums and of the positions' conversion to SI (~1e-14 of the force here).
        double fmax = 0;
        for (const auto& F : e.at("forces"))
            fmax = std::max(fmax, std::hypot(F[0].get<double>(), F[1].get<double>(), F[2].get<double>()));
        CHECK(fmax <= 1.1e-12 * comment_value(comment, "mean_contact_force"));
        // Rigid: analyse the configuration read back (reduced units: lengths / d_L).
        const Configuration c = read_extxyz(f);
        const double d = 2e-4;  // d_L = 2 R_L of the scene
        Particles p;
        for (std::size_t i = 0; i < c.positions.size(); ++i) p.add(c.positions[i] / d, c.radii[i] / d, 1.0, c.types[i] - 1);
        const StateAnalysis a = analyse_state(p, PeriodicBox(c.box(0, 0) / d), HertzNormal{1.0 / (1.0 - 0.2)}, 1e-9);
        CHECK(a.kind == StateKind::rigid);
        CHECK(a.E * 29e9 * d * d * d == Approx(comment_value(comment, "E")).epsilon(1e-12));
        ++frames;
    }
    CHECK(frames == n_states);
}

TEST_CASE("enumerate refuses bad keys, naming the key and the range") {
    test::ScratchDir dir("enumerate_bad");
    struct Case {
        const char* set;
        const char* key;
        const char* range;
    };
    for (const Case& c : {Case{"enumerate.quenches=0", "key 'enumerate.quenches'", "must be in [1, 1000000000], got 0"},
                          Case{"enumerate.phi=1.2", "key 'enumerate.phi'", "must be in (0, 1), got 1.2"},
                          Case{"enumerate.phi=0", "key 'enumerate.phi'", "must be in (0, 1), got 0"},
                          Case{"enumerate.n=300", "key 'enumerate.n'", "must be in [2, 256] (the dense-Hessian limit"}}) {
        INFO(c.set);
        const fs::path log = dir.path / "log.txt";
        CHECK(run(fmt::format("run {}/protocols/enumerate_quick.toml --out {} --quiet --set {}", EDWARDS_SOURCE_DIR,
                              (dir.path / "out").string(), c.set),
                  log) == 2);
        const std::string text = test::slurp(log);
        CHECK(text.find(c.key) != std::string::npos);
        CHECK(text.find(c.range) != std::string::npos);
        CHECK(!fs::exists(dir.path / "out" / "summary.json"));
    }
}

TEST_CASE("entropy_quick.toml, shrunk: per N the binned Sigma adds up to the count's weighted states") {
    edwards::test::ScratchDir tmp("entropy_cli");
    const std::filesystem::path out = tmp.path / "out";
    const std::string cmd = std::string(EDWARDS_CLI) + " run " + EDWARDS_SOURCE_DIR +
                            "/protocols/entropy_quick.toml --out " + out.string() +
                            " --quiet --set entropy.n=[6,8] --set entropy.quenches=3000 --set entropy.bootstrap=20 > " +
                            (out.string() + ".log") + " 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    REQUIRE(in.good());
    const nlohmann::json r = nlohmann::json::parse(in).at("results");
    REQUIRE(r.at("counts").size() == 2);
    for (const auto& c : r.at("counts")) {
        double sigma = 0;
        std::size_t states = 0;
        for (double x : c.at("binned").at("Sigma").get<std::vector<double>>()) sigma += x;
        for (std::size_t k : c.at("binned").at("states").get<std::vector<std::size_t>>()) states += k;
        CHECK(sigma == Approx(c.at("weighted_states").get<double>()).epsilon(1e-12));
        CHECK(states == c.at("n_states").get<std::size_t>());
    }
    CHECK_FALSE(r.contains("sampler"));
}

TEST_CASE("enumerate.target_coverage: a count its budget stops is the plain count of its quenches, with the target's "
          "outcome and cost") {
    test::ScratchDir dir("enumerate_target");
    const fs::path target = dir.path / "target", plain = dir.path / "plain";
    // Coverage 1 - 1e-9 is out of reach of a few hundred quenches: blocks of 100 up to the budget, 600.
    REQUIRE(run(fmt::format("run {}/protocols/enumerate_quick.toml --out {} --quiet --set enumerate.target_coverage=0.999999999 "
                            "--set enumerate.max_quenches=600",
                            EDWARDS_SOURCE_DIR, target.string()),
                dir.path / "target.log") == 0);
    REQUIRE(run(fmt::format("run {}/protocols/enumerate_quick.toml --out {} --quiet --set enumerate.quenches=600",
                            EDWARDS_SOURCE_DIR, plain.string()),
                dir.path / "plain.log") == 0);
    auto results = [](const fs::path& d) {
        std::ifstream in(d / "summary.json");
        return nlohmann::json::parse(in).at("results");
    };
    nlohmann::json t = results(target), p = results(plain);
    const nlohmann::json g = t.at("target");
    CHECK(g.at("target_met") == false);
    CHECK(g.at("stopped_by") == "max_quenches");
    CHECK(g.at("blocks") == 2);
    CHECK(g.at("quenches") == 600);
    CHECK(g.at("coverage") == t.at("coverage"));
    CHECK(t.at("target_met") == false);
    CHECK(t.at("cost") == g.at("cost"));
    // steps: every quench's FIRE and Newton iterations (at least one each); atom_steps: x N
    CHECK(g.at("cost").at("steps").get<long>() >= 2 * 600);
    CHECK(g.at("cost").at("atom_steps").get<long>() == t.at("n").get<long>() * g.at("cost").at("steps").get<long>());
    CHECK(t.at("table").get<std::string>().find("target coverage") != std::string::npos);
    for (auto* r : {&t, &p})
        for (const char* k : {"target", "target_met", "cost", "table", "quench_seconds", "quenches_per_second"}) r->erase(k);
    CHECK(t == p);
}
