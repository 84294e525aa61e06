// Conservation laws of the time integration: total momentum (all models), NVE energy (frictionless).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"
#include "edwards/protocol/Prepare.hpp"

using namespace edwards;

namespace {

const ReducedElastic elastic(0.2);
constexpr double pressure_Pa = 10e6;

/// A frictionless jammed packing of 64 spheres at 10 MPa, prepared once per process.
const PreparedPacking& jammed_packing() {
    static const PreparedPacking packing = [] {
        PrepareConfig cfg;
        cfg.n = 64;
        cfg.pressures_Pa = {pressure_Pa};
        cfg.seed = 3;
        auto out = run_prepare(cfg);
        REQUIRE(out.size() == 1);
        REQUIRE(out[0].report.converged);
        return out[0];
    }();
    return packing;
}

/// 4% of the Hertz contact time at 10 MPa (the production step).
double production_dt() {
    const double P = pressure_Pa / Material{}.shear_modulus;
    return 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), elastic.E_star);
}

double sum_abs_momentum(const Particles& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i) s += p.mass[i] * p.v[i].norm();
    return s;
}

/// Run `steps` Verlet steps from the jammed packing with random velocities (and spins for
/// frictional models) of scale v0, not centred, and return the worst |P(t) - P(0)| / sum |m v|.
template <class Model>
double worst_momentum_error(const Model& model, double v0, long steps) {
    Particles p = jammed_packing().particles;
    PeriodicBox box = jammed_packing().box;
    Random rng(99);
    for (auto& v : p.v) v = v0 * Vec3(rng.normal(), rng.normal(), rng.normal());
    if constexpr (Model::needs_rotation) {
        p.enable_rotation();
        for (std::size_t i = 0; i < p.size(); ++i)
            p.omega[i] = v0 / p.radius[i] * Vec3(rng.normal(), rng.normal(), rng.normal());
    }
    ForceField<Model, PeriodicBox> ff(model, 0.1);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    const Vec3 P0 = p.momentum();
    const double dt = production_dt();
    double worst = 0;
    for (long k = 1; k <= steps; ++k) {
        verlet_step(p, box, ff, dt);
        if (k % 50 == 0) worst = std::max(worst, (p.momentum() - P0).norm() / sum_abs_momentum(p));
    }
    return worst;
}

}  // namespace

TEST_CASE("Total momentum is conserved to round-off by every contact model") {
    // Pair forces are applied as +F and -F, so momentum changes only by the rounding of the
    // per-particle force sums: 1e-12 of sum |m v| over 1e4 steps at v0 = 1e-3 (a velocity
    // comparable to sqrt(f delta / m) of the contacts, so contacts open, close and slide).
    const double gamma = damping_from_restitution(0.5);
    const HertzNormal hertz{elastic.E_star};
    const MindlinTangential mindlin{elastic.G_star, 0.3};
    const long steps = 10000;
    const double v0 = 1e-3;
    {
        const double e = worst_momentum_error(FrictionlessContact{hertz}, v0, steps);
        INFO("frictionless: " << e);
        CHECK(e < 1e-12);
    }
    {
        const double e = worst_momentum_error(DampedContact{hertz, ViscousDamping{gamma, gamma}}, v0, steps);
        INFO("damped: " << e);
        CHECK(e < 1e-12);
    }
    {
        const double e =
            worst_momentum_error(UndampedFrictionalContact{hertz, NoDamping{}, mindlin}, v0, steps);
        INFO("undamped frictional: " << e);
        CHECK(e < 1e-12);
    }
    {
        const double e =
            worst_momentum_error(FrictionalContact{hertz, ViscousDamping{gamma, gamma}, mindlin}, v0, steps);
        INFO("frictional: " << e);
        CHECK(e < 1e-12);
    }
}

TEST_CASE("NVE: a frictionless jammed packing conserves energy without secular drift") {
    // 64 spheres at 10 MPa, random velocities with kinetic energy K0 = 1% of the elastic
    // energy (a few weak contacts open and close), 1e5 steps at dt = 4% of the contact time.
    Particles p = jammed_packing().particles;
    PeriodicBox box = jammed_packing().box;
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{HertzNormal{elastic.E_star}}, 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    const double elastic_energy = t.energy;
    Random rng(7);
    for (auto& v : p.v) v = Vec3(rng.normal(), rng.normal(), rng.normal());
    double M = 0;
    for (double m : p.mass) M += m;
    const Vec3 v_cm = p.momentum() / M;
    for (auto& v : p.v) v -= v_cm;
    const double scale = std::sqrt(1e-2 * elastic_energy / p.kinetic_energy());
    for (auto& v : p.v) v *= scale;
    const double K0 = p.kinetic_energy();
    const double E0 = K0 + t.energy;

    const double dt = production_dt();
    const long steps = 100000, every = 10;
    std::vector<double> time, dE;
    time.reserve(steps / every);
    dE.reserve(steps / every);
    for (long k = 1; k <= steps; ++k) {
        t = verlet_step(p, box, ff, dt);
        if (k % every == 0) {
            time.push_back(k * dt);
            dE.push_back(p.kinetic_energy() + t.energy - E0);
        }
    }
    // Least-squares line dE = a + b t.
    const double n = static_cast<double>(time.size());
    double st = 0, se = 0, stt = 0, ste = 0;
    for (std::size_t i = 0; i < time.size(); ++i) {
        st += time[i];
        se += dE[i];
        stt += time[i] * time[i];
        ste += time[i] * dE[i];
    }
    const double b = (n * ste - st * se) / (n * stt - st * st);
    const double a = (se - b * st) / n;
    double worst = 0;
    for (std::size_t i = 0; i < time.size(); ++i) worst = std::max(worst, std::abs(dE[i] - a - b * time[i]));
    const double drift = b * steps * dt;
    INFO("K0 = " << K0 << ", drift over the run / K0 = " << drift / K0
                 << ", max |E - fit| / K0 = " << worst / K0);
    // Drift: 5e-4 K0. Measured -6.3e-5 K0 here (-1.3e-4 .. 3e-5 for other packings and seeds):
    // the slope of a line fitted to slow fluctuations, not a trend, since over 2e5 steps the
    // same run gives +3.3e-5 K0. A real drift (a force that is not -grad E, a velocity
    // dependence) would grow linearly with the run.
    CHECK(std::abs(drift) < 5e-4 * K0);
    // Fluctuations: velocity Verlet conserves a shadow energy that differs from E by
    // ~(omega dt)^2 / 4 of the vibrational energy (K0); with omega = pi / t_c that is
    // (0.04 pi)^2 / 4 = 4e-3. Measured 1.3e-3 K0 (it scales as dt^2: 3.6e-4 at dt = 2%).
    CHECK(worst < (0.04 * std::numbers::pi) * (0.04 * std::numbers::pi) / 4 * K0);
}
