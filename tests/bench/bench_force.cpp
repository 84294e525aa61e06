// Benchmark: atom-steps per second of the force + integration step, frictionless and frictional, vs LAMMPS.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"

namespace edwards::bench {

namespace {

struct Timing {
    double atom_steps_per_second;
    std::size_t builds;
    double pairs_per_atom;
    double contacts_per_atom;  ///< pairs in contact after the last step
};

template <class Model>
Timing time_model(Particles p, const PeriodicBox& box0, const Model& model, double dt, double skin, long steps,
                  int threads) {
    set_system_threads(threads);
    PeriodicBox box = box0;
    if constexpr (Model::needs_rotation) p.enable_rotation();
    ForceField<Model, PeriodicBox> ff(model, skin);
    ff.update(p, box);
    ff.compute(p, box, 0.0);
    for (int k = 0; k < 100; ++k) verlet_step(p, box, ff, dt, false);  // warm-up (as LAMMPS)
    const std::size_t b0 = ff.list().builds();
    // The thread CPU clock (--cpu-clock) counts the calling thread only: the threaded runs use the wall clock.
    const bool wall = threads > 1 || !cpu_clock();
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = now_seconds();
    std::size_t contacts = 0;
    for (long k = 0; k < steps; ++k)  // no virial, as LAMMPS between thermo steps
        contacts = verlet_step(p, box, ff, dt, false).contacts;
    const double s = wall ? seconds_since(w0) : now_seconds() - c0;
    set_system_threads(1);
    return {double(steps) * p.size() / s, ff.list().builds() - b0, double(ff.list().pair_count()) / p.size(),
            double(contacts) / p.size()};
}

void run(const std::vector<long>& sizes, double atom_steps, bool lammps, int cpu, int threads) {
    if (threads <= 1) pin_to_cpu(cpu);
    const Material mat;
    const Units u(mat);
    const ReducedElastic el(mat.poisson_ratio);
    const double P_Pa = 10e6, P = P_Pa / u.stress;
    const double tc = hertz_contact_time(P, 0.5, sphere_volume(0.5), el.E_star);
    const double dt = 0.04 * tc, skin = 0.1;
    const double gamma = damping_from_restitution(0.5);
    const DampedContact frictionless{HertzNormal{el.E_star}, ViscousDamping{gamma, 0.0}};
    const FrictionalContact frictional{HertzNormal{el.E_star}, ViscousDamping{gamma, gamma},
                                       MindlinTangential{el.G_star, 0.3}};
    fmt::print("force + integration step, N spheres jammed at 10 MPa, dt = 4% of the Hertz contact time "
               "= {:.4g} t0 = {:.4g} s, skin = 0.1 d_L = {:.3g} m, one thread{}, {} time\n",
               dt, dt * u.time(), skin * u.length, cpu >= 0 ? fmt::format(" on cpu {}", cpu) : "",
               cpu_clock() ? "thread CPU" : "wall");
    fmt::print("{:>7} {:>13} {:>14} {:>10} {:>13} {:>8} {:>14} {:>10} {:>14} {:>16} {:>9}\n", "N", "model",
               "atom-steps/s", "pairs/atom", "contacts/atom", "builds", "LAMMPS a-s/s", "ratio", "friction cost",
               fmt::format("{} threads a-s/s", threads), "speed-up");

    Particles base;
    PeriodicBox box0(1.0);
    jammed_packing(1000, 1, P_Pa, 7, base, box0);
    for (long n : sizes) {
        const int tiles = std::max(1, static_cast<int>(std::lround(std::cbrt(n / 1000.0))));
        Particles p;
        PeriodicBox box(1.0);
        tile_packing(base, box0, tiles, p, box);
        // Small random velocities (1% of sqrt(P/rho)) so that contacts change and the list is rebuilt.
        Random rng(11);
        const double vs = 0.01 * std::sqrt(P);
        for (auto& v : p.v) v = vs * Vec3(rng.normal(), rng.normal(), rng.normal());
        const long steps = std::max(50L, static_cast<long>(atom_steps / p.size()));

        const Timing a = time_model(p, box, frictionless, dt, skin, steps, 1);
        const Timing b = time_model(p, box, frictional, dt, skin, steps, 1);
        const Timing none{NAN, 0, 0, 0};
        const Timing at = threads > 1 ? time_model(p, box, frictionless, dt, skin, steps, threads) : none;
        const Timing bt = threads > 1 ? time_model(p, box, frictional, dt, skin, steps, threads) : none;
        std::optional<nlohmann::json> la, lb;
        if (lammps) {
            const auto data = std::filesystem::temp_directory_path() / fmt::format("edwards_bench_{}.data", p.size());
            write_lammps_data(data, to_si(p, box, u));
            const std::string c = cpu >= 0 ? std::to_string(cpu) : "";
            la = run_lammps(data, "frictionless", dt * u.time(), skin * u.length, steps, c);
            lb = run_lammps(data, "frictional", dt * u.time(), skin * u.length, steps, c);
        }
        auto row = [&](const char* name, const Timing& t, const Timing& tt, const std::optional<nlohmann::json>& l,
                       double cost) {
            const double ls = l ? (*l)["atom_steps_per_second"].get<double>() : NAN;
            fmt::print("{:>7} {:>13} {:>14.4g} {:>10.2f} {:>13.2f} {:>8} {:>14.4g} {:>10.2f} {:>14} {:>16.4g} {:>9.2f}\n",
                       p.size(), name, t.atom_steps_per_second, t.pairs_per_atom, t.contacts_per_atom, t.builds, ls,
                       t.atom_steps_per_second / ls,
                       std::isnan(cost) ? std::string("") : fmt::format("{:.2f}x", cost), tt.atom_steps_per_second,
                       tt.atom_steps_per_second / t.atom_steps_per_second);
        };
        row("frictionless", a, at, la, NAN);
        row("frictional", b, bt, lb, a.atom_steps_per_second / b.atom_steps_per_second);
        std::fflush(stdout);
    }
    fmt::print("ratio = edwards / LAMMPS (same configuration, dt, skin, steps, cpu); friction cost = "
               "frictionless / frictional speed\n");
}

}  // namespace

void add_force_benchmark(CLI::App& app) {
    auto* cmd = app.add_subcommand("force", "Atom-steps/s of the force + Verlet step (issue: engine foundation)");
    static std::vector<long> sizes{1000, 8000, 64000};
    static double atom_steps = 2e7;
    static bool lammps = false;
    static int cpu = 0;
    static int threads = 1;
    cmd->add_option("--sizes", sizes, "System sizes (tilings of a 1000-sphere packing)");
    cmd->add_option("--atom-steps", atom_steps, "Atom-steps per timing (steps = this / N)");
    cmd->add_flag("--lammps", lammps, "Also time LAMMPS (needs lmp: apt-get install -y lammps)");
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: no pinning; not pinned when --threads > 1)");
    cmd->add_option("--threads", threads, "Also time the step on this many system threads (speed-up column)");
    static bool thread_clock = false;
    cmd->add_flag("--cpu-clock", thread_clock,
                  "Time the one-thread runs with the thread's CPU time instead of the wall clock");
    cmd->callback([] {
        set_cpu_clock(thread_clock);
        run(sizes, atom_steps, lammps, cpu, threads);
    });
}

}  // namespace edwards::bench
