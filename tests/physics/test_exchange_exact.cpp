// The exchange sampler against an exact count (protocols/exchange_quick.toml): raw <E> against the count
// weighted by e^{-E/T*} / |det' H|, the |det' H|-corrected <E> against the flat count.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;
using namespace edwards;

TEST_CASE("exchange_quick.toml: raw and corrected <E>(T*) agree with the count, and the two measures differ") {
    test::ScratchDir dir("exchange_quick");
    const fs::path out = dir.path / "run";
    const std::string cmd = fmt::format("{} run {}/protocols/exchange_quick.toml --out {} --quiet > {} 2>&1", EDWARDS_CLI,
                                        EDWARDS_SOURCE_DIR, out.string(), (dir.path / "log").string());
    REQUIRE(std::system(cmd.c_str()) == 0);
    std::ifstream in(out / "summary.json");
    const nlohmann::json r = nlohmann::json::parse(in).at("results");
    INFO(r.at("table").get<std::string>());
    // Every replica crossed the ladder at least once (else the run gives no equilibrium number).
    REQUIRE(r.at("diagnostics").at("min_round_trips").get<long>() >= 1);
    REQUIRE(r.at("exact_test").size() == 2);
    for (const auto& e : r.at("exact_test")) {
        // 3 sigma here (the sampler's own sigma, over its replicas): with 4 compared numbers a correct
        // sampler fails a 2 sigma test 17% of the time, a 3 sigma one 1%; exchange_exact.toml reports the
        // issue's 2 sigma criterion on its longer run.
        const double raw = e.at("E_raw"), raw_err = e.at("E_raw_err"), raw_exact = e.at("E_raw_exact");
        const double flat = e.at("E_flat"), flat_err = e.at("E_flat_err"), flat_exact = e.at("E_flat_exact");
        CHECK(std::abs(raw - raw_exact) <= 3 * raw_err);
        CHECK(std::abs(flat - flat_exact) <= 3 * flat_err);
        // The errors are small enough for the test to discriminate between the two measures.
        CHECK(std::abs(raw_exact - flat_exact) > 3 * std::max(raw_err, flat_err));
        CHECK(e.at("unknown_state_samples").get<long>() == 0);  // every rigid state visited is in the count
        CHECK(e.at("chi2_p").get<double>() > 0.01);
    }
    // The MBAR curve between the columns (9 points) follows the exact curves too.
    REQUIRE(r.at("curve").size() == 9);
    for (const auto& p : r.at("curve")) {
        CHECK(std::abs(p.at("E_raw").get<double>() - p.at("E_raw_exact").get<double>()) <=
              3 * p.at("E_raw_err").get<double>());
        CHECK(std::abs(p.at("E_flat").get<double>() - p.at("E_flat_exact").get<double>()) <=
              3 * p.at("E_flat_err").get<double>());
    }
    // E_jammed at the bottom rung equipartitions over the 3N - 3 = 15 modes (7.5); 5% covers its error.
    // The flat weight 48/|Aut| of each visited state, recovered from the sampler by MBAR and the |det' H|
    // correction (ln g normalised over the visited states), against the count.
    std::size_t weighed = 0;
    for (const auto& st : r.at("states")) {
        if (st.at("ln_flat_weight").is_null() || st.at("ln_flat_weight_exact").is_null()) continue;
        ++weighed;
        CHECK(std::abs(st.at("ln_flat_weight").get<double>() - st.at("ln_flat_weight_exact").get<double>()) <=
              3 * st.at("ln_flat_weight_err").get<double>());
    }
    CHECK(weighed >= 4);
    // phi = 0.80 was chosen so that no state has rattlers (their cage volume would enter the T_aux -> 0
    // weight instead of a Gaussian) and no overlap-free region exists: neither may be visited.
    for (const auto& c : r.at("columns")) {
        CHECK(c.at("E_jammed_over_T_aux_bottom").get<double>() == Approx(7.5).epsilon(0.05));
        CHECK(c.at("rigid_with_rattlers").get<long>() == 0);
        CHECK(c.at("unjammed").get<long>() == 0);
    }
    CHECK(fs::exists(out / "states.xyz"));
    CHECK(fs::exists(out / "run.h5"));
}
