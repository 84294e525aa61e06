// The D / chi / T_eff estimator on synthetic drift-diffusion with known D and chi F: coverage, F = 0, window,
// kurtosis.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "SyntheticTracers.hpp"
#include "edwards/analysis/ReplicaError.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/core/Error.hpp"

using edwards::estimate_response;
using edwards::ResponseEstimate;
using edwards::ResponseOptions;
using edwards::test::drift_diffusion;
using edwards::test::WalkParams;

namespace {
bool covers(const edwards::BootstrapValue& e, double truth, double k) {
    return std::abs(e.value - truth) <= k * e.error;
}
}  // namespace

// Coverage over 40 seeds, 20 tracers of 2000 samples (D = 0.5, chi F = 0.05 per sample, F = 2):
// the estimator must contain the truth within its 95% interval, +- t_{19,0.975} = 2.09 errors
// (errors from 20 units follow Student's t), in about 95% of seeds. Requiring >= 34 of 40 (85%):
// with p = 0.95, fewer happen with probability 0.3% (binomial); with p = 0.92 still only 4%. The upper bound 100%
// cannot show inflated errors (all 40 covered has probability 13% at p = 0.95), so the 1-sigma
// coverage is also required in [50%, 85%]: for the nominal 68% the binomial tails outside are 0.6%
// and 0.4%, while errors inflated by 1.5x would cover 87%.
// Measured with these seeds: 95% intervals cover D 39, chi 36, T_eff 37, T_eff_parametric 37 of 40;
// 1 sigma 25, 27, 23, 23. On 400 other seeds (5000-5399): 95% intervals 94.3%, 96.0%, 94.8%,
// 94.8%; plain 1.96 sigma 94.0%, 95.5%, 94.0%, 94.0%; 1 sigma 67.8%, 71.0%, 67.3%, 67.3%.
TEST_CASE("estimate_response recovers D, chi and T_eff within its errors in ~95% of seeds") {
    WalkParams p;
    const double F = 2.0, chi = p.v / F, T = p.D / chi;
    const int seeds = 40;
    int c95[4] = {0, 0, 0, 0}, c68[4] = {0, 0, 0, 0};
    double max_param_diff = 0;
    for (int s = 0; s < seeds; ++s) {
        const ResponseEstimate r = estimate_response(drift_diffusion(p, 1000 + s), F);
        const double k = edwards::t_quantile_95(r.n_units);
        const edwards::BootstrapValue* e[4] = {&r.D, &r.chi, &r.T_eff, &r.T_eff_parametric};
        const double truth[4] = {p.D, chi, T, T};
        for (int q = 0; q < 4; ++q) {
            c95[q] += covers(*e[q], truth[q], k);
            c68[q] += covers(*e[q], truth[q], 1.0);
        }
        // The Einstein relation two ways: the parametric slope and D/chi agree far inside the errors.
        max_param_diff =
            std::max(max_param_diff, std::abs(r.T_eff_parametric.value - r.T_eff.value) / r.T_eff.error);
        CHECK(r.window.linear);
    }
    const char* names[4] = {"D", "chi", "T_eff", "T_eff_parametric"};
    for (int q = 0; q < 4; ++q) {
        INFO(names[q] << ": 95% coverage " << c95[q] << "/40, 1-sigma " << c68[q] << "/40");
        CHECK(c95[q] >= 34);
        CHECK(c68[q] >= 20);
        CHECK(c68[q] <= 34);
    }
    INFO("largest |T_eff_parametric - T_eff| / T_eff_err: " << max_param_diff);
    CHECK(max_param_diff < 0.2);
}

TEST_CASE("an unforced set gives D only, and a set without drift gives chi consistent with 0") {
    WalkParams p;
    p.v = 0;
    const auto set = drift_diffusion(p, 4242);
    const ResponseEstimate r0 = estimate_response(set, 0.0);
    CHECK(covers(r0.D, p.D, 2.09));
    CHECK(std::isnan(r0.chi.value));
    CHECK(std::isnan(r0.T_eff.value));
    CHECK(std::isnan(r0.T_eff_parametric.value));
    CHECK(std::isfinite(r0.drift_velocity.error));
    CHECK(covers(r0.drift_velocity, 0.0, 2.09));
    CHECK(r0.window.start_mean_lag == 0);
    const auto j = edwards::to_json(r0);
    CHECK(j["chi"].is_number());  // NaN here; write_summary turns it into null
    CHECK(std::isnan(j["chi"].get<double>()));

    const ResponseEstimate r1 = estimate_response(set, 1.5);
    CHECK(covers(r1.chi, 0.0, 2.09));
    CHECK(r1.chi.error > 0);
    CHECK(r1.D.value == Approx(r0.D.value).epsilon(0.05));  // the window may differ by the <dz> onset
}

TEST_CASE("the fit window starts after a cage transient, and D is the long-time slope") {
    // Walk plus a cage: <dz^2>_c = 2 D t + 2 s^2 (1 - exp(-t / tau)); at short times the slope is
    // 2 D (1 + s^2 / (D tau)) = 3.5 x 2 D, it relaxes within a few tau = 20 samples.
    WalkParams p;
    p.n_samples = 8000;
    p.cage_variance = 25.0;
    p.cage_time = 20.0;
    const ResponseEstimate r = estimate_response(drift_diffusion(p, 99), 2.0);
    INFO("window " << r.window.first_lag << " .. " << r.window.last_lag << ", D " << r.D.value << " +- "
                   << r.D.error);
    CHECK(r.window.automatic);
    CHECK(r.window.linear);
    CHECK(r.window.first_lag >= 20);
    CHECK(r.window.last_lag == 800);
    CHECK(covers(r.D, p.D, 2.09));
    CHECK(covers(r.chi, p.v / 2.0, 2.09));
    // The fit over the whole range instead would be far off: the cage doubles the apparent D at lag 10.
    ResponseOptions o;
    o.fit_window = {1, 10};
    const ResponseEstimate early = estimate_response(drift_diffusion(p, 99), 2.0, o);
    CHECK_FALSE(early.window.automatic);
    CHECK(early.D.value > 2 * p.D);
}

TEST_CASE("unequal lengths, missing samples and position noise still give D and chi") {
    WalkParams p;
    p.length_spread = 0.5;
    p.position_noise = 1.0;  // adds 2 to <dz^2>_c at every lag, absorbed by the intercept
    auto set = drift_diffusion(p, 5);
    for (std::size_t i = 0; i < set.size(); ++i)
        for (std::size_t k = 7 * i; k < set.z[i].size(); k += 97) set.z[i][k] = NAN;
    set.begin.assign(set.size(), 3);
    set.end.resize(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) set.end[i] = set.z[i].size() - 2;
    const ResponseEstimate r = estimate_response(set, 2.0);
    CHECK(covers(r.D, p.D, 2.09));
    CHECK(covers(r.chi, p.v / 2.0, 2.09));
    CHECK(r.msd_intercept == Approx(2.0).margin(4 * r.D.error * r.window.t_last));
    CHECK(r.curves.n_tracers.back() <= set.size());
}

TEST_CASE("the displacement distribution: Gaussian kurtosis 0, Laplace kurtosis 3") {
    WalkParams p;
    p.v = 0;
    ResponseOptions o;
    o.distribution_lags = {1, 10, 100};
    const ResponseEstimate g = estimate_response(drift_diffusion(p, 17), 1.0, o);
    REQUIRE(g.distributions.size() == 3);
    for (const auto& d : g.distributions) {
        INFO("lag " << d.lag << ": kurtosis " << d.excess_kurtosis << " +- " << d.excess_kurtosis_err);
        CHECK(std::abs(d.excess_kurtosis) < 3 * d.excess_kurtosis_err);
        CHECK(std::abs(d.skewness) < 3 * d.skewness_err);
        CHECK(d.variance == Approx(2 * p.D * d.t).epsilon(0.25));
        double integral = 0;
        for (std::size_t k = 0; k < d.density.size(); ++k)
            integral += d.density[k] * (d.bin_edges[k + 1] - d.bin_edges[k]);
        CHECK(integral == Approx(1.0 - static_cast<double>(d.n_outside) / d.n_displacements).margin(1e-9));
        CHECK(d.density[d.density.size() / 2] == Approx(d.gaussian[d.density.size() / 2]).epsilon(0.1));
    }
    // Laplace steps (excess kurtosis 3 per step, 3/t after t steps): lag 1 shows it clearly.
    edwards::Random rng(3);
    edwards::TrajectorySet lap;
    for (int i = 0; i < 20; ++i) {
        std::vector<double> z(2000);
        double x = 0;
        for (auto& zi : z) {
            zi = x;
            const double u = rng.uniform() - 0.5;
            x += (u < 0 ? 1 : -1) * std::log(1 - 2 * std::abs(u));
        }
        lap.z.push_back(z);
    }
    const ResponseEstimate l = estimate_response(lap, 0.0, o);
    CHECK(l.distributions[0].excess_kurtosis ==
          Approx(3.0).margin(4 * l.distributions[0].excess_kurtosis_err));
    CHECK(l.distributions[0].excess_kurtosis > 5 * l.distributions[0].excess_kurtosis_err);
    CHECK(l.distributions[1].excess_kurtosis ==
          Approx(0.3).margin(4 * l.distributions[1].excess_kurtosis_err));
}

TEST_CASE("linear response: chi independent of F, and a nonlinear chi(F) is caught") {
    WalkParams p;
    std::vector<ResponseEstimate> lin, nonlin;
    const double chi = 0.025;
    for (int k = 0; k < 3; ++k) {
        const double F = 1.0 + k;
        p.v = chi * F;
        lin.push_back(estimate_response(drift_diffusion(p, 300 + k), F));
        p.v = chi * F * (1 + 0.8 * k);  // chi grows with F
        nonlin.push_back(estimate_response(drift_diffusion(p, 400 + k), F));
    }
    lin.push_back(estimate_response(drift_diffusion(p, 310), 0.0));  // an unforced set: D only
    const auto c = edwards::check_linear_response(lin);
    CHECK(c.F.size() == 3);
    CHECK(c.linear);
    CHECK(c.chi_constant.mean == Approx(chi).margin(3 * c.chi_constant.error));
    CHECK(c.D_constant.dof == 3);
    CHECK(c.D_constant.p_value > 0.01);
    const auto n = edwards::check_linear_response(nonlin);
    CHECK_FALSE(n.linear);
    CHECK(n.chi_slope > 2 * n.chi_slope_err);
    const auto j = edwards::to_json(c);
    CHECK(j["units"]["chi"] == "s/kg");
}

TEST_CASE("bootstrap units: groups of tracers and time blocks") {
    WalkParams p;
    auto set = drift_diffusion(p, 8);
    ResponseOptions o;
    o.fit_window = {2, 200};  // the automatic window depends on the errors, hence on the units
    const ResponseEstimate per_tracer = estimate_response(set, 2.0, o);
    o.time_blocks = 4;
    const ResponseEstimate blocks = estimate_response(set, 2.0, o);
    CHECK(blocks.n_units == 80);
    CHECK(blocks.D.value == Approx(per_tracer.D.value).epsilon(1e-12));  // same estimate, other errors
    CHECK(blocks.D.error == Approx(per_tracer.D.error).epsilon(0.5));
    set.unit.resize(set.size());
    for (std::size_t i = 0; i < set.size(); ++i) set.unit[i] = i / 2;  // pairs resampled together
    o.time_blocks = 1;
    const ResponseEstimate pairs = estimate_response(set, 2.0, o);
    CHECK(pairs.n_units == 10);
    CHECK(pairs.chi.value == Approx(per_tracer.chi.value).epsilon(1e-12));
    set.unit[0] = 42;
    CHECK_THROWS_WITH(estimate_response(set, 2.0), Catch::Contains("unused"));
}

TEST_CASE("estimate_response refuses what it cannot estimate") {
    WalkParams p;
    p.n_tracers = 1;
    CHECK_THROWS_WITH(estimate_response(drift_diffusion(p, 1), 1.0), Catch::Contains("at least 2 tracers"));
    p.n_tracers = 3;
    p.n_samples = 50;  // a tenth is 5 lags
    CHECK_THROWS_WITH(estimate_response(drift_diffusion(p, 1), 1.0), Catch::Contains("too short"));
    p.n_samples = 500;
    auto set = drift_diffusion(p, 1);
    CHECK_THROWS_AS(estimate_response(set, NAN), edwards::InputError);
    set.z[1][3] = INFINITY;
    CHECK_THROWS_WITH(estimate_response(set, 1.0), Catch::Contains("tracer 1 sample 3 is infinite"));
    set.z[1][3] = 0;
    set.dt = -1;
    CHECK_THROWS_WITH(estimate_response(set, 1.0), Catch::Contains("dt must be"));
    set.dt = 1;
    ResponseOptions o;
    o.fit_window = {5, 6};
    CHECK_THROWS_WITH(estimate_response(set, 1.0, o), Catch::Contains("fewer than 3 lags"));
}

TEST_CASE("to_json writes every number with its unit") {
    WalkParams p;
    const auto r = estimate_response(drift_diffusion(p, 2), 2.0);
    edwards::ResponseUnits u;
    u.diffusion = "d_L^2/t0";
    const auto j = edwards::to_json(r, u);
    for (const char* key : {"D", "D_err", "chi", "chi_err", "T_eff", "T_eff_err", "T_eff_parametric",
                            "T_eff_parametric_err", "drift_velocity", "F", "dt"}) {
        INFO(key);
        CHECK(j[key].is_number());
        CHECK(j["units"].contains(key));
    }
    CHECK(j["units"]["D"] == "d_L^2/t0");
    CHECK(j["n_tracers"] == 20);
    CHECK(j["fit_window"]["t_first"].get<double>() == r.window.t_first);
    CHECK(j["kurtosis"].size() == r.distributions.size());
    CHECK(j["curves"]["t"].size() == r.curves.t.size());
}

// A set of views (TrajectorySet::views, how the shear protocol estimates its records in place) is the
// set it views: the same estimate to the bit, valid ranges and units included, also over replicas.
TEST_CASE("a TrajectorySet of views estimates as the trajectories it views, bit for bit") {
    WalkParams p;
    p.length_spread = 0.5;
    auto owned = drift_diffusion(p, 23);
    for (std::size_t k = 5; k < owned.z[2].size(); k += 61) owned.z[2][k] = NAN;
    owned.begin.assign(owned.size(), 2);
    owned.end.resize(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) owned.end[i] = owned.z[i].size() - 1;
    owned.unit.resize(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) owned.unit[i] = i / 2;
    edwards::TrajectorySet view;
    view.dt = owned.dt;
    for (const auto& z : owned.z) view.views.emplace_back(z);
    view.begin = owned.begin;
    view.end = owned.end;
    view.unit = owned.unit;
    REQUIRE(view.size() == owned.size());
    ResponseOptions o;
    o.time_blocks = 3;
    const ResponseEstimate a = estimate_response(owned, 2.0, o), b = estimate_response(view, 2.0, o);
    CHECK(a.D.value == b.D.value);
    CHECK(a.D.error == b.D.error);
    CHECK(a.chi.value == b.chi.value);
    CHECK(a.T_eff.value == b.T_eff.value);
    CHECK(a.T_eff.error == b.T_eff.error);
    CHECK(a.n_samples == b.n_samples);
    CHECK(a.curves.msd_connected == b.curves.msd_connected);
    REQUIRE(a.distributions.size() == b.distributions.size());
    for (std::size_t l = 0; l < a.distributions.size(); ++l)
        CHECK(a.distributions[l].density == b.distributions[l].density);
    // Over replicas (estimate_replica_response pools them as views): owned replicas against views.
    std::vector<edwards::TrajectorySet> owned_reps(2), view_reps(2);
    for (std::size_t r = 0; r < 2; ++r) {
        owned_reps[r].dt = view_reps[r].dt = owned.dt;
        for (std::size_t i = r; i < owned.size(); i += 2) {
            owned_reps[r].z.push_back(owned.z[i]);
            view_reps[r].views.emplace_back(owned.z[i]);
        }
    }
    const ResponseEstimate ra = edwards::estimate_replica_response(owned_reps, 2.0, o);
    const ResponseEstimate rb = edwards::estimate_replica_response(view_reps, 2.0, o);
    CHECK(ra.T_eff.value == rb.T_eff.value);
    CHECK(ra.T_eff.error == rb.T_eff.error);
    CHECK(ra.chi.error == rb.chi.error);
    // One kind only: a set holding trajectories and views is refused.
    view.z.push_back(owned.z[0]);
    CHECK_THROWS_WITH(estimate_response(view, 2.0), Catch::Contains("give one kind"));
}

// A weak drift, chi known to 17% (the shear runs' chi_err / chi at N = 200, strain 4: 0.15-0.35).
// T_eff = D F / v then has the heavy tail of 1 / v over the bootstrap's replicates: one replicate near
// v = 0 sends its ratio far out, and the SD of the replicates' ratios with it. In 40 shear reruns at
// phi = 0.6470 (K = 100..139, README "Error bars") two runs reported 1.8x and 5.3x the error of
// T_eff_parametric for nearly the same value, and sqrt(<err^2>) / spread was 3.2 +- 1.3. The delta
// method over the same replicates, T (1 + dD_k / D - dv_k / v), has no such tail. Over 300 seeds the
// spread of the values is their true error (to 1/sqrt(2 x 299) = 4%), so sqrt(<err^2>) / spread must
// lie in [0.8, 1.25]; and T_eff's error may not exceed 1.5x that of T_eff_parametric (the same
// quantity by a slope, which has no ratio) in any seed. Measured with these seeds: the SD of the
// ratios 5.7 and 3.7x; the delta method 1.00 and 1.00x (mean 0.87x). At chi_err / chi = 0.20 (v =
// 0.025): 278 and 135x before, 1.15 and 0.99x now.
TEST_CASE("T_eff's error has no heavy tail where chi is known to 17%") {
    WalkParams p;
    p.v = 0.03;
    const double F = 2.0;
    const int seeds = 300;
    std::vector<double> T, e, chi_rel;
    double worst = 0;  // T_eff's error over T_eff_parametric's
    for (int s = 0; s < seeds; ++s) {
        const ResponseEstimate r = estimate_response(drift_diffusion(p, 20000 + s), F);
        T.push_back(r.T_eff.value);
        e.push_back(r.T_eff.error);
        chi_rel.push_back(r.chi.error / r.chi.value);
        worst = std::max(worst, r.T_eff.error / r.T_eff_parametric.error);
    }
    std::vector<double> sorted = chi_rel;
    std::sort(sorted.begin(), sorted.end());
    const double median_chi_rel = sorted[sorted.size() / 2];
    double m = 0, s2 = 0, e2 = 0;
    for (double v : T) m += v;
    m /= seeds;
    for (int k = 0; k < seeds; ++k) s2 += (T[k] - m) * (T[k] - m), e2 += e[k] * e[k];
    const double ratio = std::sqrt(e2 / seeds / (s2 / (seeds - 1)));
    INFO("median chi_err / chi " << median_chi_rel << "; sqrt(<err^2>) / spread " << ratio
                                 << "; largest T_eff_err / T_eff_parametric_err " << worst);
    CHECK(median_chi_rel > 0.15);  // the regime meant
    CHECK(ratio > 0.8);
    CHECK(ratio < 1.25);
    CHECK(worst < 1.5);
}
