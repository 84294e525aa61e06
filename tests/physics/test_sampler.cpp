// The flat sampler: exact canonical sampling of exp(-E/T* - E_jammed/T_aux) against quadrature, BAOAB
// configurational and kinetic temperatures, and the T_aux -> 0 limit (force-balanced end states).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <vector>

#include "edwards/analysis/SeriesError.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"
#include "support/Packings.hpp"

using namespace edwards;

namespace {

const ReducedElastic elastic(0.2);
const HertzNormal hertz{elastic.E_star};
const double pressure = 10e6 / Material{}.shear_modulus;

const PreparedPacking& jammed32() { return test::jammed_packing(32, 3); }

/// Exact <E> and <E_jammed> of two spheres (radius 1/2) in a periodic cube of side L in (2, 3):
/// only the nearest image of the relative vector r can touch, so the weight of r is
/// exp(-V(delta)/T* - 2c F_n(delta)^2/T_aux), delta = 1 - |r|, inside the unit ball and 1 outside
/// (free volume L^3 - 4 pi / 3). Radial quadrature by composite Simpson in |r|.
struct Exact {
    double E, E_jammed, contact_fraction;
};
Exact two_sphere_exact(double L, double T_star, double T_aux, double c) {
    const int m = 200000;
    const double h = 1.0 / m;
    double z = 0, ze = 0, zj = 0;
    for (int k = 0; k <= m; ++k) {
        const double r = k * h;
        const double delta = 1.0 - r;
        double wgt = 0, E = 0, Ej = 0;
        if (delta > 0) {
            const auto hz = hertz.evaluate(delta, 0.25);
            E = hz.energy;
            Ej = 2 * c * hz.force * hz.force;
            wgt = 4 * std::numbers::pi * r * r * std::exp(-E / T_star - Ej / T_aux);
        }
        const double s = (k == 0 || k == m) ? 1 : (k % 2 ? 4 : 2);
        z += s * wgt;
        ze += s * wgt * E;
        zj += s * wgt * Ej;
    }
    z *= h / 3;
    ze *= h / 3;
    zj *= h / 3;
    const double free = L * L * L - 4.0 / 3.0 * std::numbers::pi;
    return {ze / (z + free), zj / (z + free), z / (z + free)};
}

}  // namespace

TEST_CASE("EdwardsSampler: two spheres sample exp(-E/T* - E_jammed/T_aux) exactly (radial quadrature)") {
    // Overlaps of ~0.1 d: T* and T_aux such that both E/T* and E_jammed/T_aux are O(1) in contact.
    const double L = 2.1, c = 1.0, T_star = 2e-3, T_aux = 1.5e-3;
    const Exact ex = two_sphere_exact(L, T_star, T_aux, c);
    Particles p;
    p.add(Vec3(0.3, 0.4, 0.5), 0.5, 1.0, 0);
    p.add(Vec3(1.4, 1.2, 1.1), 0.5, 1.0, 0);
    SamplerParams prm;
    prm.friction = 0.05;
    prm.dt_fixed = 0.05;  // omega dt <= 0.1 in contact
    prm.sample_interval = 5;
    prm.configurational_temperature = false;
    EdwardsSampler<PeriodicBox> s(p, PeriodicBox(L), hertz, c, 0.1, prm, 2024);
    s.energy().set_overlap_limit(2.0);
    s.thermalize(T_aux);
    const Schedule fixed({T_star, T_aux}, {{"sample", 4'000'000, {T_star, T_aux}}});
    std::vector<SamplerSample> obs;
    s.run(fixed, obs);
    std::vector<double> E, Ej, in_contact;
    for (const auto& o : obs) {
        E.push_back(o.E);
        Ej.push_back(o.E_jammed);
        in_contact.push_back(o.Z > 0 ? 1.0 : 0.0);
    }
    const SeriesError e = blocked_error(E), j = blocked_error(Ej), f = blocked_error(in_contact);
    INFO("<E> = " << e.mean << " +- " << e.error << " (exact " << ex.E << "), <E_jammed> = " << j.mean
                  << " +- " << j.error << " (exact " << ex.E_jammed << "), contact fraction " << f.mean
                  << " +- " << f.error << " (exact " << ex.contact_fraction << "), effective samples "
                  << e.n_effective);
    // The tolerance is 4 standard errors, i.e. it scales as 1 / sqrt(effective samples).
    CHECK(std::abs(e.mean - ex.E) < 4 * e.error);
    CHECK(std::abs(j.mean - ex.E_jammed) < 4 * j.error);
    CHECK(std::abs(f.mean - ex.contact_fraction) < 4 * f.error);
    // ... and the test has teeth: a few per cent.
    CHECK(e.error < 0.03 * ex.E);
    CHECK(j.error < 0.03 * ex.E_jammed);
}

TEST_CASE("EdwardsSampler: configurational and kinetic temperatures equal T_aux (jammed packing, BAOAB)") {
    // Near a jammed state (residual ~1e-2 of the mean contact force), with the production time step rule.
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    const double T_aux = 1e-12, T_star = 1e-7;
    SamplerParams prm;
    prm.friction = 0.1;
    prm.sample_interval = 20;
    EdwardsSampler<PeriodicBox> s(jammed32().particles, jammed32().box, hertz, c, 0.1, prm, 77);
    s.thermalize(T_aux);
    const Schedule fixed({T_star, T_aux}, {{"sample", 200'000, {T_star, T_aux}}});
    std::vector<SamplerSample> obs;
    s.run(fixed, obs);
    std::vector<double> g2, lap, tk, ej;
    for (std::size_t k = obs.size() / 10; k < obs.size(); ++k) {
        g2.push_back(obs[k].grad2);
        lap.push_back(obs[k].laplacian);
        tk.push_back(obs[k].T_kin);
        ej.push_back(obs[k].E_jammed);
    }
    const SeriesError G = blocked_error(g2), Lp = blocked_error(lap), K = blocked_error(tk),
                      J = blocked_error(ej);
    const double T_conf = G.mean / Lp.mean;
    const double T_conf_err = T_conf * std::hypot(G.error / G.mean, Lp.error / Lp.mean);
    INFO("T_conf / T_aux = " << T_conf / T_aux << " +- " << T_conf_err / T_aux
                             << ", T_kin / T_aux = " << K.mean / T_aux << " +- " << K.error / T_aux
                             << ", E_jammed / (3N/2 T_aux) = " << J.mean / (48 * T_aux)
                             << ", dt = " << s.time_step() << ", residual " << obs.back().residual);
    CHECK(std::abs(T_conf / T_aux - 1) < 4 * T_conf_err / T_aux + 0.01);
    // Full-step BAOAB velocities read T (1 - (omega dt)^2 / 4) per mode; omega_max dt = 0.4: < 4% low.
    CHECK(std::abs(K.mean / T_aux - 1) < 4 * K.error / T_aux + 0.02);
    CHECK(T_conf_err < 0.03 * T_conf);
}

TEST_CASE("EdwardsSampler: T_aux -> 0 ends force balanced with E_jammed at its round-off floor") {
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    SamplerParams prm;
    prm.friction = 0.1;
    prm.sample_interval = 1000;
    EdwardsSampler<PeriodicBox> s(jammed32().particles, jammed32().box, hertz, c, 0.1, prm, 5);
    const double T_star = 1e-6;
    s.thermalize(1e-11);
    const Schedule ramp({T_star, 1e-11},
                        {{"equilibrate", 5000, {T_star, 1e-11}},
                         {"cool", 20000, {T_star, 1e-15}, Interpolation::log, Interpolation::log}});
    std::vector<SamplerSample> obs;
    s.run(ramp, obs);
    REQUIRE(obs.front().residual > 1e-3);  // it did leave the balanced state
    DescentParams dp;
    dp.method = DescentMethod::jammed;  // the pure E_jammed descent must get there by itself
    const DescentResult d = s.descend(dp);
    INFO("E_jammed " << d.E_jammed_start << " -> " << d.E_jammed << " (floor " << d.floor << "), residual "
                     << d.residual_start << " -> " << d.residual << ", LM iterations "
                     << d.newton_iterations);
    CHECK(d.at_floor);
    CHECK_FALSE(d.quenched);
    CHECK(d.E_jammed < 100 * d.floor);
    CHECK(d.residual < 1e-10);
    const HessianReport h = s.hessian();
    CHECK(h.zero == 3);      // the translations
    CHECK(h.negative == 0);  // a mechanically stable packing, not a saddle
    CHECK(h.rigid());
    for (const auto& v : s.particles().v) CHECK(v.squaredNorm() == 0.0);
}

TEST_CASE("EdwardsSampler: the energy quench rescues a state stuck above the floor") {
    // Far from balance (residual ~30%), a pure E_jammed descent may stop at a minimum of |F|^2 with
    // F != 0; DescentMethod::automatic then quenches E and polishes E_jammed to the floor.
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    SamplerParams prm;
    prm.sample_interval = 1000;
    EdwardsSampler<PeriodicBox> s(jammed32().particles, jammed32().box, hertz, c, 0.1, prm, 9);
    s.thermalize(1e-8);
    std::vector<SamplerSample> obs;
    s.run(Schedule({1e-2, 1e-8}, {{"hot", 3000, {1e-2, 1e-8}}}), obs);
    const DescentResult d = s.descend(DescentParams{});
    INFO("residual " << d.residual_start << " -> " << d.residual << ", quenched " << d.quenched);
    CHECK(d.quenched);  // (deterministic: fixed seeds)
    CHECK(d.at_floor);
    CHECK(d.residual < 1e-9);
    CHECK(s.hessian().negative == 0);
}

TEST_CASE("EdwardsSampler: power iteration finds the stiffest mode of w H + 2c H^2") {
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    EdwardsSampler<PeriodicBox> s(jammed32().particles, jammed32().box, hertz, c, 0.1, SamplerParams{}, 1);
    const double w = 1e-3;
    const double est = s.omega_max_squared(w, 2 * c, 60);
    const std::size_t n = s.particles().size();
    const Eigen::MatrixXd H = s.energy().dense_hessian(n);
    Eigen::VectorXd minv(3 * n);
    for (std::size_t a = 0; a < n; ++a)
        minv.segment<3>(3 * a).setConstant(1 / std::sqrt(s.particles().mass[a]));
    const Eigen::MatrixXd B = minv.asDiagonal() * (w * H + 2 * c * H * H) * minv.asDiagonal();
    const double exact =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
    CHECK(est == Approx(exact).epsilon(1e-3));
    CHECK(est <= exact * (1 + 1e-12));
}
