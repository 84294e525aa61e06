// shear.target_rel_error through the CLI: a small shear that meets a loose target, one its strain budget
// stops, the cost against the steps the run wrote, and the table's line.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "RunCli.hpp"
#include "unit/io/H5Reader.hpp"

using namespace edwards::test;

namespace {

/// shear_200.toml shrunk to 64 grains, 2 replicas at one volume (common_phi: replicas at the volumes their
/// pre-shears reached differ by more than a longer run can average away, and the error, which includes
/// that spread, then stops falling with strain) and a strain-2 first measurement (about 2 s). The
/// tracer force is 4 times the scene's (F = 0.2 P d^2): at N = 64 and F = 0.05 T_eff's relative error
/// is above 100% at strain 20, at 0.2 it is about 10% at strain 2 (measured), which is what a fast test
/// of the stopping rule needs; whether F = 0.2 is still linear response is not this test's question.
std::vector<std::string> small_shear(const fs::path& out, const std::vector<std::string>& sets) {
    std::vector<std::string> args{"run",   std::string(EDWARDS_SOURCE_DIR) + "/protocols/shear_200.toml",
                                  "--out", out.string(),
                                  "--quiet"};
    for (const char* s : {"shear.n=64", "shear.replicas=2", "shear.preshear_strain=0.2",
                          "shear.equilibration_strain=0.2", "shear.common_phi=true", "shear.measure_strain=2", "shear.samples=200",
                          "shear.tracers.large.force_over_Pd2=0.2", "shear.tracers.small.force_over_Pd2=0.2"})
        args.insert(args.end(), {"--set", s});
    for (const auto& s : sets) args.insert(args.end(), {"--set", s});
    return args;
}

nlohmann::json results(const fs::path& dir) { return nlohmann::json::parse(read_text(dir / "summary.json")).at("results"); }

/// The results without their clock entries (seconds, the table that ends with them).
nlohmann::json without_clocks(const nlohmann::json& results) {
    nlohmann::json flat = results.flatten();
    for (auto it = flat.begin(); it != flat.end();)
        it = it.key().find("seconds") != std::string::npos || it.key() == "/table" ? flat.erase(it) : std::next(it);
    return flat;
}

/// The step of the first replica's last sample, counted from the start of its measurement (run.h5).
long last_sample_step(const fs::path& dir) {
    const H5Reader h5(dir / "run.h5");
    return static_cast<long>(h5.int64s("observables/shear_frictionless_I0.01_energy/step").back());
}

}  // namespace

TEST_CASE("edwards run: shear.target_rel_error extends the measurement until T_eff's error meets it, or the "
          "budget stops it, and reports the cost") {
    TempDir work("shear_target");
    // The budget is the first measurement (which can fall short of measure_strain by a fraction of a
    // sample spacing: steps per sample are rounded down, and the budget may then take a few samples).
    const fs::path base = work / "base";
    const CliResult b = run_cli(small_shear(base, {"shear.target_rel_error=0.01", "shear.max_measure_strain=2"}), work);
    INFO(b.err);
    REQUIRE(b.status == 0);
    const nlohmann::json rb = results(base);
    CHECK(rb.at("target_met") == false);  // 1% on T_eff from strain 2 at N = 64: out of reach
    CHECK(rb.at("target").at("stopped_by") == "max_measure_strain");
    CHECK(rb.at("target").at("measure_strain").get<double>() <= 2.0 * (1 + 1e-9));
    CHECK(rb.at("target").at("T_eff").at("target_met") == false);
    CHECK(rb.at("target").at("T_eff").at("rel_error").get<double>() > 0.01);
    CHECK_THAT(b.out, Catch::Contains("target NOT met") && Catch::Contains("stopped by max_measure_strain"));
    const long replicas = rb.at("replicas").get<long>();
    REQUIRE(replicas == 2);
    // Every replica runs the same steps (the stages' lengths depend on the scene only).
    const long steps_before = rb.at("cost").at("steps").get<long>() / replicas - last_sample_step(base);
    CHECK(rb.at("cost").at("steps").get<long>() == replicas * (steps_before + last_sample_step(base)));
    CHECK(rb.at("cost").at("atom_steps").get<long>() == 64 * rb.at("cost").at("steps").get<long>());
    CHECK(rb.at("cost").at("wall_seconds").get<double>() > 0);

    SECTION("a loose target is met: the error it reports is at most the target, the steps are those run") {
        const fs::path out = work / "met";
        // The target sits below strain 2's error (checked) so that at least one block runs.
        const double target = 0.8 * rb.at("target").at("T_eff").at("rel_error").get<double>();
        REQUIRE(target < 1);
        const CliResult r = run_cli(small_shear(out, {"shear.target_rel_error=" + std::to_string(target),
                                                      "shear.max_measure_strain=20"}),
                                    work);
        INFO(r.err);
        REQUIRE(r.status == 0);
        const nlohmann::json res = results(out);
        CHECK(res.at("target_met") == true);
        CHECK(res.at("target").at("stopped_by") == "target");
        CHECK(res.at("target").at("blocks").get<int>() >= 1);
        const double achieved = res.at("target").at("T_eff").at("rel_error").get<double>();
        CHECK(achieved <= target);
        // The achieved error is the reported T_eff_err / |T_eff| (relative 1e-12: one division).
        CHECK(achieved == Approx(res.at("T_eff_err").get<double>() / std::abs(res.at("T_eff").get<double>())).epsilon(1e-12));
        // cost.steps: the same stages before the measurement as the run without extension, and
        // the measurement's steps to the last sample that run.h5 holds, for each replica.
        const long last = last_sample_step(out);
        CHECK(last > last_sample_step(base));
        CHECK(res.at("cost").at("steps").get<long>() == replicas * (steps_before + last));
        CHECK(res.at("cost").at("atom_steps").get<long>() == 64 * res.at("cost").at("steps").get<long>());
        CHECK(res.at("target").at("measure_strain").get<double>() == Approx(res.at("strain").get<double>()));
        CHECK(res.at("target").at("measure_strain").get<double>() > 2.0);
        // The fit's largest lag stays the first measurement's (one estimator definition as the run grows).
        const long pinned = res.at("target").at("fit_max_lag_samples").get<long>();
        CHECK(pinned == rb.at("estimate").at("fit_window").at("lag_last").get<long>());
        CHECK(res.at("estimate").at("fit_window").at("lag_last").get<long>() == pinned);
        CHECK_THAT(r.out, Catch::Contains("target met") && Catch::Contains("T_eff rel. error"));
        // The run to a target is deterministic, on any thread count, so a rerun ends with the same
        // summary (clocks aside); an interrupted one resumes to it (test_shear_resume.cpp).
        const fs::path again = work / "again";
        const CliResult r2 = run_cli(small_shear(again, {"shear.target_rel_error=" + std::to_string(target),
                                                         "shear.max_measure_strain=20", "shear.threads=1"}),
                                     work);
        REQUIRE(r2.status == 0);
        CHECK(without_clocks(results(again)) == without_clocks(res));
    }
    SECTION("a budget-limited run extends to its budget and says target_met = false") {
        const fs::path out = work / "budget";
        const CliResult r =
            run_cli(small_shear(out, {"shear.target_rel_error=0.01", "shear.max_measure_strain=3"}), work);
        INFO(r.err);
        REQUIRE(r.status == 0);
        const nlohmann::json res = results(out);
        CHECK(res.at("target_met") == false);
        CHECK(res.at("target").at("stopped_by") == "max_measure_strain");
        CHECK(res.at("target").at("blocks").get<int>() >= 1);
        // The budget, to one sample's strain (2 / 200 = 0.01 per sample).
        CHECK(res.at("target").at("measure_strain").get<double>() == Approx(3.0).margin(0.011));
        CHECK(res.at("cost").at("steps").get<long>() == replicas * (steps_before + last_sample_step(out)));
    }
}
