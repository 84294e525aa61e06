// Short frictionless shear: steady state, finite T_eff with an error bar, and linear response in F.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/analysis/Response.hpp"
#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Shear.hpp"

using namespace edwards;

namespace {
PreparedPacking packing(std::size_t n, std::uint64_t seed) {
    PrepareConfig c;
    c.n = n;
    c.pressures_Pa = {10e6};
    c.seed = seed;
    return run_prepare(c)[0];
}
TrajectorySet tracers(const ShearRecord& r, int set) {
    TrajectorySet ts;
    ts.dt = r.dt_sample;
    for (std::size_t id = 0; id < r.z.size(); ++id)
        if (r.tracer_set[id] == set) {
            ts.z.push_back(r.z[id]);
            ts.unit.push_back(0);  // one box: its tracers are resampled together
        }
    return ts;
}
// Bootstrap units: the box's run cut into 10 stretches of time (its tracers are not independent).
ResponseOptions blocks() {
    ResponseOptions o;
    o.time_blocks = 10;
    return o;
}
// Constant-volume shear at I = 1e-2 after short pre-shear and transient stages (the common set-up).
ShearConfig shear_at_I_1e2(double measure_strain, int samples) {
    ShearConfig c;
    const double P = 10e6 / c.material.shear_modulus;
    c.shear_rate = 1e-2 * std::sqrt(P);
    c.preshear_strain = 0.2;
    c.equilibration_strain = 0.3;
    c.measure_strain = measure_strain;
    c.samples = samples;
    return c;
}
}  // namespace

TEST_CASE("A short frictionless shear reaches a steady state and gives a finite T_eff with an error") {
    const PreparedPacking pk = packing(64, 3);
    ShearConfig c = shear_at_I_1e2(4.0, 1000);
    const double P = 10e6 / c.material.shear_modulus;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * P;
    c.tracers = {t};
    const ShearRecord r = run_shear(c, pk.particles, pk.box);
    // Steady state: the mean pressure of the two halves of the measurement agree within 15%
    // (fluctuations of a 64-grain system are large; a drifting, unjamming state would fail).
    const std::size_t K = r.pressure.size();
    double p1 = 0, p2 = 0;
    for (std::size_t k = 0; k < K / 2; ++k) p1 += r.pressure[k];
    for (std::size_t k = K / 2; k < K; ++k) p2 += r.pressure[k];
    p1 /= K / 2;
    p2 /= K - K / 2;
    CHECK(std::abs(p1 / p2 - 1) < 0.15);
    CHECK(p2 > 0.3 * P);  // still jammed
    // Total external force is zero: the centre of mass does not drift along z (round-off).
    double com0 = 0, com1 = 0, M = 0;
    for (std::size_t id = 0; id < r.z.size(); ++id) {
        com0 += r.mass[id] * r.z[id].front();
        com1 += r.mass[id] * r.z[id].back();
        M += r.mass[id];
    }
    CHECK(std::abs(com1 - com0) / M < 1e-10);
    const ResponseEstimate e = estimate_response(tracers(r, 0), t.force, blocks());
    INFO("T_eff = " << e.T_eff.value << " +- " << e.T_eff.error);
    CHECK(std::isfinite(e.T_eff.value));
    CHECK(e.T_eff.value > 0);
    CHECK(std::isfinite(e.T_eff.error));
    CHECK(e.T_eff.error > 0);
    CHECK(e.T_eff.error < e.T_eff.value);
}

TEST_CASE("Linear response: chi is independent of F for two small forces") {
    const PreparedPacking pk = packing(64, 5);
    ShearConfig c = shear_at_I_1e2(4.0, 1000);
    const double P = 10e6 / c.material.shear_modulus;
    // Two disjoint tracer sets in the same run, forces differing by a factor 2.
    TracerSet a, b;
    a.name = "weak";
    a.fraction = 0.5;
    a.force = 0.04 * P;
    b.name = "strong";
    b.fraction = 0.6;  // of the remaining half; the rest compensates the force
    b.force = 0.08 * P;
    c.tracers = {a, b};
    const ShearRecord r = run_shear(c, pk.particles, pk.box);
    const ResponseEstimate ea = estimate_response(tracers(r, 0), a.force, blocks());
    const ResponseEstimate eb = estimate_response(tracers(r, 1), b.force, blocks());
    const double diff = ea.chi.value - eb.chi.value;
    const double err = std::hypot(ea.chi.error, eb.chi.error);
    INFO("chi weak " << ea.chi.value << " +- " << ea.chi.error << ", strong " << eb.chi.value << " +- " << eb.chi.error);
    // Consistent within 3 sigma (a 0.3% false-alarm rate for Gaussian errors).
    CHECK(std::abs(diff) < 3 * err);
    CHECK(ea.chi.value > 0);
}

TEST_CASE("Inherent structures of sheared states: force balanced, jammed, below the sheared energy") {
    const PreparedPacking pk = packing(64, 5);
    ShearConfig c = shear_at_I_1e2(1.0, 200);
    c.quench_every = 40;
    c.quench_force_tol = 1e-8;
    const ShearRecord r = run_shear(c, pk.particles, pk.box);
    REQUIRE(r.quenched_energy.size() == 5);  // samples 0, 40, 80, 120, 160
    for (std::size_t q = 0; q < r.quenched_energy.size(); ++q) {
        const long k = r.quenched_sample[q];
        INFO("quench " << q << " at sample " << k << ": E_IS = " << r.quenched_energy[q]
                       << ", E = " << r.energy[k]);
        CHECK(k == 40 * static_cast<long>(q));
        CHECK(r.quenched_converged[q] == 1);
        // FIRE only descends the Hertz energy of the sheared state's configuration; the sheared state
        // carries the extra overlap that the flow (the dissipation) forces on it.
        CHECK(r.quenched_energy[q] < r.energy[k]);
        CHECK(r.quenched_energy[q] > 0);  // phi = 0.65 stays jammed
        CHECK(r.quenched_pressure[q] > 0);
    }
}

TEST_CASE("Shear at a given phi: the pre-shear alone is the full run's, and the constant-volume stages run at phi") {
    const PreparedPacking pk = packing(64, 5);
    ShearConfig c = shear_at_I_1e2(0.5, 200);
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * 10e6 / c.material.shear_modulus;
    c.tracers = {t};
    const ShearRecord pre = run_preshear(c, pk.particles, pk.box);
    const ShearRecord own = run_shear(c, pk.particles, pk.box);  // stays at the pre-sheared volume
    CHECK(pre.phi == own.phi);                                     // bitwise: the same stage
    CHECK(pre.preshear_pressure_end == own.preshear_pressure_end);
    CHECK(pre.t.empty());  // no measurement
    c.phi = pre.phi + 0.004;
    const ShearRecord denser = run_shear(c, pk.particles, pk.box);
    CHECK(denser.phi == Approx(c.phi).epsilon(1e-12));
    CHECK(denser.preshear_pressure_end == own.preshear_pressure_end);
    CHECK(denser.volume == Approx(own.volume * pre.phi / c.phi).epsilon(1e-12));
    CHECK(denser.steps == own.steps);  // the ramp runs inside the transient
    // Denser is stiffer: Hertz gives P ~ (phi - phi_J)^(3/2), and at 10 MPa phi - phi_J is about 0.01
    // (the prepare table: 0.6408 at 1 MPa, 0.6496 at 10), so +0.004 predicts about 1.6x; 1.3 leaves
    // room for the fluctuations of 64 grains.
    double P_own = 0, P_denser = 0;
    for (double x : own.pressure) P_own += x / own.pressure.size();
    for (double x : denser.pressure) P_denser += x / denser.pressure.size();
    INFO("P " << P_own << " -> " << P_denser << " at phi " << own.phi << " -> " << denser.phi);
    CHECK(P_denser > 1.3 * P_own);
    c.phi = 1.5;
    CHECK_THROWS_AS(run_shear(c, pk.particles, pk.box), InputError);
    c.phi = pre.phi;
    c.equilibration_strain = 0;  // no transient to ramp the volume in
    CHECK_THROWS_AS(run_shear(c, pk.particles, pk.box), InputError);
}

TEST_CASE("ShearRun::extend continues the measurement bitwise as one longer run (frictional, with frames and "
          "quenches)") {
    const PreparedPacking pk = packing(64, 5);
    // measure_strain far below one sample's strain: one step per sample, so `samples` alone sets the
    // measurement and 100 + 100 samples must equal 200 in one loop.
    ShearConfig c = shear_at_I_1e2(1e-9, 200);
    c.frictional = true;
    c.preshear_strain = 0.05;
    c.equilibration_strain = 0.05;
    c.trajectory_every = 30;
    c.quench_every = 70;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * 10e6 / c.material.shear_modulus;
    c.tracers = {t};
    const ShearRecord whole = run_shear(c, pk.particles, pk.box);
    c.samples = 100;
    ShearRun run(c, pk.particles, pk.box);
    CHECK(run.record().t.size() == 100);
    const long steps_before = run.record().steps;
    run.extend(60);
    run.extend(40);
    CHECK(run.record().steps == steps_before + 100);  // one step per sample
    const ShearRecord parts = run.take_record();
    REQUIRE(parts.t.size() == whole.t.size());
    CHECK(parts.steps == whole.steps);
    // Bitwise: every series, frame, quench and the end state.
    CHECK(parts.t == whole.t);
    CHECK(parts.energy == whole.energy);
    CHECK(parts.pressure == whole.pressure);
    CHECK(parts.shear_stress == whole.shear_stress);
    CHECK(parts.strain == whole.strain);
    CHECK(parts.z == whole.z);
    CHECK(parts.T_k == whole.T_k);
    CHECK(parts.frame_step == whole.frame_step);
    CHECK(parts.frame_x == whole.frame_x);
    CHECK(parts.frame_image == whole.frame_image);
    CHECK(parts.quenched_energy == whole.quenched_energy);
    CHECK(parts.quenched_sample == whole.quenched_sample);
    CHECK(parts.end_x == whole.end_x);
    CHECK(parts.end_v == whole.end_v);
    CHECK(parts.end_box == whole.end_box);
    CHECK(whole.frame_x.size() == 7);      // samples 0, 30, ..., 180: the frames cross the block boundaries
    CHECK(whole.quenched_energy.size() == 3);  // samples 0, 70, 140
    CHECK_THROWS_AS(ShearRun(c, pk.particles, pk.box).extend(0), InputError);
}

TEST_CASE("A shear pays only for what it asks: no quench_every, no FIRE; no output keys, no frames; no sample, "
          "no virial") {
    const PreparedPacking pk = packing(64, 5);
    ShearConfig c = shear_at_I_1e2(0.2, 100);
    c.preshear_strain = 0.05;
    c.equilibration_strain = 0.05;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * 10e6 / c.material.shear_modulus;
    c.tracers = {t};
    const ShearRecord plain = run_shear(c, pk.particles, pk.box);
    CHECK(plain.quench_iterations == 0);  // FIRE runs only in quench_copy, which counts its iterations
    CHECK(plain.quenched_energy.empty());
    CHECK(plain.frame_x.empty());  // trajectory_every = 0 and xyz_every = 0: no frames kept
    CHECK(plain.frame_image.empty());
    CHECK(plain.xyz_x.empty());
    c.quench_every = 50;
    c.trajectory_every = 50;
    const ShearRecord asked = run_shear(c, pk.particles, pk.box);
    CHECK(asked.quenched_energy.size() == 2);  // samples 0 and 50
    CHECK(asked.quench_iterations > 0);        // the counter sees FIRE when it runs
    CHECK(asked.frame_x.size() == 2);
    // The quenches and frames are copies: the sheared series are bitwise those of the plain run.
    CHECK(asked.energy == plain.energy);
    CHECK(asked.z == plain.z);

    // The virial (9 products per contact) only on steps that record a sample (sllod_step's observe).
    Particles p = pk.particles;
    LeesEdwardsBox box(pk.box.lengths(), c.shear_rate);
    ForceField<DampedContact, LeesEdwardsBox> ff(DampedContact{HertzNormal{ReducedElastic(0.2).E_star},
                                                               ViscousDamping{0.2, 0.0}},
                                                 0.1);
    ff.update(p, box);
    const ForceTotals off = sllod_step(p, box, ff, plain.dt, false);
    CHECK(off.contacts > 0);
    CHECK(off.energy > 0);
    CHECK(off.virial.isZero(0.0));  // not computed: exactly zero
    const ForceTotals on = sllod_step(p, box, ff, plain.dt, true);
    CHECK(on.virial.trace() > 0);
    CHECK(ff.history().empty());  // a frictionless model keeps no tangential history
}

TEST_CASE("ShearConfig::z_tracers_only keeps the tracers' z series, the same bits, and no other's") {
    const PreparedPacking pk = packing(64, 7);
    ShearConfig c = shear_at_I_1e2(1e-9, 60);  // one step per sample, as above
    c.preshear_strain = 0.05;
    c.equilibration_strain = 0.05;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * 10e6 / c.material.shear_modulus;
    c.tracers = {t};
    const ShearRecord all = run_shear(c, pk.particles, pk.box);
    c.z_tracers_only = true;
    c.samples = 40;
    ShearRun run(c, pk.particles, pk.box);
    run.extend(20);  // the series grow past the first block's reservation
    const ShearRecord some = run.take_record();
    REQUIRE(some.z.size() == all.z.size());
    std::size_t n_tracers = 0;
    for (std::size_t id = 0; id < all.z.size(); ++id) {
        REQUIRE(all.z[id].size() == 60);
        if (all.tracer_set[id] >= 0) {
            ++n_tracers;
            CHECK(some.z[id] == all.z[id]);
        } else {
            CHECK(some.z[id].empty());
            CHECK(some.z[id].capacity() == 0);  // nothing reserved for it either
        }
    }
    CHECK(n_tracers == 32);
    CHECK(some.energy == all.energy);
    CHECK(some.end_x == all.end_x);
}
