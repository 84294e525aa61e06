// Benchmark: enumeration quenches per second (random start, FIRE, Newton polish, backbone spectrum) on one thread.
#include <fmt/format.h>
#include <time.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <vector>

#include "BenchCommon.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"

namespace edwards::bench {

namespace {

void run(const std::vector<long>& sizes, double phi, double seconds, int cpu) {
    pin_to_cpu(cpu);
    const HertzNormal law{1.0 / (1.0 - 0.2)};
    const QuenchParams prm;
    std::printf("%6s %8s %10s %10s %12s %12s %12s %12s %10s\n", "N", "quenches", "per cpu s", "per wall s",
                "FIRE [ms]", "Newton [ms]", "spectrum[ms]", "FIRE iters", "Newton it");
    for (long n : sizes) {
        const double L = enumeration_box_length(static_cast<std::size_t>(n), 0.818, phi);
        const PeriodicBox box(L);
        double t_fire = 0, t_newton = 0, t_spec = 0, fire_it = 0, newton_it = 0;
        long k = 0;
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = thread_seconds();
        while (seconds_since(t0) < seconds || k < 3) {
            Random rng(quench_seed(1, static_cast<std::uint64_t>(k)));
            Particles p = enumeration_start(static_cast<std::size_t>(n), 0.818, L, rng);
            // FIRE alone (the same stages as quench_to_balance, without its Newton polish), then the full quench
            // from the same start: the difference is the polish.
            QuenchParams fire_only = prm;
            fire_only.newton_max_iterations = 0;
            Particles q = p;
            double a = thread_seconds();
            quench_to_balance(q, box, law, fire_only);
            t_fire += thread_seconds() - a;
            a = thread_seconds();
            const QuenchResult r = quench_to_balance(p, box, law, prm);
            t_newton += thread_seconds() - a;
            a = thread_seconds();
            analyse_state(p, box, law, 1e-9, prm.skin);
            t_spec += thread_seconds() - a;
            fire_it += double(r.fire_iterations);
            newton_it += r.newton_iterations;
            ++k;
        }
        const double wall = seconds_since(t0), cpu_total = thread_seconds() - c0;
        t_newton -= t_fire;
        const double per = (t_fire + t_newton + t_spec) / double(k);
        // The wall rate counts each start twice (FIRE alone, then the full quench): scale it to one quench.
        const double wall_per = wall / double(k) * per / (cpu_total / double(k));
        std::printf("%6ld %8ld %10.1f %10.1f %12.3f %12.3f %12.3f %12.0f %10.2f\n", n, k, 1.0 / per, 1.0 / wall_per,
                    1e3 * t_fire / k, 1e3 * t_newton / k, 1e3 * t_spec / k, fire_it / k, newton_it / k);
    }
    std::printf("one quench = FIRE + Newton + spectrum (per cpu s: thread CPU time of their sum; per wall s: the same\n"
                "scaled by wall / cpu time, what a loaded machine gives); phi = %.3f, one thread\n", phi);
}

}  // namespace

void add_enumerate_benchmark(CLI::App& app) {
    auto* cmd = app.add_subcommand("enumerate", "Enumeration quenches per second on one thread (issue 10)");
    static std::vector<long> sizes{8, 16, 64};
    static double phi = 0.70, seconds = 10;
    static int cpu = 0;
    cmd->add_option("--sizes", sizes, "System sizes N");
    cmd->add_option("--phi", phi, "Volume fraction");
    cmd->add_option("--seconds", seconds, "Wall time per size [s] (at least 3 quenches)");
    cmd->add_option("--cpu", cpu, "Pin to this cpu (-1: no pinning)");
    cmd->callback([] { run(sizes, phi, seconds, cpu); });
}

}  // namespace edwards::bench
