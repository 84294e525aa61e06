// Benchmark: what each optional effect of a shear scene costs, in one run: a plain shear, then the
// same shear with one option switched on at a time, interleaved over rounds (issue 14, item 6).
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::bench {

namespace {

/// One row of the table: a name, what it switches on, and the change to the plain configuration.
struct Variant {
    std::string name, what;
    std::function<void(ShearConfig&)> apply;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void run(std::size_t n, double I, double strain, int rounds, int cpu) {
    pin_to_cpu(cpu);
    const Material mat;
    const Units u(mat);
    const double P_Pa = 10e6;
    Particles p;
    PeriodicBox box(1.0);
    jammed_packing(n, 1, P_Pa, 7, p, box);

    // The plain shear: measurement only (no pre-shear, no transient: those are the same in every
    // row), frictionless, no tracers, no quenches, no frames; every sphere's z series (the default).
    ShearConfig plain;
    plain.pressure_Pa = P_Pa;
    plain.shear_rate = I * std::sqrt(P_Pa / u.stress);
    plain.preshear_strain = 0;
    plain.equilibration_strain = 0;
    plain.measure_strain = strain;
    plain.samples = std::max(20, static_cast<int>(std::lround(200 * strain)));  // the scenes' 200 per strain
    TracerSet half;
    half.name = "half";
    half.fraction = 0.5;
    half.force = 0.05 * P_Pa / u.stress;
    const std::vector<Variant> variants{
        {"plain", "frictionless, nothing optional", [](ShearConfig&) {}},
        {"tracers", "a constant force on half the spheres (shear.tracers)", [&](ShearConfig& c) { c.tracers = {half}; }},
        {"tracers, z of tracers only", "... and only their z series kept (shear.z_series = \"tracers\")",
         [&](ShearConfig& c) {
             c.tracers = {half};
             c.z_tracers_only = true;
         }},
        {"quenches", "FIRE to force balance every 20 samples (shear.quench_every = 20)",
         [](ShearConfig& c) { c.quench_every = 20; }},
        {"H5MD frames", "positions and velocities kept every 20 samples (output.trajectory_every = 20; writing them is the output stage, not timed)",
         [](ShearConfig& c) { c.trajectory_every = 20; }},
        {"XYZ frames", "extended XYZ frames kept every 20 samples (output.xyz_every = 20; not written here)",
         [](ShearConfig& c) { c.xyz_every = 20; }},
        {"friction", "Hertz-Mindlin with history, mu = 0.3 (shear.frictional)", [](ShearConfig& c) { c.frictional = true; }},
    };

    fmt::print("shear options: N = {}, 10 MPa, I = {:g}, measured strain {:g} ({} samples), no pre-shear; "
               "{} rounds, the rows interleaved in each; {} time{}\n",
               p.size(), I, strain, plain.samples, rounds, cpu_clock() ? "thread CPU" : "wall",
               cpu >= 0 ? fmt::format(", cpu {}", cpu) : "");
    std::vector<std::vector<double>> sec(variants.size());
    std::vector<long> steps(variants.size()), fire(variants.size());
    for (int r = 0; r < rounds; ++r)
        for (std::size_t v = 0; v < variants.size(); ++v) {
            ShearConfig c = plain;
            variants[v].apply(c);
            const double t0 = now_seconds();
            const ShearRecord rec = run_shear(c, p, box);
            sec[v].push_back(now_seconds() - t0);
            steps[v] = rec.steps;
            fire[v] = rec.quench_iterations;
        }
    fmt::print("{:<28} {:>7} {:>10} {:>9} {:>15} {:>12}  {}\n", "row", "steps", "seconds", "x plain",
               "x plain range", "FIRE iter.", "what it switches on");
    const double base = median(sec[0]);
    for (std::size_t v = 0; v < variants.size(); ++v) {
        std::vector<double> ratio;
        for (int r = 0; r < rounds; ++r) ratio.push_back(sec[v][r] / sec[0][r]);  // within a round
        const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
        fmt::print("{:<28} {:>7} {:>10.3f} {:>9.3f} {:>7.3f}-{:<7.3f} {:>12}  {}\n", variants[v].name, steps[v],
                   median(sec[v]), median(sec[v]) / base, *lo, *hi, fire[v], variants[v].what);
    }
}

}  // namespace

void add_options_benchmark(CLI::App& app) {
    auto* cmd = app.add_subcommand("options", "What each optional effect of a shear costs, beside a plain shear");
    static std::size_t n = 1000;
    static double I = 1e-2;
    static double strain = 0.5;
    static int rounds = 3;
    static int cpu = 0;
    static bool thread_clock = false;
    cmd->add_option("--n", n, "Spheres (a packing prepared at 10 MPa)");
    cmd->add_option("--inertial-number", I, "Inertial number of the shear");
    cmd->add_option("--strain", strain, "Measured strain of each run");
    cmd->add_option("--rounds", rounds, "Rounds, every row once per round")->check(CLI::PositiveNumber);
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: none)");
    cmd->add_flag("--cpu-clock", thread_clock, "Time with the thread's CPU time instead of the wall clock");
    cmd->callback([] {
        set_cpu_clock(thread_clock);
        run(n, I, strain, rounds, cpu);
    });
}

}  // namespace edwards::bench
