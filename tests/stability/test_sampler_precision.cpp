// The hard cases of the sampler's precision: T_aux = 1e-12 G d^3 with T_aux / T* = 1e-6 (E_jammed
// fluctuates at 1e-12 while E is 1e-5), and E_jammed at its round-off floor for N = 10^4 (an FCC
// crystal, balanced by symmetry, so its E_jammed is pure rounding). Compared with the harmonic
// (equipartition) prediction from the Hessian, and with the floor predicted from the positions' ulps.
#include <algorithm>
#include <catch2/catch.hpp>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "HardCases.hpp"
#include "edwards/analysis/SeriesError.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"
#include "edwards/sampler/JammedEnergy.hpp"
#include "support/Packings.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

const double P10 = 1e7 / 29e9;  // 10 MPa [G]

/// Monodisperse FCC crystal (radius 1/2) of n^3 cubic cells, nearest neighbours overlapping by `delta`.
Particles fcc(int n, double delta, PeriodicBox& box) {
    const double a = std::sqrt(2.0) * (1.0 - delta);
    box = PeriodicBox(n * a);
    const Vec3 basis[4] = {Vec3(0, 0, 0), Vec3(0.5, 0.5, 0), Vec3(0.5, 0, 0.5), Vec3(0, 0.5, 0.5)};
    Particles p;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (const Vec3& b : basis)
                    p.add(a * (Vec3(i + 0.1, j + 0.1, k + 0.1) + b), 0.5, sphere_volume(0.5), 0);
    return p;
}

/// Mean square of a nextafter move of x towards a random side: (ulp above^2 + ulp below^2) / 2.
double ulp2(double x) {
    const double up = std::nextafter(x, std::numeric_limits<double>::infinity()) - x;
    const double down = x - std::nextafter(x, -std::numeric_limits<double>::infinity());
    return 0.5 * (up * up + down * down);
}

}  // namespace

TEST_CASE("Sampler at T_aux = 1e-12, T_aux / T* = 1e-6: <E_jammed> is the harmonic equipartition value") {
    const PreparedPacking& pk = jammed_packing(32, 3);
    const double c = jammed_energy_constant(P10, k_glass.E_star);
    const double T_aux = 1e-12, T_star = 1e-6, w = T_aux / T_star;
    const HertzNormal law{k_glass.E_star};
    // Harmonic prediction: near the balanced state U = w E + c |F|^2 has, in the eigenbasis of H, one
    // term (w lambda + 2c lambda^2) y^2 / 2 per mode, each holding T_aux / 2 on average, of which the
    // share 2c lambda / (w + 2c lambda) is E_jammed's.
    Particles p = pk.particles;
    JammedEnergy<PeriodicBox> je(law, c, 0.1);
    je.update(p, pk.box);
    je.forces(p);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(je.dense_hessian(p.size()));
    const auto& ev = es.eigenvalues();
    const double lmax = ev.cwiseAbs().maxCoeff();
    double expected = 0;
    int modes = 0;
    for (Eigen::Index k = 0; k < ev.size(); ++k)
        if (ev[k] > 1e-9 * lmax) {
            expected += 0.5 * T_aux * 2 * c * ev[k] / (w + 2 * c * ev[k]);
            ++modes;
        }
    SamplerParams prm;
    prm.friction = 0.1;
    prm.sample_interval = 20;
    EdwardsSampler<PeriodicBox> s(pk.particles, pk.box, law, c, 0.1, prm, 91);
    s.thermalize(T_aux);
    const Schedule fixed({T_star, T_aux}, {{"sample", 200'000, {T_star, T_aux}}});
    std::vector<SamplerSample> obs;
    s.run(fixed, obs);
    std::vector<double> ej, tk;
    for (std::size_t k = obs.size() / 10; k < obs.size(); ++k) {
        ej.push_back(obs[k].E_jammed);
        tk.push_back(obs[k].T_kin);
        REQUIRE(std::isfinite(obs[k].E_jammed));
    }
    const SeriesError J = blocked_error(ej), K = blocked_error(tk);
    std::printf("[measured] T_aux = 1e-12, T* = 1e-6: <E_jammed> = %.5e +- %.1e, harmonic %.5e (%d modes), ratio %.4f "
                "+- %.4f; T_kin / T_aux = %.4f +- %.4f; E = %.4e; dt = %.4g\n",
                J.mean, J.error, expected, modes, J.mean / expected, J.error / expected, K.mean / T_aux,
                K.error / T_aux, obs.back().E, s.time_step());
    // 4 standard errors of the blocked mean, plus 2% for the anharmonic terms (displacements
    // sqrt(T_aux / 2c lambda^2) ~ 1e-6 d against overlaps of 5e-3 d: relative 1e-3 per mode, but the
    // softest modes relax over ~1e4 t0 and carry more) and the F0 . (H dx) cross term of the residual
    // force left by the preparation (1e-9 of the mean contact force). A loss of precision in U (w E,
    // 1e-11, added to E_jammed, 1e-11) or in the forces would show as a bias far beyond this.
    CHECK(std::abs(J.mean / expected - 1) < 4 * J.error / expected + 0.02);
    CHECK(J.error < 0.03 * expected);
    // Kinetic temperature: BAOAB full-step velocities read T (1 - (omega dt)^2 / 4) per mode, < 4% low.
    CHECK(std::abs(K.mean / T_aux - 1) < 4 * K.error / T_aux + 0.04);
}

TEST_CASE("E_jammed of N = 10^4 at its round-off floor: as predicted from the ulps, plain = compensated") {
    PeriodicBox box(1.0);
    const double delta = 5e-3;  // the overlap at ~10 MPa
    Particles p = fcc(14, delta, box);
    REQUIRE(p.size() == 10976);
    const HertzNormal law{k_glass.E_star};
    const double c = jammed_energy_constant(P10, k_glass.E_star);
    JammedEnergy<PeriodicBox> je(law, c, 0.1);
    je.update(p, box);
    const JammedTotals t = je.forces(p);
    REQUIRE(t.contacts == 6 * p.size());  // 12 neighbours each
    Random rng(5);
    const double floor = je.round_off_floor(p, rng, 8);
    je.set_compensated(true);
    const JammedTotals tc = je.forces(p);
    je.set_compensated(false);

    // The floor predicted from the positions' resolution: moving every coordinate by one ulp at random
    // changes F_a by -sum_j K_aj (dx_a - dx_j), K = k_n n n^T - (F_n / r)(I - n n^T) (the pair block of
    // H), so c <sum_a |dF_a|^2> = c sum_a sum_d [ulp2(x_ad) |S_a e_d|^2 + sum_j ulp2(x_jd) |K_aj e_d|^2],
    // S_a = sum_j K_aj. Computed from the lattice geometry, without the force loop.
    const auto hz = law.evaluate(delta, 0.25);
    const double r = 1.0 - delta, f_over_r = hz.force / r;
    double predicted = 0;
    std::vector<std::vector<std::uint32_t>> nb(p.size());
    for (const JammedContact& k : je.contacts()) {
        nb[k.i].push_back(k.j);
        nb[k.j].push_back(k.i);
    }
    for (std::size_t a = 0; a < p.size(); ++a) {
        Mat3 S = Mat3::Zero();
        double cross = 0;
        for (std::uint32_t j : nb[a]) {
            const Vec3 n = box.minimum_image(p.x[a] - p.x[j]).normalized();
            const Mat3 K = hz.stiffness * n * n.transpose() - f_over_r * (Mat3::Identity() - n * n.transpose());
            S += K;
            for (int d = 0; d < 3; ++d) cross += ulp2(p.x[j][d]) * K.col(d).squaredNorm();
        }
        for (int d = 0; d < 3; ++d) predicted += ulp2(p.x[a][d]) * S.col(d).squaredNorm();
        predicted += cross;
    }
    predicted *= c;
    const double thermal = 1.5 * static_cast<double>(p.size()) * 1e-12;  // (3N/2) T_aux at T_aux = 1e-12
    std::printf("[measured] N = %zu FCC: E_jammed = %.4e (compensated %.4e), floor = %.4e, predicted %.4e (ratio "
                "%.4f), floor / ((3N/2) 1e-12) = %.2e, E = %.4e\n",
                p.size(), t.jammed_energy, tc.jammed_energy, floor, predicted, floor / predicted, floor / thermal,
                t.energy);
    // The measured floor also holds the rounding of the force arithmetic (delta = sigma - r to half an
    // ulp of 1, 1.1e-16, against position ulps of 1.8e-15 to 3.6e-15 for 3/4 of the coordinates, > 8):
    // it may exceed the prediction by a few per cent; 8 samples of 1e4 particles leave ~0.5% noise.
    CHECK(floor / predicted > 0.97);
    CHECK(floor / predicted < 1.15);
    // The crystal is balanced by symmetry: its E_jammed is rounding alone, at the floor.
    CHECK(t.jammed_energy < 2 * floor);
    // Plain and compensated per-particle sums differ by far less than the floor: the positions'
    // resolution, not the summation, limits E_jammed at N = 10^4.
    CHECK(std::abs(tc.jammed_energy - t.jammed_energy) < 0.1 * floor);
    // And the floor is far below the thermal E_jammed at T_aux = 1e-12 G d^3 (the case above; measured
    // 1e-17 of it), so sampling at such T_aux never meets it: the bound leaves 7 orders for N or T_aux.
    CHECK(floor < 1e-10 * thermal);
}
