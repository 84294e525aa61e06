// Benchmarks for the accuracy-versus-cost study (README "Accuracy versus cost"):
//   skin: atom-steps/s of the SLLOD shear step against the neighbour-list skin;
//   nve:  energy conservation of the undamped frictionless SLLOD step against dt (at rate 0 it is
//         velocity Verlet in a periodic box), with the wall time per unit of simulated time.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/integrate/TimeStep.hpp"

namespace edwards::bench {

namespace {

double mean_of(const std::vector<double>& x) { return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size()); }

double sd_of(const std::vector<double>& x) {
    if (x.size() < 2) return NAN;
    const double m = mean_of(x);
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / double(x.size() - 1));
}

/// Production units: P = 10 MPa, the Hertz contact time t_c of two large spheres there.
struct Production {
    Material mat;
    Units u{mat};
    ReducedElastic el{mat.poisson_ratio};
    double P = 10e6 / u.stress;
    double tc = hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
};

void run_skin(const std::vector<long>& sizes, const std::vector<double>& skins, double I, double atom_steps,
              int repeats, int cpu) {
    pin_to_cpu(cpu);
    const Production pr;
    const double dt = 0.04 * pr.tc, rate = I * std::sqrt(pr.P);
    const double gamma = damping_from_restitution(0.5);
    const DampedContact model{HertzNormal{pr.el.E_star}, ViscousDamping{gamma, 0.0}};
    Particles base;
    PeriodicBox box0(1.0);
    jammed_packing(1000, 1, 10e6, 7, base, box0);
    fmt::print("SLLOD step (frictionless, restitution 0.5) at I = {:g}, dt = 0.04 t_c, tilings of a 1000-sphere packing "
               "at 10 MPa, one thread{}; {} timings per skin (mean +- SD)\n",
               I, cpu >= 0 ? fmt::format(" on cpu {}", cpu) : "", repeats);
    fmt::print("{:>7} {:>6} {:>7} {:>14} {:>12} {:>10} {:>16}\n", "N", "skin", "steps", "atom-steps/s", "+-",
               "pairs/atom", "builds/1000 steps");
    for (long n : sizes) {
        const int tiles = std::max(1, static_cast<int>(std::lround(std::cbrt(n / 1000.0))));
        Particles p0;
        PeriodicBox bt(1.0);
        tile_packing(base, box0, tiles, p0, bt);
        // Leave the affine start once (500 steps at skin 0.1); every skin is timed from that state.
        LeesEdwardsBox box_w(bt.lengths(), rate);
        {
            ForceField<DampedContact, LeesEdwardsBox> ff(model, 0.1);
            ff.update(p0, box_w);
            ff.compute(p0, box_w, 0.0);
            for (int k = 0; k < 500; ++k) sllod_step(p0, box_w, ff, dt, false);
        }
        const long steps = std::max(200L, static_cast<long>(atom_steps / double(p0.size())));
        for (double skin : skins) {
            std::vector<double> rates;
            double pairs = 0, builds = 0;
            for (int r = 0; r < repeats; ++r) {
                Particles p = p0;
                LeesEdwardsBox box = box_w;
                ForceField<DampedContact, LeesEdwardsBox> ff(model, skin);
                ff.update(p, box);
                ff.compute(p, box, 0.0);
                const std::size_t b0 = ff.list().builds();
                const auto t0 = std::chrono::steady_clock::now();
                for (long k = 0; k < steps; ++k) sllod_step(p, box, ff, dt, false);
                rates.push_back(double(steps) * double(p.size()) / seconds_since(t0));
                pairs = double(ff.list().pair_count()) / double(p.size());
                builds = 1000.0 * double(ff.list().builds() - b0) / double(steps);
            }
            fmt::print("{:>7} {:>6.3f} {:>7} {:>14.4g} {:>12.2g} {:>10.2f} {:>16.2f}\n", p0.size(), skin, steps,
                       mean_of(rates), sd_of(rates), pairs, builds);
            std::fflush(stdout);
        }
    }
}

/// One run of the undamped frictionless SLLOD step: H = K (peculiar) + U and the work the shear
/// does, W(t) = int rate (sum m c_x c_y + sum_pairs r_y F_x) dt (trapezoid over the steps), so that
/// H + W is conserved by the exact dynamics (dH/dt = -rate V P_xy). Returns the RMS and the largest
/// |H + W - H_0| over the run and the least-squares slope of H + W against time, each / U_0, and the
/// seconds the steps took.
struct NveResult {
    double rms, max_abs, slope_per_tc, seconds, heating;
    long steps;
};

NveResult run_nve_one(const Particles& p0, const PeriodicBox& b0, const Production& pr, double dt_fraction,
                      double rate, double duration_tc, double K_fraction) {
    Particles p = p0;
    LeesEdwardsBox box(b0.lengths(), rate);
    ForceField<FrictionlessContact, LeesEdwardsBox> ff(FrictionlessContact{HertzNormal{pr.el.E_star}}, 0.1);
    ff.update(p, box);
    ForceTotals t = ff.compute(p, box, 0.0);
    const double U0 = t.energy;
    Random rng(7);
    for (auto& v : p.v) v = Vec3(rng.normal(), rng.normal(), rng.normal());
    double M = 0;
    for (double m : p.mass) M += m;
    const Vec3 v_cm = p.momentum() / M;
    for (auto& v : p.v) v -= v_cm;
    const double scale = std::sqrt(K_fraction * U0 / p.kinetic_energy());
    for (auto& v : p.v) v *= scale;
    auto pxy_volume = [&](const ForceTotals& f) {  // V P_xy: kinetic plus configurational
        double k = 0;
        for (std::size_t i = 0; i < p.size(); ++i) k += p.mass[i] * p.v[i].x() * p.v[i].y();
        return k + 0.5 * (f.virial(0, 1) + f.virial(1, 0));
    };
    const double H0 = p.kinetic_energy() + t.energy;
    const double dt = dt_fraction * pr.tc;
    const long steps = std::max(10L, std::lround(duration_tc / dt_fraction));
    double W = 0, prev = rate * pxy_volume(t);
    std::vector<double> time, dH;
    const long every = std::max(1L, steps / 2000);
    const auto c0 = std::chrono::steady_clock::now();
    for (long k = 1; k <= steps; ++k) {
        t = sllod_step(p, box, ff, dt, true);
        const double now = rate * pxy_volume(t);
        W += 0.5 * dt * (prev + now);
        prev = now;
        if (k % every == 0) {
            time.push_back(double(k) * dt_fraction);
            dH.push_back((p.kinetic_energy() + t.energy + W - H0) / U0);
        }
    }
    const double seconds = seconds_since(c0);
    const double n = double(time.size()), mt = mean_of(time), me = mean_of(dH);
    double stt = 0, ste = 0, ss = 0, mx = 0;
    for (std::size_t i = 0; i < time.size(); ++i) {
        stt += (time[i] - mt) * (time[i] - mt);
        ste += (time[i] - mt) * (dH[i] - me);
        ss += dH[i] * dH[i];
        mx = std::max(mx, std::abs(dH[i]));
    }
    const double heating = (p.kinetic_energy() + t.energy - H0) / U0;
    return {std::sqrt(ss / n), mx, ste / stt, seconds, heating, steps};
}

void run_nve(long n, const std::vector<double>& fractions, const std::vector<double>& inertial_numbers,
             double duration_tc, double K_fraction, int cpu) {
    pin_to_cpu(cpu);
    const Production pr;
    Particles p;
    PeriodicBox box(1.0);
    jammed_packing(1000, std::max(1, static_cast<int>(std::lround(std::cbrt(n / 1000.0)))), 10e6, 7, p, box);
    fmt::print("undamped frictionless Hertz, {} spheres jammed at 10 MPa, random velocities with K_0 = {:g} U_0, "
               "{:g} contact times t_c = {:.4g} t0 per run, one thread{}\n",
               p.size(), K_fraction, duration_tc, pr.tc, cpu >= 0 ? fmt::format(" on cpu {}", cpu) : "");
    fmt::print("E = K + U (+ W, the work done by the shear); columns / U_0; slope by least squares per t_c\n");
    fmt::print("{:>8} {:>8} {:>8} {:>12} {:>12} {:>13} {:>13} {:>10} {:>12}\n", "I", "dt/t_c", "steps", "rms dE",
               "max |dE|", "slope /t_c", "(K+U-H0)/U0", "seconds", "s per t_c");
    for (double I : inertial_numbers)
        for (double f : fractions) {
            const NveResult r = run_nve_one(p, box, pr, f, I * std::sqrt(pr.P), duration_tc, K_fraction);
            fmt::print("{:>8.3g} {:>8.4g} {:>8} {:>12.4g} {:>12.4g} {:>13.4g} {:>13.4g} {:>10.3f} {:>12.4g}\n", I, f,
                       r.steps, r.rms, r.max_abs, r.slope_per_tc, r.heating, r.seconds, r.seconds / duration_tc);
            std::fflush(stdout);
        }
}

}  // namespace

void add_accuracy_benchmarks(CLI::App& app) {
    {
        auto* cmd = app.add_subcommand("skin", "Atom-steps/s of the SLLOD shear step against the neighbour skin");
        static std::vector<long> sizes{1000, 64000};
        static std::vector<double> skins{0.025, 0.05, 0.1, 0.2, 0.3, 0.4};
        static double I = 1e-2, atom_steps = 2e7;
        static int repeats = 3, cpu = -1;
        cmd->add_option("--sizes", sizes, "System sizes (tilings of a 1000-sphere packing)");
        cmd->add_option("--skins", skins, "Skins [d_L]");
        cmd->add_option("--inertial-number", I, "Inertial number of the shear");
        cmd->add_option("--atom-steps", atom_steps, "Atom-steps per timing (at least 200 steps)");
        cmd->add_option("--repeats", repeats, "Timings per skin")->check(CLI::Range(1, 100));
        cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: none)");
        cmd->callback([] { run_skin(sizes, skins, I, atom_steps, repeats, cpu); });
    }
    {
        auto* cmd = app.add_subcommand("nve", "Energy conservation of the undamped SLLOD / Verlet step against dt");
        static long n = 1000;
        static std::vector<double> fractions{0.01, 0.02, 0.04, 0.08, 0.16};
        static std::vector<double> inertial_numbers{0.0, 1e-2};
        static double duration = 200, K_fraction = 1e-2;
        static int cpu = -1;
        cmd->add_option("--n", n, "Spheres (a tiling of a 1000-sphere packing)");
        cmd->add_option("--dt-fractions", fractions, "dt / t_c (Hertz contact time at 10 MPa)");
        cmd->add_option("--inertial-numbers", inertial_numbers, "Shear rates as I (0: velocity Verlet, no shear)");
        cmd->add_option("--duration", duration, "Simulated time per run [t_c]");
        cmd->add_option("--kinetic-fraction", K_fraction, "Initial kinetic energy / elastic energy");
        cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: none)");
        cmd->callback([] { run_nve(n, fractions, inertial_numbers, duration, K_fraction, cpu); });
    }
}

}  // namespace edwards::bench
