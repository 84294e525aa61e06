// exchange.target_rel_error_X_E through the CLI: a run its budget stops is, but for its target entries,
// bitwise the plain run of the rounds it reached, and reports its blocks and cost.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "RunCli.hpp"
#include "support/ResultsWithoutClocks.hpp"

using namespace edwards::test;

namespace {

/// exchange_quick.toml without its count, `rounds` production rounds, X_E asked at one energy.
std::vector<std::string> short_exchange(const fs::path& out, const std::vector<std::string>& sets) {
    std::vector<std::string> args{"run", std::string(EDWARDS_SOURCE_DIR) + "/protocols/exchange_quick.toml", "--out",
                                  out.string(), "--quiet"};
    for (const char* s : {"exchange.reference_quenches=0", "exchange.E_target=[0.01889]", "exchange.threads=2"})
        args.insert(args.end(), {"--set", s});
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return args;
}

nlohmann::json summary(const fs::path& dir) { return nlohmann::json::parse(read_text(dir / "summary.json")); }

/// The results without clocks and without what only a target adds (results.target, and target_met,
/// rel_error, target_rel_error and cost beside each flat X_E).
nlohmann::json without_target(const nlohmann::json& s) {
    nlohmann::json r = results_without_clocks(s);
    r.erase("target");
    for (auto& e : r.at("compactivity"))
        for (const char* k : {"target_met", "rel_error", "target_rel_error", "cost"}) e.erase(k);
    return r;
}

}  // namespace

TEST_CASE("edwards run exchange: a target its budget stops extends the run in blocks, bitwise the longer run, "
          "and reports why it stopped and what it cost") {
    TempDir work("exchange_target");
    // 1% on X_E is out of reach of a few thousand rounds without a round trip (its error is not even
    // defined there): the run extends by a full block of `rounds` until the budget, 2 x rounds.
    const fs::path target = work / "target", plain = work / "plain";
    const CliResult t = run_cli(
        short_exchange(target, {"exchange.rounds=2000", "exchange.target_rel_error_X_E=0.01", "exchange.max_rounds=4000"}),
        work);
    INFO(t.out << t.err);
    REQUIRE(t.status == 0);
    const CliResult p = run_cli(short_exchange(plain, {"exchange.rounds=4000"}), work);
    REQUIRE(p.status == 0);
    const nlohmann::json st = summary(target), sp = summary(plain);
    const nlohmann::json& g = st.at("results").at("target");
    CHECK(g.at("target_met") == false);
    CHECK(g.at("stopped_by") == "max_rounds");
    CHECK(g.at("blocks") == 1);
    CHECK(g.at("production_rounds") == 4000);
    CHECK(g.at("max_rounds") == 4000);
    CHECK(g.at("target_rel_error_X_E") == 0.01);
    // Cost: (1000 equilibration + 4000) rounds x 10 steps x 56 replicas, x 6 spheres; seconds measured.
    CHECK(g.at("cost").at("steps") == 5000L * 10 * 56);
    CHECK(g.at("cost").at("atom_steps") == 6L * 5000 * 10 * 56);
    CHECK(g.at("cost").at("wall_seconds").get<double>() > 0);
    CHECK(st.at("results").at("rounds") == sp.at("results").at("rounds"));
    const nlohmann::json& flat = st.at("results").at("compactivity").at(0);
    REQUIRE(flat.at("measure") == "flat");
    CHECK(flat.at("target_met") == false);
    CHECK(flat.at("cost") == g.at("cost"));
    CHECK(st.at("results").at("table").get<std::string>().find("target NOT met") != std::string::npos);
    // Everything else is the plain 4000-round run's, to the bit.
    CHECK(without_target(st) == without_target(sp));
    CHECK_FALSE(sp.at("results").contains("target"));
}
