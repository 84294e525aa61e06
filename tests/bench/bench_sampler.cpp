// Benchmark: cost of one flat-sampler step (force + H F pass + BAOAB) relative to a plain frictionless Verlet
// step.
#include <fmt/format.h>
#include <sched.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "BenchCommon.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"

namespace edwards::bench {

namespace {

struct SamplerTiming {
    double plain_us = 0, sampler_us = 0, compensated_us = 0;
    double force_pass_us = 0, hf_pass_us = 0;
    std::size_t plain_builds = 0, sampler_builds = 0;
    double sampler_dt = 0;
};

SamplerTiming time_size(const Particles& p0, const PeriodicBox& box0, long steps, double T_aux_reduced) {
    const Material mat;
    const ReducedElastic el(mat.poisson_ratio);
    const double P = 10e6 / mat.shear_modulus;
    const double c = jammed_energy_constant(P, el.E_star);
    const double skin = 0.1;
    SamplerTiming t;

    // Plain frictionless step: velocity Verlet with the Hertz force loop (no virial), dt = 4% of t_c.
    {
        Particles p = p0;
        PeriodicBox box = box0;
        Random rng(11);
        const double vs = std::sqrt(T_aux_reduced / p.mass[0]);
        for (auto& v : p.v) v = vs * Vec3(rng.normal(), rng.normal(), rng.normal());
        ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{HertzNormal{el.E_star}}, skin);
        ff.update(p, box);
        ff.compute(p, box, 0.0);
        const double dt = 0.04 * hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
        for (int k = 0; k < 200; ++k) verlet_step(p, box, ff, dt, false);
        const std::size_t b0 = ff.list().builds();
        const double t0 = now_seconds();
        for (long k = 0; k < steps; ++k) verlet_step(p, box, ff, dt, false);
        t.plain_us = (now_seconds() - t0) / steps * 1e6;
        t.plain_builds = ff.list().builds() - b0;
    }
    // Sampler step at a fixed set-point (T* = 1e6 T_aux, i.e. w = 1e-6), with the production time
    // step rule (re-estimated every 1000 steps) and a sample (with lap U) every 1000 steps.
    auto sampler_us = [&](bool compensated, std::size_t* builds, double* dt) {
        SamplerParams prm;
        prm.friction = 0.1;
        EdwardsSampler<PeriodicBox> s(p0, box0, HertzNormal{el.E_star}, c, skin, prm, 5);
        s.energy().set_compensated(compensated);
        s.thermalize(T_aux_reduced);
        const TemperaturePoint pt{1e6 * T_aux_reduced, T_aux_reduced};
        std::vector<SamplerSample> obs;
        s.run(Schedule(pt, {{"warm", 200, pt}}), obs);
        const std::size_t b0 = s.energy().list().builds();
        const double t0 = now_seconds();
        s.run(Schedule(pt, {{"time", steps, pt}}), obs);
        const double us = (now_seconds() - t0) / steps * 1e6;
        if (builds) *builds = s.energy().list().builds() - b0;
        if (dt) *dt = s.time_step();
        return us;
    };
    t.sampler_us = sampler_us(false, &t.sampler_builds, &t.sampler_dt);
    t.compensated_us = sampler_us(true, nullptr, nullptr);

    // The two passes alone.
    {
        Particles p = p0;
        PeriodicBox box = box0;
        JammedEnergy<PeriodicBox> je(HertzNormal{el.E_star}, c, skin);
        je.update(p, box);
        const long reps = steps;
        double t0 = now_seconds();
        double sink = 0;
        for (long k = 0; k < reps; ++k) sink += je.forces(p).jammed_energy;
        t.force_pass_us = (now_seconds() - t0) / reps * 1e6;
        std::vector<Vec3> hf;
        t0 = now_seconds();
        for (long k = 0; k < reps; ++k) {
            je.hessian_product(je.hertz_forces(), hf);
            sink += hf[0].x();
        }
        t.hf_pass_us = (now_seconds() - t0) / reps * 1e6;
        if (sink == 42.0) std::puts("");
    }
    return t;
}

void run(const std::vector<long>& sizes, double atom_steps, int cpu) {
    if (cpu >= 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(cpu, &set);
        sched_setaffinity(0, sizeof set, &set);
    }
    const Material mat;
    // T_aux of point B of the seed's path in the "seed" energy unit (1 unit = E of the packing / 8.4e-4,
    // about 0.36 G d^3 at 10 MPa, N = 200): 3e-10 unit ~ 1e-10 G d^3.
    const double T_aux = 1e-10;
    fmt::print(
        "flat sampler step vs plain frictionless Verlet step, N spheres jammed at 10 MPa, skin 0.1 d_L, "
        "T_aux = {:g} G d^3, one thread{}, {} time\n",
        T_aux, cpu >= 0 ? fmt::format(" on cpu {}", cpu) : "", cpu_clock() ? "thread CPU" : "wall");
    fmt::print("{:>6} {:>10} {:>11} {:>7} {:>14} {:>13} {:>11} {:>10} {:>10} {:>9} {:>10}\n", "N", "plain us",
               "sampler us", "ratio", "sampler a-s/s", "compens. us", "force pass", "H F pass", "builds",
               "dt [t0]", "40e6 steps");
    for (long n : sizes) {
        Particles p;
        PeriodicBox box(1.0);
        jammed_packing(static_cast<std::size_t>(n), 1, 10e6, 7, p, box);
        const long steps = std::max(200L, static_cast<long>(atom_steps / n));
        const SamplerTiming t = time_size(p, box, steps, T_aux);
        const double projected_h = 40e6 * t.sampler_us * 1e-6 / 3600.0;
        fmt::print(
            "{:>6} {:>10.2f} {:>11.2f} {:>6.2f}x {:>14.4g} {:>13.2f} {:>11.2f} {:>10.2f} {:>4}/{:<5} "
            "{:>9.4f} {:>9.2f} h\n",
            n, t.plain_us, t.sampler_us, t.sampler_us / t.plain_us, double(n) / (t.sampler_us * 1e-6),
            t.compensated_us, t.force_pass_us, t.hf_pass_us, t.plain_builds, t.sampler_builds, t.sampler_dt,
            projected_h);
        std::fflush(stdout);
    }
    fmt::print(
        "ratio = sampler / plain (goal <= 2x); compens. = sampler with compensated per-particle sums "
        "(optional); force pass and "
        "H F pass timed alone; builds = list rebuilds plain/sampler during the timing; 40e6 steps = "
        "projected "
        "wall time of the seed's equilibration (anneal_seed.toml at steps_scale 1 runs 5 such legs, three of "
        "them in parallel branches)\n");
}

}  // namespace

void add_sampler_benchmark(CLI::App& app) {
    auto* cmd =
        app.add_subcommand("sampler", "Cost of a flat-sampler step vs a plain frictionless step (issue 4)");
    static std::vector<long> sizes{200, 1000};
    static double atom_steps = 4e7;
    static int cpu = 0;
    cmd->add_option("--sizes", sizes, "System sizes (prepared frictionless packings at 10 MPa)");
    cmd->add_option("--atom-steps", atom_steps, "Atom-steps per timing (steps = this / N)");
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: no pinning)");
    static bool thread_clock = false;
    cmd->add_flag("--cpu-clock", thread_clock, "Time with the thread's CPU time instead of the wall clock");
    cmd->callback([] {
        set_cpu_clock(thread_clock);
        run(sizes, atom_steps, cpu);
    });
}

}  // namespace edwards::bench
