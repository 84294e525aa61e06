// Hertz normal law: reference values, F = -dV/dr, stiffness, pair Hessian, symmetry, cut-off.
#include <catch2/catch.hpp>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/ForceField.hpp"

using namespace edwards;

TEST_CASE("Hertz reference values and derivatives by central differences") {
    const HertzNormal law{1.0 / (1.0 - 0.2)};
    const double R_eff = effective_radius(0.5, 0.409);
    // Reference value: F = (4/3) E* sqrt(R*) delta^{3/2}.
    const double delta0 = 1e-3;
    const auto c = law.evaluate(delta0, R_eff);
    CHECK(c.force == Approx(4.0 / 3.0 * 1.25 * std::sqrt(R_eff) * std::pow(delta0, 1.5)).epsilon(1e-14));
    CHECK(c.energy == Approx(0.4 * 4.0 / 3.0 * 1.25 * std::sqrt(R_eff) * std::pow(delta0, 2.5)).epsilon(1e-14));
    for (double delta : {1e-6, 1e-4, 1e-3, 1e-2, 5e-2}) {
        const double h = delta * 1e-4;
        const double dV = (law.evaluate(delta + h, R_eff).energy - law.evaluate(delta - h, R_eff).energy) / (2 * h);
        const double dF = (law.evaluate(delta + h, R_eff).force - law.evaluate(delta - h, R_eff).force) / (2 * h);
        // V(r) with r = sigma - delta: F = -dV/dr = dV/d delta.
        CHECK(law.evaluate(delta, R_eff).force == Approx(dV).epsilon(1e-7));
        CHECK(law.evaluate(delta, R_eff).stiffness == Approx(dF).epsilon(1e-7));
    }
}

namespace {
struct Pair {
    Particles p;
    PeriodicBox box{10.0};
    ForceField<FrictionlessContact, PeriodicBox> ff{FrictionlessContact{HertzNormal{1.25}}, 0.1};
    Pair(const Vec3& xi, const Vec3& xj, double Ri = 0.5, double Rj = 0.409) {
        p.add(xi, Ri, 1.0, 0);
        p.add(xj, Rj, 0.7, 1);
        ff.update(p, box);
    }
    double energy() {
        ff.list().invalidate();
        ff.update(p, box);
        return ff.compute(p, box, 0).energy;
    }
};
}  // namespace

TEST_CASE("Pair forces: F = -grad E, F_ij = -F_ji, zero beyond contact") {
    Pair s(Vec3(5.0, 5.0, 5.0), Vec3(5.5, 5.6, 5.3));
    const auto t = s.ff.compute(s.p, s.box, 0);
    REQUIRE(t.contacts == 1);
    CHECK((s.p.f[0] + s.p.f[1]).norm() <= 1e-16 * s.p.f[0].norm());
    for (int d = 0; d < 3; ++d) {
        const double h = 1e-6;
        const Vec3 x0 = s.p.x[0];
        s.p.x[0][d] = x0[d] + h;
        const double ep = s.energy();
        s.p.x[0][d] = x0[d] - h;
        const double em = s.energy();
        s.p.x[0] = x0;
        s.energy();
        CHECK(s.p.f[0][d] == Approx(-(ep - em) / (2 * h)).epsilon(1e-7));
    }
    Pair apart(Vec3(5, 5, 5), Vec3(5.0 + 0.909 + 1e-12, 5, 5));
    const auto t2 = apart.ff.compute(apart.p, apart.box, 0);
    CHECK(t2.contacts == 0);
    CHECK(t2.energy == 0.0);
    CHECK(apart.p.f[0].norm() == 0.0);
}

TEST_CASE("Pair Hessian block against numerical derivatives of the force") {
    const HertzNormal law{1.25};
    const double Ri = 0.5, Rj = 0.409;
    const Vec3 dr0(0.5, 0.6, 0.3);
    auto force_on_i = [&](const Vec3& dr) {
        const double r = dr.norm();
        const auto c = law.evaluate(Ri + Rj - r, effective_radius(Ri, Rj));
        return Vec3(c.force * dr / r);
    };
    const double r = dr0.norm();
    const auto c = law.evaluate(Ri + Rj - r, effective_radius(Ri, Rj));
    const Mat3 k = HertzNormal::stiffness_block(c, dr0 / r, r);
    // d F_i / d x_i = -d^2 V / dx_i^2 = -k_ij.
    for (int d = 0; d < 3; ++d) {
        const double h = 1e-7;
        Vec3 e = Vec3::Zero();
        e[d] = h;
        const Vec3 col = (force_on_i(dr0 + e) - force_on_i(dr0 - e)) / (2 * h);
        for (int a = 0; a < 3; ++a) CHECK(-col[a] == Approx(k(a, d)).margin(1e-8 * k.norm()).epsilon(1e-6));
    }
    CHECK((k - k.transpose()).norm() <= 1e-15 * k.norm());
}
