// The error of a mean over replicas that differ (random effects): AR(1) series and tracer walks with
// replica-to-replica offsets of known variance; the pooled-blocks errors underestimate, replica_error not.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

#include "SyntheticTracers.hpp"
#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/ReplicaError.hpp"
#include "edwards/core/Random.hpp"
#include "support/Ar1Series.hpp"

using edwards::test::ar1;
using edwards::test::ar1_var_mean;
using edwards::test::drift_diffusion;
using edwards::test::WalkParams;

namespace {

struct Calibration {
    double ratio_old = 0, ratio_new = 0;  ///< sqrt(mean err^2 / true variance)
    int covered = 0;      ///< |mean - truth| <= t_{R-1} err with the new error
    int covered_196 = 0;  ///< ... <= 1.96 err
};

/// R replicas of n AR(1) samples (a), each offset by N(0, sigma_b^2): the pooled mean has the
/// variance sigma_b^2 / R + ar1_var_mean(n, a) / R, known exactly.
Calibration ar1_replicas(int seeds, std::size_t R, std::size_t n, double a, double sigma_b) {
    const double truth_var = (sigma_b * sigma_b + ar1_var_mean(n, a)) / static_cast<double>(R);
    Calibration c;
    for (int s = 0; s < seeds; ++s) {
        edwards::Random rng(9000 + static_cast<std::uint64_t>(s));
        std::vector<std::vector<double>> series;
        std::vector<double> all;
        for (std::size_t r = 0; r < R; ++r) {
            series.push_back(ar1(n, a, rng, sigma_b * rng.normal()));
            all.insert(all.end(), series.back().begin(), series.back().end());
        }
        const edwards::BlockingResult old_b = edwards::blocking_analysis(all);  // the shear's estimator before
        const edwards::BlockingResult new_b = edwards::replica_blocking(series);
        CHECK(new_b.mean == old_b.mean);  // the same mean, another error
        c.ratio_old += old_b.standard_error * old_b.standard_error / truth_var;
        c.ratio_new += new_b.standard_error * new_b.standard_error / truth_var;
        // The 95% interval: t_{R-1} errors (the replicas' spread has R - 1 degrees of freedom).
        c.covered += std::abs(new_b.mean) <= edwards::t_quantile_95(R) * new_b.standard_error;
        c.covered_196 += std::abs(new_b.mean) <= 1.96 * new_b.standard_error;
    }
    c.ratio_old = std::sqrt(c.ratio_old / seeds);
    c.ratio_new = std::sqrt(c.ratio_new / seeds);
    return c;
}


/// sqrt(<err^2> / truth) over `seeds` sets of R replicas of n AR(1) samples (a) with offsets of variance
/// lambda x the within variance of a replica's mean, for replica_blocking (`now`) and for the rule before,
/// sqrt(max(s^2 / R, blocking error of the joined series ^ 2)) (`before`).
struct PairCalibration {
    double before = 0, now = 0;
};
PairCalibration ar1_pairs(int seeds, std::size_t R, std::size_t n, double a, double lambda) {
    const double w = ar1_var_mean(n, a), sigma_b = std::sqrt(lambda * w);
    const double truth_var = (sigma_b * sigma_b + w) / static_cast<double>(R);
    PairCalibration c;
    for (int s = 0; s < seeds; ++s) {
        edwards::Random rng(31000 + static_cast<std::uint64_t>(s));
        std::vector<std::vector<double>> series;
        std::vector<double> all, means;
        for (std::size_t r = 0; r < R; ++r) {
            const double offset = sigma_b * rng.normal();
            series.push_back(ar1(n, a, rng, offset));
            all.insert(all.end(), series.back().begin(), series.back().end());
            double m = 0;
            for (double v : series.back()) m += v;
            means.push_back(m / static_cast<double>(n));
        }
        double mm = 0, s2 = 0;
        for (double m : means) mm += m;
        mm /= static_cast<double>(R);
        for (double m : means) s2 += (m - mm) * (m - mm);
        const double B = s2 / static_cast<double>(R - 1) / static_cast<double>(R);
        const double joined = edwards::blocking_analysis(all).standard_error;
        const edwards::BlockingResult now = edwards::replica_blocking(series);
        CHECK(now.mean == edwards::blocking_analysis(all).mean);  // the same value, another error
        c.before += std::max(B, joined * joined) / truth_var;
        c.now += now.standard_error * now.standard_error / truth_var;
    }
    c.before = std::sqrt(c.before / seeds);
    c.now = std::sqrt(c.now / seeds);
    return c;
}

}  // namespace

TEST_CASE("replica_error: the spread where the F test finds the replicas to differ, else the pooled variance") {
    const std::vector<double> v = {1.0, 2.0, 3.0};  // s^2 = 1, s / sqrt(3) = 0.577
    auto e = edwards::replica_error(v, 0.1);
    CHECK(e.between == Approx(1 / std::sqrt(3.0)));
    CHECK(e.between_dominates);
    CHECK(e.error == Approx(e.between));
    e = edwards::replica_error(v, 2.0);
    CHECK_FALSE(e.between_dominates);
    CHECK(e.error == 2.0);  // an exact within error (infinite dof): the spread adds nothing
    // B = 1/3; W^2 = 0.04 with 10 dof: F = 8.3 > F^-1_{2,10}(0.95) = 4.10, the spread.
    CHECK(edwards::replica_pool_threshold(3, 10) == Approx(4.1028).epsilon(1e-4));
    CHECK(edwards::replica_pool_threshold(2, INFINITY) == Approx(3.8415).epsilon(1e-4));
    e = edwards::replica_error(v, 0.2, 10);
    CHECK(e.between_dominates);
    CHECK(e.error == Approx(1 / std::sqrt(3.0)));
    // W^2 = 0.25 with 10 dof: F = 1.33 < 4.10, the pool (10 x 0.25 + 2 x 1/3) / 12 = 0.2639.
    e = edwards::replica_error(v, 0.5, 10);
    CHECK_FALSE(e.between_dominates);
    CHECK(e.error == Approx(std::sqrt((10 * 0.25 + 2.0 / 3) / 12)));
    const std::vector<double> one = {5.0};
    CHECK(edwards::replica_error(one, 0.3).error == 0.3);  // one replica: the within error
    const std::vector<double> bad = {1.0, NAN};
    CHECK(edwards::replica_error(bad, 0.3).error == 0.3);
    // One replica: exactly blocking_analysis (the shear scenes with replicas = 1 stay bitwise).
    edwards::Random rng(5);
    const std::vector<double> x = ar1(1000, 0.5, rng, 0.0);
    CHECK(edwards::replica_blocking({x}).standard_error == edwards::blocking_analysis(x).standard_error);
}

// 4 replicas of 2048 AR(1) samples (a = 0.9, tau_int 9.5) with replica offsets sigma_b = 0.2: the
// between-replica part, 0.01, is 4x the within part, 0.0023 (the situation of <E> at N = 200, where
// each replica's volume sets its energy). 300 seeds give sqrt(mean err^2 / truth) to about 3% (err^2
// from 3 degrees of freedom scatters by 0.82 of itself; over 300 seeds 4.7%, halved by the root),
// so [0.9, 1.2] is more than 3 sigma wide about the expected 1.0-1.05.
// Measured: old 0.58, new 1.05 (1.06 with the max() rule before the F test); t_3 intervals cover
// 281/300 (93.7%; binomial sd 1.3% at 95%, so >= 91% is 3 sigma; 288 with the max() rule), 1.96-error
// intervals only 254/300 (85%). Without offsets: old 0.99, new 1.06 (the max() rule: 1.15).
TEST_CASE("replica_blocking: the error of <E> over replicas with different means is not underestimated") {
    const int seeds = 300;
    const Calibration c = ar1_replicas(seeds, 4, 2048, 0.9, 0.2);
    INFO("sqrt(<err^2>/var): old " << c.ratio_old << ", new " << c.ratio_new << "; covered " << c.covered
                                   << " (1.96 err: " << c.covered_196 << ")");
    CHECK(c.ratio_old < 0.8);  // blocking the concatenated series fails the calibration
    CHECK(c.ratio_new > 0.9);
    CHECK(c.ratio_new < 1.2);
    CHECK(c.covered >= 0.91 * seeds);
    // No offsets: the within error, pooled with a chance spread the F test does not call significant.
    const Calibration w = ar1_replicas(seeds, 4, 2048, 0.9, 0.0);
    INFO("no offsets: old " << w.ratio_old << ", new " << w.ratio_new);
    CHECK(w.ratio_new > 0.9);
    CHECK(w.ratio_new < 1.25);
}

// Two replicas at one volume (no offsets: shear_200 at a fixed phi) and at their own volumes (offsets).
// 1500 seeds of 2 x 800 AR(1) samples (a = 0.9, the tau_int of <E> at N = 200) against the exact
// variance of the pooled mean; the Monte Carlo error of each ratio is about 0.013 (0.018 with offsets).
// Without offsets the rule before, max(s^2/2, within^2), is biased up (E[max(chi^2_1, 1)] = 1.48 in
// variance if the within error were exact): measured 1.20; the F test pools and gives 1.08 (its 5% of
// false "the replicas differ" keep it above 1). With offsets of 2.3x and 20x the within variance of a
// replica mean (<E> at own volumes: 2.3) neither rule underestimates by more than 5%.
// Measured: before 1.200, 1.036, 1.005; now 1.081, 0.966, 0.998.
TEST_CASE("replica_blocking: no bias up when the replicas share their mean, none down when they do not") {
    const int seeds = 1500;
    const PairCalibration same = ar1_pairs(seeds, 2, 800, 0.9, 0.0);
    INFO("no offsets: before " << same.before << ", now " << same.now);
    CHECK(same.before > 1.13);  // the max() of a 1-dof spread and the within error
    CHECK(same.now < 1.13);
    CHECK(same.now > 0.95);
    for (double lambda : {2.3, 20.0}) {
        const PairCalibration c = ar1_pairs(seeds, 2, 800, 0.9, lambda);
        INFO("offsets lambda = " << lambda << ": before " << c.before << ", now " << c.now);
        CHECK(c.now > 0.9);
        CHECK(c.now < 1.1);
    }
    // Four replicas at one volume: the test's false alarms pick a spread of 3 degrees of freedom, less
    // extreme than one of 1, so the bias up is about halved (shear_200 at a fixed phi, 40 reruns: <E> and
    // P 1.23 / 1.26 with 2 replicas, 0.98 / 0.98 with 4; README "Error bars"). Measured: 1.039 (2: 1.081).
    const PairCalibration four = ar1_pairs(seeds, 4, 800, 0.9, 0.0);
    INFO("no offsets, 4 replicas: now " << four.now);
    CHECK(four.now < same.now - 0.02);
    CHECK(four.now > 0.95);
}

// Tracer walks in 4 replicas whose drift velocities (mobilities) differ by 20% rms from replica to
// replica, as the volumes of unequal packings make them differ: the spread of chi and T_eff over 150
// seeds is their true error (to 1/sqrt(2 x 149) = 5.8%). The bootstrap over replica x 10 time blocks
// sees the replicas' spread only through 4 clusters of 10 units and reports too little; the widened
// error must give sqrt(<err^2>) / spread in [0.8, 1.25] (with err^2 from 3 degrees of freedom, 3.3%
// more noise: the band is > 3 sigma of the combined 6.7%). Measured: chi old 0.57, new 1.03 (1.08 with
// the max() rule before the F test); T_eff old 0.67, new 1.04 (1.12) (with each replica's own ratio D_r F / v_r instead of the delta method: 1.56).
TEST_CASE("estimate_replica_response: errors include the spread between replicas") {
    const int seeds = 150;
    const std::size_t R = 4;
    const double F = 2.0;
    edwards::ResponseOptions o;
    o.time_blocks = 10;
    std::vector<double> chi, chi_old, chi_new, T, T_old, T_new;
    for (int s = 0; s < seeds; ++s) {
        edwards::Random rng(777 + static_cast<std::uint64_t>(s));
        std::vector<edwards::TrajectorySet> replicas;
        for (std::size_t r = 0; r < R; ++r) {
            WalkParams p;
            p.n_tracers = 10;
            p.v = 0.05 * (1 + 0.2 * rng.normal());
            replicas.push_back(drift_diffusion(p, 100000 + 10 * static_cast<std::uint64_t>(s) + r));
        }
        const edwards::ResponseEstimate n = edwards::estimate_replica_response(replicas, F, o);
        edwards::TrajectorySet all;  // the estimator before: one bootstrap over replica x time block
        for (std::size_t r = 0; r < R; ++r)
            for (const auto& z : replicas[r].z) all.z.push_back(z), all.unit.push_back(r);
        const edwards::ResponseEstimate old = edwards::estimate_response(all, F, o);
        CHECK(n.chi.value == old.chi.value);  // the same values, other errors
        chi.push_back(n.chi.value), chi_old.push_back(old.chi.error), chi_new.push_back(n.chi.error);
        T.push_back(n.T_eff.value), T_old.push_back(old.T_eff.error), T_new.push_back(n.T_eff.error);
    }
    auto ratio = [&](const std::vector<double>& x, const std::vector<double>& e) {
        double m = 0, s2 = 0, e2 = 0;
        for (double v : x) m += v;
        m /= static_cast<double>(x.size());
        for (std::size_t k = 0; k < x.size(); ++k) s2 += (x[k] - m) * (x[k] - m), e2 += e[k] * e[k];
        return std::sqrt(e2 / static_cast<double>(x.size()) / (s2 / static_cast<double>(x.size() - 1)));
    };
    INFO("chi: old " << ratio(chi, chi_old) << ", new " << ratio(chi, chi_new) << "; T_eff: old "
                     << ratio(T, T_old) << ", new " << ratio(T, T_new));
    CHECK(ratio(chi, chi_old) < 0.8);
    CHECK(ratio(chi, chi_new) > 0.8);
    CHECK(ratio(chi, chi_new) < 1.25);
    CHECK(ratio(T, T_old) < 0.8);
    CHECK(ratio(T, T_new) > 0.8);
    CHECK(ratio(T, T_new) < 1.25);
}
