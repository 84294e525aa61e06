// E_jammed: forces as the force loop, exact gradient -2c H F against central differences, H products,
// Laplacians, the round-off floor at a FIRE-balanced state, the fused H F pass against the separate ones.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/Fire.hpp"
#include "edwards/integrate/Langevin.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/sampler/JammedEnergy.hpp"
#include "support/Packings.hpp"

using namespace edwards;

namespace {

const ReducedElastic elastic(0.2);
const double pressure = 10e6 / Material{}.shear_modulus;  // 10 MPa [G]
const HertzNormal hertz{elastic.E_star};

/// A frictionless packing of 32 spheres jammed at 10 MPa (prepared once).
const PreparedPacking& jammed32() { return test::jammed_packing(32, 3); }

/// The jammed packing with every particle displaced at random by up to `amp` [d_L] per axis.
Particles perturbed(double amp, std::uint64_t seed) {
    Particles p = jammed32().particles;
    Random rng(seed);
    for (auto& x : p.x) x += amp * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    return p;
}

/// An unjammed random configuration at phi = 0.45 with overlaps (centres >= 0.85 (R_i + R_j) apart).
Particles random_overlapping(PeriodicBox& box) {
    RandomPackingSpec spec;
    spec.n = 32;
    spec.phi = 0.45;
    spec.min_gap = 0.85;
    spec.seed = 17;
    Particles p;
    box = make_random_packing(spec, p);
    return p;
}

/// max_k |g_fd,k - g_k| / max_k |g_k| for U = w E + E_jammed, g = -(w F + 2c H F),
/// g_fd by central differences of U with step h.
template <class Box>
double gradient_error(Particles p, const Box& box, double w, double h) {
    JammedEnergy<Box> je(hertz, jammed_energy_constant(pressure, elastic.E_star), 0.2);
    je.set_overlap_limit(1.0);
    je.update(p, box);
    const JammedTotals t0 = je.compute(p, w);
    REQUIRE(t0.contacts > 10);
    const std::vector<Vec3> g = [&] {
        std::vector<Vec3> out;
        for (const auto& f : p.f) out.push_back(-f);
        return out;
    }();
    double gmax = 0, err = 0;
    for (std::size_t a = 0; a < p.size(); ++a) {
        for (int d = 0; d < 3; ++d) {
            const double x0 = p.x[a][d];
            p.x[a][d] = x0 + h;
            const JammedTotals tp = je.forces(p);
            p.x[a][d] = x0 - h;
            const JammedTotals tm = je.forces(p);
            p.x[a][d] = x0;
            const double up = w * tp.energy + tp.jammed_energy, um = w * tm.energy + tm.jammed_energy;
            const double fd = (up - um) / (2 * h);
            gmax = std::max(gmax, std::abs(g[a][d]));
            err = std::max(err, std::abs(fd - g[a][d]));
        }
    }
    return err / gmax;
}

/// Number of contacts whose image has a non-zero y index (across the sheared faces of a Lees-Edwards box).
template <class Box>
int contacts_across_y(Particles& p, const Box& box) {
    NeighborList list(0.2);
    list.set_sort_threshold(1u << 30);
    list.update(p, box);
    int n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = list.start()[i]; q < list.start()[i + 1]; ++q) {
            const auto j = list.partner()[q];
            const Vec3 dr = p.x[i] - p.x[j] - list.images().shift(list.image_index()[q]);
            if (dr.norm() < p.radius[i] + p.radius[j] && ImageTable::image(list.image_index()[q]).y() != 0)
                ++n;
        }
    return n;
}

}  // namespace

TEST_CASE("JammedEnergy: energy and forces equal those of the force loop") {
    Particles p = perturbed(2e-3, 5);
    PeriodicBox box = jammed32().box;
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{hertz}, 0.2);
    ff.update(p, box);
    const ForceTotals ft = ff.compute(p, box, 0.0);
    JammedEnergy<PeriodicBox> je(hertz, 2.0, 0.2);
    je.update(p, box);
    const JammedTotals jt = je.forces(p);
    CHECK(jt.contacts == ft.contacts);
    CHECK(jt.energy == Approx(ft.energy).epsilon(1e-13));
    CHECK(jt.normal_force_sum == Approx(ft.normal_force_sum).epsilon(1e-13));
    double sum2 = 0, err = 0;
    for (std::size_t a = 0; a < p.size(); ++a) {
        sum2 += je.hertz_forces()[a].squaredNorm();
        err = std::max(err, (je.hertz_forces()[a] - p.f[a]).norm());
    }
    CHECK(err < 1e-14 * jt.mean_contact_force());
    CHECK(jt.jammed_energy == Approx(2.0 * sum2).epsilon(1e-14));
}

TEST_CASE("JammedEnergy: c = 1/k_ref with k_ref the Hertz stiffness of a large-large contact at P") {
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    // The contact carries f = P d^2: K delta^{3/2} = f, k = (3/2) K delta^{1/2} = 1/c.
    const double K = 4.0 / 3.0 * elastic.E_star * std::sqrt(0.25);
    const double delta = std::pow(pressure / K, 2.0 / 3.0);
    const auto hz = hertz.evaluate(delta, 0.25);
    CHECK(hz.force == Approx(pressure).epsilon(1e-12));
    CHECK(1.0 / c == Approx(hz.stiffness).epsilon(1e-12));
    CHECK_THROWS_AS(JammedEnergy<PeriodicBox>(hertz, -1.0, 0.1), InputError);
}

TEST_CASE("JammedEnergy: gradient -2c H F matches central differences of E_jammed (jammed, perturbed)") {
    // Central differences with h = 1e-6 d (delta ~ 5e-3 d): truncation (h/delta)^2 ~ 4e-8, rounding
    // eps E_jammed / h ~ 1e-9 of the gradient.
    const double err = gradient_error(perturbed(2e-3, 7), jammed32().box, 0.0, 1e-6);
    INFO("relative gradient error " << err);
    CHECK(err < 1e-6);
    // U = w E + E_jammed with a weight large enough that both terms count.
    const double errU = gradient_error(perturbed(2e-3, 8), jammed32().box, 1e-2, 1e-6);
    INFO("relative gradient error of U " << errU);
    CHECK(errU < 1e-6);
}

TEST_CASE("JammedEnergy: gradient matches central differences (unjammed random overlapping configuration)") {
    PeriodicBox box(1.0);
    Particles p = random_overlapping(box);
    const double err = gradient_error(p, box, 0.0, 1e-7);
    INFO("relative gradient error " << err);
    CHECK(err < 1e-6);
}

TEST_CASE("JammedEnergy: gradient across sheared (Lees-Edwards) boundaries") {
    Particles p = perturbed(1e-3, 9);
    LeesEdwardsBox box(jammed32().box.lengths().x());
    box.set_strain(0.37);
    REQUIRE(contacts_across_y(p, box) > 0);
    const double err = gradient_error(p, box, 0.0, 1e-6);
    INFO("relative gradient error " << err);
    CHECK(err < 1e-6);
}

TEST_CASE("JammedEnergy: H products equal the dense Hessian and central differences of the forces") {
    Particles p = perturbed(2e-3, 11);
    PeriodicBox box = jammed32().box;
    JammedEnergy<PeriodicBox> je(hertz, 1.0, 0.2);
    je.update(p, box);
    je.forces(p);
    const std::size_t n = p.size();
    Random rng(3);
    std::vector<Vec3> v(n), hv;
    for (auto& x : v) x = Vec3(rng.normal(), rng.normal(), rng.normal());
    je.hessian_product(v, hv);
    const Eigen::MatrixXd H = je.dense_hessian(n);
    CHECK((H - H.transpose()).cwiseAbs().maxCoeff() == 0.0);
    Eigen::VectorXd ve(3 * n);
    for (std::size_t a = 0; a < n; ++a) ve.segment<3>(3 * a) = v[a];
    const Eigen::VectorXd hve = H * ve;
    double hmax = 0, err_dense = 0, err_fd = 0;
    const double h = 1e-7;
    Particles q = p;
    for (std::size_t a = 0; a < n; ++a) q.x[a] = p.x[a] + h * v[a];
    je.forces(q);
    const std::vector<Vec3> Fp = je.hertz_forces();
    for (std::size_t a = 0; a < n; ++a) q.x[a] = p.x[a] - h * v[a];
    je.forces(q);
    const std::vector<Vec3> Fm = je.hertz_forces();
    for (std::size_t a = 0; a < n; ++a) {
        hmax = std::max(hmax, hv[a].cwiseAbs().maxCoeff());
        err_dense = std::max(err_dense, (hve.segment<3>(3 * a) - hv[a]).cwiseAbs().maxCoeff());
        const Vec3 fd = -(Fp[a] - Fm[a]) / (2 * h);  // H v = -dF/dx v
        err_fd = std::max(err_fd, (fd - hv[a]).cwiseAbs().maxCoeff());
    }
    CHECK(err_dense < 1e-13 * hmax);
    CHECK(err_fd < 1e-6 * hmax);
}

TEST_CASE("JammedEnergy: Laplacians of E and E_jammed match central differences of the exact gradients") {
    Particles p = perturbed(2e-3, 13);
    PeriodicBox box = jammed32().box;
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    JammedEnergy<PeriodicBox> je(hertz, c, 0.2);
    je.update(p, box);
    je.compute(p, 0.0);
    const JammedLaplacian lap = je.laplacian(p);
    // Numerical: sum_k d/dx_k of the exact gradient component k (E: -F; E_jammed: -2c H F).
    const double h = 1e-7;
    double lapE = 0, lapJ = 0;
    Particles q = p;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (int d = 0; d < 3; ++d) {
            const double x0 = p.x[a][d];
            q.x[a][d] = x0 + h;
            je.compute(q, 0.0);
            const double gJp = -q.f[a][d], gEp = -je.hertz_forces()[a][d];
            q.x[a][d] = x0 - h;
            je.compute(q, 0.0);
            const double gJm = -q.f[a][d], gEm = -je.hertz_forces()[a][d];
            q.x[a][d] = x0;
            lapE += (gEp - gEm) / (2 * h);
            lapJ += (gJp - gJm) / (2 * h);
        }
    CHECK(lap.energy == Approx(lapE).epsilon(1e-6));
    CHECK(lap.jammed_energy == Approx(lapJ).epsilon(1e-6));
}

TEST_CASE("JammedEnergy: reaches its round-off floor at a FIRE-balanced state") {
    Particles p = jammed32().particles;
    PeriodicBox box = jammed32().box;
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{hertz}, 0.1);
    FireParams fp = fire_params_for_pressure(pressure, elastic.E_star, 1e-12);
    fp.max_iterations = 200000;
    const FireResult fr = fire_minimize(p, box, ff, fp);
    REQUIRE(fr.converged);
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    JammedEnergy<PeriodicBox> je(hertz, c, 0.1);
    je.update(p, box);
    const JammedTotals t = je.forces(p);
    Random rng(21);
    const double floor = je.round_off_floor(p, rng, 8);
    // The floor is what one ulp of the positions does: per contact k_n eps L, i.e. E_jammed ~ 1e-30 G d^3
    // here, 1e-25 of E. The FIRE state (max |F| < 1e-12 of the mean contact force) sits at it.
    INFO("E_jammed = " << t.jammed_energy << ", floor = " << floor << ", E = " << t.energy);
    CHECK(floor > 0);
    CHECK(floor < 1e-22 * t.energy);
    CHECK(t.jammed_energy < 10 * floor);
    // Compensated and plain (default) sums agree at the floor: the contact forces' rounding dominates.
    je.set_compensated(true);
    const JammedTotals tc = je.forces(p);
    CHECK(std::abs(tc.jammed_energy - t.jammed_energy) < floor);
    // The rounding of plain sums (the force loop's p.f from FIRE) against compensated ones: far below the
    // floor.
    double sum_err2 = 0;
    for (std::size_t a = 0; a < p.size(); ++a) sum_err2 += (je.hertz_forces()[a] - p.f[a]).squaredNorm();
    INFO("c sum |F_plain - F_compensated|^2 = " << c * sum_err2);
    CHECK(c * sum_err2 < 0.1 * floor);
    je.set_compensated(false);
    // Away from balance E_jammed is 1e20 times larger: the floor is no limitation for sampling.
    Particles q = perturbed(1e-4, 23);
    je.update(q, box);
    CHECK(je.forces(q).jammed_energy > 1e10 * floor);
}

TEST_CASE("JammedEnergy: the fused H F pass (force, sums, integrator's kick) gives the separate passes' bits") {
    const PeriodicBox box = jammed32().box;
    const double c = jammed_energy_constant(pressure, elastic.E_star);
    const double w = 1e-3;
    Particles p = perturbed(2e-3, 5);
    JammedEnergy<PeriodicBox> je(hertz, c, 0.2);
    je.update(p, box);
    // compute(): p.f = w F + 2c H F and the |F|^2 sums in the H pass, against forces() + hessian_product.
    const JammedTotals fused = je.compute(p, w);
    const JammedTotals alone = je.forces(p);
    std::vector<Vec3> hf;
    je.hessian_product(je.hertz_forces(), hf);
    // An independent H F: the contacts in store order, added through memory as the product was written
    // before the row-by-row pass (out[i] += g, then out[j] -= g), which must give the same bits.
    const std::vector<Vec3>& F = je.hertz_forces();
    std::vector<Vec3> hf_ref(p.size(), Vec3::Zero());
    for (const JammedContact& k : je.contacts()) {
        const Vec3 d = F[k.i] - F[k.j];
        const Vec3 g = (k.kn_plus_f_over_r * k.n.dot(d)) * k.n - k.f_over_r * d;
        hf_ref[k.i] += g;
        hf_ref[k.j] -= g;  // a particle touching its own image: the two cancel, as there
    }
    std::size_t same_hf = 0;
    for (std::size_t a = 0; a < p.size(); ++a) same_hf += hf[a] == hf_ref[a];
    CHECK(same_hf == p.size());
    REQUIRE(fused.contacts > 10);
    CHECK(fused.jammed_energy == alone.jammed_energy);
    CHECK(fused.max_force == alone.max_force);
    std::size_t same = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
        if (p.f[a] == Vec3(w * je.hertz_forces()[a] + 2.0 * c * hf[a])) ++same;
    CHECK(same == p.size());
    // step_kicking with the kick in the H pass against step() with the kick loop after the force.
    Particles q = p;
    JammedEnergy<PeriodicBox> je2(hertz, c, 0.2);
    je2.update(q, box);
    je2.compute(q, w);
    LangevinBAOAB a(0.5, 99), b(0.5, 99);
    PeriodicBox box_a = box, box_b = box;
    const double dt = 0.05, T = 1e-9;
    for (int s = 0; s < 50; ++s) {
        a.step(p, dt, T, [&](Particles& x) {
            je.update(x, box_a);
            return je.compute(x, w);
        });
        b.step_kicking(q, dt, T, [&](Particles& x, const auto& kick) {
            je2.update(x, box_b);
            return je2.compute(x, w, kick);
        });
    }
    std::size_t same_x = 0, same_v = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        same_x += p.x[i] == q.x[i];
        same_v += p.v[i] == q.v[i];
    }
    CHECK(same_x == p.size());
    CHECK(same_v == p.size());
    double vmax = 0;
    for (const auto& v : q.v) vmax = std::max(vmax, v.norm());
    CHECK(vmax > 0);  // the particles moved: the comparison is not of two resting states
}

TEST_CASE("JammedEnergy: compute() refuses an overlap beyond its limit before p.f is written or a particle kicked") {
    PeriodicBox box(Vec3::Ones());
    Particles p = random_overlapping(box);  // centres down to 0.85 (R_i + R_j): overlaps up to 0.15
    JammedEnergy<PeriodicBox> je(hertz, jammed_energy_constant(pressure, elastic.E_star), 0.2);
    je.set_overlap_limit(0.05);
    je.update(p, box);
    for (std::size_t a = 0; a < p.size(); ++a) p.f[a] = Vec3(1.0 + a, 2.0, 3.0);
    const std::vector<Vec3> f0 = p.f;
    std::size_t kicks = 0;
    CHECK_THROWS_AS(je.compute(p, 1e-3, [&](std::size_t) { ++kicks; }), PhysicsError);
    CHECK(kicks == 0);
    CHECK(p.f == f0);
    je.set_overlap_limit(1.0);  // the same state within the limit: written, every particle kicked once
    CHECK_NOTHROW(je.compute(p, 1e-3, [&](std::size_t) { ++kicks; }));
    CHECK(kicks == p.size());
    CHECK(p.f != f0);
}
