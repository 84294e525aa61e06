// BAOAB Langevin: exact configurational sampling of a harmonic oscillator at any stable step, the known
// kinetic bias, Verlet limit, reproducibility; the ziggurat normal generator.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "edwards/analysis/SeriesError.hpp"
#include "edwards/integrate/Langevin.hpp"
#include "edwards/integrate/LangevinNoise.hpp"

using namespace edwards;

namespace {

Particles one_particle(double mass) {
    Particles p;
    p.add(Vec3::Zero(), 0.5, mass, 0);
    return p;
}

struct Moments {
    SeriesError x2, v2;
};

/// 3-D isotropic oscillator U = k |x|^2 / 2 sampled by BAOAB; <x_d^2> and <v_d^2> over all components.
Moments harmonic(double k, double m, double T, double gamma, double dt, long steps, std::uint64_t seed) {
    Particles p = one_particle(m);
    LangevinBAOAB baoab(gamma, seed);
    auto force = [k](Particles& q) {
        q.f[0] = -k * q.x[0];
        return 0;
    };
    force(p);
    std::vector<double> x2, v2;
    for (long s = 0; s < steps; ++s) {
        baoab.step(p, dt, T, force);
        x2.push_back(p.x[0].squaredNorm() / 3);
        v2.push_back(p.v[0].squaredNorm() / 3);
    }
    return {blocked_error(x2), blocked_error(v2)};
}

}  // namespace

TEST_CASE("NormalGenerator: moments and tail of the standard normal") {
    NormalGenerator g(42);
    const long n = 2'000'000;
    double s1 = 0, s2 = 0, s4 = 0;
    long beyond1 = 0, tail = 0;
    for (long i = 0; i < n; ++i) {
        const double x = g();
        s1 += x;
        s2 += x * x;
        s4 += x * x * x * x;
        beyond1 += std::abs(x) > 1.0;
        tail += std::abs(x) > 3.442619855899;  // the ziggurat's tail region
    }
    const double sn = std::sqrt(double(n));
    CHECK(std::abs(s1 / n) < 4.0 / sn);
    CHECK(std::abs(s2 / n - 1) < 4.0 * std::sqrt(2.0) / sn);
    CHECK(std::abs(s4 / n - 3) < 4.0 * std::sqrt(96.0) / sn);
    const double p1 = std::erfc(1.0 / std::sqrt(2.0)), pt = std::erfc(3.442619855899 / std::sqrt(2.0));
    CHECK(std::abs(double(beyond1) / n - p1) < 4.0 * std::sqrt(p1 * (1 - p1) / n));
    CHECK(std::abs(double(tail) / n - pt) < 4.0 * std::sqrt(pt / n));
}

TEST_CASE("NormalGenerator: a seed fixes the stream; the state restores it bitwise") {
    NormalGenerator a(7), b(7), c(8);
    for (int i = 0; i < 1000; ++i) a();
    for (int i = 0; i < 1000; ++i) b();
    const auto st = a.state();
    const double x = a(), y = b();
    CHECK(x == y);  // bitwise, on purpose
    CHECK(c() != NormalGenerator(7)());
    a.set_state(st);
    CHECK(a() == x);
}

TEST_CASE("BAOAB: configurational variance of a harmonic oscillator is exact at omega dt = 1") {
    // BAOAB samples x exactly for harmonic forces at any stable step (Leimkuhler and Matthews 2013);
    // its full-step velocities carry the factor 1 - (omega dt)^2 / 4.
    const double k = 3.0, m = 2.0, T = 0.7, omega = std::sqrt(k / m);
    const double dt = 1.0 / omega;
    const Moments mo = harmonic(k, m, T, omega, dt, 200000, 1);
    INFO("<x^2> k / T = " << mo.x2.mean * k / T << " +- " << mo.x2.error * k / T
                          << ", <v^2> m / T = " << mo.v2.mean * m / T << " +- " << mo.v2.error * m / T);
    CHECK(std::abs(mo.x2.mean - T / k) < 4 * mo.x2.error);
    CHECK(mo.x2.error < 0.01 * T / k);
    const double v2_expected = T / m * (1 - 0.25 * omega * dt * omega * dt);
    CHECK(std::abs(mo.v2.mean - v2_expected) < 4 * mo.v2.error);
}

TEST_CASE("BAOAB: small steps give the exact kinetic temperature too") {
    const double k = 3.0, m = 2.0, T = 0.7, omega = std::sqrt(k / m);
    const double dt = 0.05 / omega;
    const Moments mo = harmonic(k, m, T, 2 * omega, dt, 400000, 2);
    CHECK(std::abs(mo.v2.mean - T / m) < 4 * mo.v2.error + 1e-3 * T / m);
    CHECK(std::abs(mo.x2.mean - T / k) < 4 * mo.x2.error);
}

TEST_CASE("BAOAB: gamma = 0 is velocity Verlet (energy conserved to O(dt^2)); T = 0 damps") {
    const double k = 1.0, m = 1.0;
    Particles p = one_particle(m);
    p.x[0] = Vec3(1, 0, 0);
    auto force = [k](Particles& q) {
        q.f[0] = -k * q.x[0];
        return 0;
    };
    force(p);
    LangevinBAOAB verlet(0.0, 3);
    double worst = 0;
    for (int s = 0; s < 10000; ++s) {
        verlet.step(p, 0.01, 5.0, force);  // the temperature is irrelevant without friction
        worst =
            std::max(worst, std::abs(0.5 * m * p.v[0].squaredNorm() + 0.5 * k * p.x[0].squaredNorm() - 0.5));
    }
    CHECK(worst < 1e-4);
    LangevinBAOAB damped(1.0, 3);
    for (int s = 0; s < 5000; ++s) damped.step(p, 0.01, 0.0, force);
    CHECK(p.x[0].norm() < 1e-8);
    CHECK_THROWS_AS(LangevinBAOAB(-1.0, 1), InputError);
}

TEST_CASE("BAOAB: the same seed gives the same trajectory bitwise") {
    auto run = [](std::uint64_t seed) {
        Particles p = one_particle(1.0);
        LangevinBAOAB b(0.5, seed);
        auto force = [](Particles& q) {
            q.f[0] = -q.x[0] * q.x[0].squaredNorm();
            return 0;
        };
        force(p);
        for (int s = 0; s < 1000; ++s) b.step(p, 0.05, 0.3, force);
        return p.x[0];
    };
    CHECK(run(5) == run(5));
    CHECK(run(5) != run(6));
}
