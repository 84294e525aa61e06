// The hard case of a FIRE run that cannot converge: its budget ends the run, and the result says so
// (not converged, the number of steps it used, the residual of the state it returns) at every level:
// fire_minimize, the enumeration quench and the enumerate protocol's summary.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "HardCases.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/integrate/Fire.hpp"
#include "edwards/protocol/Run.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

/// A ForceField that counts its force passes (one per FIRE step, plus the first one).
struct CountingField {
    ForceField<FrictionlessContact, PeriodicBox> ff;
    long passes = 0;
    bool update(Particles& p, const PeriodicBox& box) { return ff.update(p, box); }
    ForceTotals compute(Particles& p, const PeriodicBox& box, double dt, bool virial = true) {
        ++passes;
        return ff.compute(p, box, dt, virial);
    }
};

}  // namespace

TEST_CASE("FIRE out of budget: not converged, the steps it took, and the residual of the state it returns") {
    // A 64-sphere packing at 10 MPa with every particle moved by 1e-2 d: far from balance, so 50 steps
    // cannot reach force_tol = 1e-9. A FIRE that hid its budget would report converged, or count one
    // step less than it took (the loop index of the last step), or the residual before its last step.
    const PreparedPacking pk = prepare_one(64, 1e7, false, 9);
    Particles p = pk.particles;
    PeriodicBox box = pk.box;
    Random rng(4);
    for (auto& x : p.x) x += 1e-2 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    FireParams fp = fire_params_for_pressure(1e7 / 29e9, k_glass.E_star, 1e-9);
    for (long budget : {1L, 2L, 50L}) {
        Particles q = p;
        fp.max_iterations = budget;
        CountingField field{ForceField<FrictionlessContact, PeriodicBox>(frictionless_model(), 0.1)};
        const FireResult r = fire_minimize(q, box, field, fp);
        // The residual of the returned positions, from a fresh force pass.
        ForceField<FrictionlessContact, PeriodicBox> check(frictionless_model(), 0.1);
        check.update(q, box);
        const ForceTotals t = check.compute(q, box, 0.0);
        const double residual_now = relative_residual(q, t);
        std::printf("[measured] FIRE budget %ld: converged %d, iterations %ld, force passes %ld, residual %.4e "
                    "(returned state %.4e)\n",
                    budget, int(r.converged), r.iterations, field.passes, r.residual, residual_now);
        CHECK_FALSE(r.converged);
        CHECK(r.iterations == budget);            // every step of the budget counted
        CHECK(field.passes == budget + 1);        // ... and no more were taken (one pass before the first)
        CHECK(r.residual == Approx(residual_now).epsilon(1e-12));  // the returned state's, to round-off
        CHECK(r.residual > fp.force_tol);
        for (const auto& v : q.v) CHECK(v.squaredNorm() == 0.0);  // velocities zeroed on exit
    }
    // With the budget it needs, the same start converges and reports fewer steps than the budget.
    fp.max_iterations = 400000;
    Particles q = p;
    CountingField field{ForceField<FrictionlessContact, PeriodicBox>(frictionless_model(), 0.1)};
    const FireResult r = fire_minimize(q, box, field, fp);
    CHECK(r.converged);
    CHECK(r.iterations < fp.max_iterations);
    CHECK(field.passes == r.iterations + 1);
    CHECK(r.residual < fp.force_tol);
}

TEST_CASE("Enumeration quench out of FIRE budget: the iterations used are the budget, and it is not converged") {
    // A random start of 8 overlapping spheres, FIRE capped at 3 iterations per stage (two stages) and
    // one Newton step: the quench cannot reach 1e-12 of the mean contact force.
    const double L = enumeration_box_length(8, 0.818, 0.7);
    Random rng(7);
    Particles p = enumeration_start(8, 0.818, L, rng);
    QuenchParams qp;
    qp.fire_max_iterations = 3;
    qp.newton_max_iterations = 1;
    const QuenchResult r = quench_to_balance(p, PeriodicBox(L), HertzNormal{k_glass.E_star}, qp);
    std::printf("[measured] quench with FIRE budget 3 per stage: fire_iterations %ld, newton %d, residual %.3e, "
                "converged %d\n",
                r.fire_iterations, r.newton_iterations, r.residual, int(r.converged));
    CHECK(r.fire_iterations == 2 * qp.fire_max_iterations);
    CHECK(r.newton_iterations <= qp.newton_max_iterations);
    CHECK_FALSE(r.converged);
    CHECK(r.residual > qp.force_tol);
    CHECK(std::isfinite(r.residual));
}

TEST_CASE("enumerate protocol with a FIRE budget too small: the summary counts the quenches not converged") {
    ScratchDir tmp("fire_budget");
    const std::filesystem::path scene = tmp.path / "enumerate.toml";
    std::ofstream(scene) << R"(
protocol = "enumerate"
seed = 3
[enumerate]
n = 6
phi = 0.70
quenches = 20
bootstrap = 0
fire_max_iterations = 3
newton_max_iterations = 1
threads = 1
)";
    RunOptions opt;
    opt.out_dir = tmp.path / "out";
    opt.quiet = true;
    const nlohmann::json s = run_scene(scene, opt);
    const nlohmann::json& r = s.at("results");
    INFO(r.dump(1).substr(0, 3000));
    const long not_converged = r.at("outcomes").at("not_converged").get<long>();
    const long quenches = r.at("quenches").get<long>();
    std::printf("[measured] enumerate with FIRE budget 3: %ld of %ld quenches not converged\n", not_converged,
                quenches);
    CHECK(quenches == 20);
    // Three FIRE steps and one Newton step from overlapping random starts reach 1e-12 of the mean
    // contact force in none (or almost none) of them; a summary that hid the budget would count them
    // among the states.
    CHECK(not_converged >= 18);
    // The cost is reported, not hidden: the mean FIRE iterations per quench is the budget, 2 x 3.
    bool found = false;
    const nlohmann::json flat = r.flatten();
    for (const auto& [k, v] : flat.items())
        if (k.find("mean_fire_iterations") != std::string::npos) {
            found = true;
            CHECK(v.get<double>() == Approx(6.0).epsilon(1e-12));
        }
    CHECK(found);
}
