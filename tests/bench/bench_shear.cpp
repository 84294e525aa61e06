// Benchmark: atom-steps/s under Lees-Edwards shear vs LAMMPS, and the wall time to a 10% T_eff.
#include <cmath>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::bench {

namespace {

template <class Model>
double time_shear(Particles p, const PeriodicBox& box0, const Model& model, double rate, double dt, long steps,
                  int threads) {
    const SystemThreadsScope scope(threads);
    if constexpr (Model::needs_rotation) p.enable_rotation();
    LeesEdwardsBox box(box0.lengths(), rate);
    ForceField<Model, LeesEdwardsBox> ff(model, 0.1);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    for (long k = 0; k < std::min(2000L, steps); ++k) sllod_step(p, box, ff, dt, false);  // leave the affine start
    // The thread CPU clock (--cpu-clock) counts the calling thread only: the threaded runs use the wall clock.
    const bool wall = threads > 1 || !cpu_clock();
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = now_seconds();
    for (long k = 0; k < steps; ++k) sllod_step(p, box, ff, dt, false);
    return double(steps) * p.size() / (wall ? seconds_since(w0) : now_seconds() - c0);
}

void run(double I, const std::vector<long>& sizes, double atom_steps, bool lammps, int cpu, int threads,
         double teff_strain) {
    if (threads <= 1) pin_to_cpu(cpu);
    const Material mat;
    const Units u(mat);
    const ReducedElastic el(mat.poisson_ratio);
    const double P = 10e6 / u.stress;
    const double dt = 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
    const double rate = I * std::sqrt(P);
    const double gamma = damping_from_restitution(0.5);
    const DampedContact frictionless{HertzNormal{el.E_star}, ViscousDamping{gamma, 0.0}};
    const FrictionalContact frictional{HertzNormal{el.E_star}, ViscousDamping{gamma, gamma},
                                       MindlinTangential{el.G_star, 0.3}};
    Particles p;
    PeriodicBox box(1.0);
    jammed_packing(1000, 1, 10e6, 7, p, box);
    fmt::print("shear at I = {:g} (rate {:.4g}/t0 = {:.4g}/s), tilings of a 1000-sphere packing at 10 MPa, dt = {:.4g} s, "
               "skin 0.1 d_L, min(steps, 2000) warm-up steps{}, {} time\n",
               I, rate, rate / u.time(), dt * u.time(), threads <= 1 && cpu >= 0 ? fmt::format(", cpu {}", cpu) : "",
               cpu_clock() ? "thread CPU" : "wall");
    fmt::print("{:>8} {:>13} {:>7} {:>14} {:>14} {:>8} {:>16} {:>9}\n", "N", "model", "steps", "atom-steps/s",
               "LAMMPS a-s/s", "ratio", fmt::format("{} threads a-s/s", threads), "speed-up");
    for (long n : sizes) {
        const int tiles = std::max(1, static_cast<int>(std::lround(std::cbrt(n / 1000.0))));
        Particles pt;
        PeriodicBox bt(1.0);
        tile_packing(p, box, tiles, pt, bt);
        const long steps = std::max(20L, static_cast<long>(atom_steps / pt.size()));
        const double a = time_shear(pt, bt, frictionless, rate, dt, steps, 1);
        const double b = time_shear(pt, bt, frictional, rate, dt, steps, 1);
        const double at = threads > 1 ? time_shear(pt, bt, frictionless, rate, dt, steps, threads) : NAN;
        const double btt = threads > 1 ? time_shear(pt, bt, frictional, rate, dt, steps, threads) : NAN;
        double la = NAN, lb = NAN;
        if (lammps) {
            const auto data = std::filesystem::temp_directory_path() / fmt::format("edwards_bench_shear_{}.data", pt.size());
            write_lammps_data(data, to_si(pt, bt, u));
            const std::string c = threads <= 1 && cpu >= 0 ? std::to_string(cpu) : "";
            const std::string erate = fmt::format("{:.17g}", rate / u.time());
            setenv("LAMMPS_WARMUP", std::to_string(std::min(2000L, steps)).c_str(), 1);
            auto ra = run_lammps(data, "frictionless", dt * u.time(), 0.1 * u.length, steps, c, erate);
            auto rb = run_lammps(data, "frictional", dt * u.time(), 0.1 * u.length, steps, c, erate);
            if (ra) la = (*ra)["atom_steps_per_second"];
            if (rb) lb = (*rb)["atom_steps_per_second"];
        }
        fmt::print("{:>8} {:>13} {:>7} {:>14.4g} {:>14.4g} {:>8.2f} {:>16.4g} {:>9.2f}\n", pt.size(), "frictionless", steps,
                   a, la, a / la, at, at / a);
        fmt::print("{:>8} {:>13} {:>7} {:>14.4g} {:>14.4g} {:>8.2f} {:>16.4g} {:>9.2f}\n", pt.size(), "frictional", steps, b,
                   lb, b / lb, btt, btt / b);
        std::fflush(stdout);
    }
    if (!(teff_strain > 0)) return;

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
    static std::vector<long> sizes{1000};
    static double atom_steps = 2e7;
    static int threads = 1;
    static bool lammps = false;
    static int cpu = 0;
    static double strain = 5.0;
    cmd->add_option("--inertial-number", I, "Inertial number of the shear");
    cmd->add_option("--sizes", sizes, "System sizes (tilings of a 1000-sphere packing)");
    cmd->add_option("--atom-steps", atom_steps, "Atom-steps per timing (steps = this / N, at least 20)");
    cmd->add_option("--threads", threads, "Also time the step on this many system threads (speed-up column)");
    cmd->add_flag("--lammps", lammps, "Also time LAMMPS (fix deform xy erate, remap v)");
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: none)");
    cmd->add_option("--teff-strain", strain, "Measured strain for the T_eff error projection (0: skip it)");
    static bool thread_clock = false;
    cmd->add_flag("--cpu-clock", thread_clock,
                  "Time the one-thread runs with the thread's CPU time instead of the wall clock");
    cmd->callback([] {
        set_cpu_clock(thread_clock);
        run(I, sizes, atom_steps, lammps, cpu, threads, strain);
    });
}

}  // namespace edwards::bench
