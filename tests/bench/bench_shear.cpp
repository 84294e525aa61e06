// Benchmark: atom-steps/s under Lees-Edwards shear vs LAMMPS, and the wall time to a 10% T_eff.
#include <cmath>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::bench {

namespace {

template <class Model>
double time_shear(Particles p, const PeriodicBox& box0, const Model& model, double rate, double dt, long steps) {
    if constexpr (Model::needs_rotation) p.enable_rotation();
    LeesEdwardsBox box(box0.lengths(), rate);
    ForceField<Model, LeesEdwardsBox> ff(model, 0.1);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    for (int k = 0; k < 2000; ++k) sllod_step(p, box, ff, dt, false);  // leave the affine start
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) sllod_step(p, box, ff, dt, false);
    return double(steps) * p.size() / seconds_since(t0);
}

void run(double I, long steps, bool lammps, int cpu, double teff_strain) {
    pin_to_cpu(cpu);
    const Material mat;
    const Units u(mat);
    const ReducedElastic el(mat.poisson_ratio);
    const double P = 10e6 / u.stress;
    const double dt = 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
    const double rate = I * std::sqrt(P);
    const double gamma = damping_from_restitution(0.5);
    Particles p;
    PeriodicBox box(1.0);
    jammed_packing(1000, 1, 10e6, 7, p, box);
    const double a = time_shear(p, box, DampedContact{HertzNormal{el.E_star}, ViscousDamping{gamma, 0.0}}, rate, dt, steps);
    const double b = time_shear(p, box,
                                FrictionalContact{HertzNormal{el.E_star}, ViscousDamping{gamma, gamma},
                                                  MindlinTangential{el.G_star, 0.3}},
                                rate, dt, steps);
    double la = NAN, lb = NAN;
    if (lammps) {
        const auto data = std::filesystem::temp_directory_path() / "edwards_bench_shear.data";
        write_lammps_data(data, to_si(p, box, u));
        const std::string c = cpu >= 0 ? std::to_string(cpu) : "";
        const std::string erate = fmt::format("{:.17g}", rate / u.time());
        setenv("LAMMPS_WARMUP", "2000", 1);
        auto ra = run_lammps(data, "frictionless", dt * u.time(), 0.1 * u.length, steps, c, erate);
        auto rb = run_lammps(data, "frictional", dt * u.time(), 0.1 * u.length, steps, c, erate);
        if (ra) la = (*ra)["atom_steps_per_second"];
        if (rb) lb = (*rb)["atom_steps_per_second"];
    }
    fmt::print("shear at I = {:g} (rate {:.4g}/t0 = {:.4g}/s), N = 1000 at 10 MPa, dt = {:.4g} s, skin 0.1 d_L, "
               "{} steps after 2000 warm-up\n", I, rate, rate / u.time(), dt * u.time(), steps);
    fmt::print("{:>13} {:>14} {:>14} {:>8}\n", "model", "atom-steps/s", "LAMMPS a-s/s", "ratio");
    fmt::print("{:>13} {:>14.4g} {:>14.4g} {:>8.2f}\n", "frictionless", a, la, a / la);
    fmt::print("{:>13} {:>14.4g} {:>14.4g} {:>8.2f}\n", "frictional", b, lb, b / lb);

    // Wall time to T_eff with 10% relative error (frictionless, N = 1000, 10 MPa): measure the
    // error reached after `teff_strain`, then project with error ~ 1/sqrt(strain).
    ShearConfig sc;
    sc.shear_rate = rate;
    sc.preshear_strain = 0.5;
    sc.equilibration_strain = 0.5;
    sc.measure_strain = teff_strain;
    sc.samples = 4000;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * P;
    sc.tracers = {t};
    const ShearRecord rec = run_shear(sc, p, box);
    TrajectorySet ts;
    ts.dt = rec.dt_sample;
    for (std::size_t id = 0; id < rec.z.size(); ++id)
        if (rec.tracer_set[id] == 0) {
            ts.z.push_back(rec.z[id]);
            ts.unit.push_back(0);  // one box: bootstrap over stretches of time
        }
    ResponseOptions ro;
    ro.time_blocks = 10;
    const ResponseEstimate e = estimate_response(ts, t.force, ro);
    const double rel = e.T_eff.error / e.T_eff.value;
    const double per_strain = rec.wall_seconds / (sc.preshear_strain + sc.equilibration_strain + teff_strain);
    const double strain_10 = teff_strain * std::pow(rel / 0.1, 2);
    fmt::print("T_eff = {:.4g} +- {:.2g} G d^3 after strain {:g} ({:.1f} s wall, relative error {:.1f}%)\n",
               e.T_eff.value, e.T_eff.error, teff_strain, rec.wall_seconds, 100 * rel);
    fmt::print("projected: 10% relative error at strain {:.3g}, wall time {:.0f} s on this machine (one thread)\n",
               strain_10, per_strain * (strain_10 + 1.0));
}

}  // namespace

void add_shear_benchmark(CLI::App& app) {
    auto* cmd = app.add_subcommand("shear", "Atom-steps/s under shear and the wall time to a 10% T_eff");
    static double I = 1e-2;
    static long steps = 20000;
    static bool lammps = false;
    static int cpu = 0;
    static double strain = 5.0;
    cmd->add_option("--inertial-number", I, "Inertial number of the shear");
    cmd->add_option("--steps", steps, "Timed steps");
    cmd->add_flag("--lammps", lammps, "Also time LAMMPS (fix deform xy erate, remap v)");
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: none)");
    cmd->add_option("--teff-strain", strain, "Measured strain for the T_eff error projection");
    cmd->callback([] { run(I, steps, lammps, cpu, strain); });
}

}  // namespace edwards::bench
