// Benchmark: what a shear checkpoint costs (ShearRun::save, as DIR/checkpoint/shear_*.ckpt holds it): bytes
// per particle of the run's state and of its record per sample, and the wall time of one save (serialised
// and written atomically: temporary file, fsync, rename), frictionless and frictional.
#include <cmath>
#include <filesystem>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards::bench {

namespace {

/// The archive's size [bytes] of the run as it stands (a counting pass: nothing stored).
std::size_t archive_bytes(const ShearRun& run) {
    ArchiveWriter s = ArchiveWriter::sizing("shear-run bench");
    run.save(s);
    return s.size();
}

void run(const std::vector<long>& sizes, long samples, int repeats, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    fmt::print("shear checkpoint (ShearRun::save) of a tiled 1000-sphere packing at 10 MPa, I = 1e-2, every "
               "sphere's z series kept (the default); {} repeats of the save into {}\n",
               repeats, dir.string());
    fmt::print("{:>8} {:>13} {:>8} {:>14} {:>18} {:>12} {:>16}\n", "N", "model", "samples", "archive MB",
               "state B/particle", "B/part/sample", "save ms");
    Particles p0;
    PeriodicBox box0(1.0);
    jammed_packing(1000, 1, 10e6, 7, p0, box0);
    for (long n : sizes) {
        const int tiles = std::max(1, static_cast<int>(std::lround(std::cbrt(n / 1000.0))));
        Particles p;
        PeriodicBox box(1.0);
        tile_packing(p0, box0, tiles, p, box);
        for (bool frictional : {false, true}) {
            ShearConfig c;
            const double P = 10e6 / c.material.shear_modulus;
            c.frictional = frictional;
            c.shear_rate = 1e-2 * std::sqrt(P);
            c.preshear_strain = 0.01;
            c.equilibration_strain = 0.01;
            c.measure_strain = 0.002 * double(samples);
            c.samples = samples;
            ShearRun run(c, p, box);
            const std::size_t b1 = archive_bytes(run);
            run.extend(samples);
            const std::size_t b2 = archive_bytes(run);
            // The record grows linearly in the samples: b = state + samples * per_sample.
            const double N = double(p.size());
            const double per_sample = double(b2 - b1) / double(samples) / N;
            const double state = (double(b1) - double(samples) * per_sample * N) / N;
            std::vector<double> ms;
            for (int k = 0; k < repeats; ++k) {
                const auto t0 = std::chrono::steady_clock::now();
                ArchiveWriter w("shear-run bench");
                w.reserve(b2);
                run.save(w);
                w.save(dir / "bench.ckpt");
                ms.push_back(1e3 * seconds_since(t0));
            }
            double mean = 0, var = 0;
            for (double x : ms) mean += x / double(ms.size());
            for (double x : ms) var += (x - mean) * (x - mean) / double(std::max<std::size_t>(ms.size() - 1, 1));
            fmt::print("{:>8} {:>13} {:>8} {:>14.3f} {:>18.1f} {:>12.2f} {:>9.2f} +- {:<5.2f}\n", p.size(),
                       frictional ? "frictional" : "frictionless", 2 * samples, double(b2) / 1e6, state, per_sample,
                       mean, std::sqrt(var / double(ms.size())));
        }
    }
    std::filesystem::remove(dir / "bench.ckpt");
}

}  // namespace

void add_checkpoint_benchmark(CLI::App& app) {
    auto* cmd = app.add_subcommand("checkpoint", "Bytes and wall time of a shear checkpoint (ShearRun::save)");
    static std::vector<long> sizes{1000};
    static long samples = 50;
    static int repeats = 20;
    static std::string dir = "/tmp/edwards_bench_checkpoint";
    cmd->add_option("--sizes", sizes, "System sizes (tilings of a 1000-sphere packing)");
    cmd->add_option("--samples", samples, "Samples before the first size count (the record doubles them)");
    cmd->add_option("--repeats", repeats, "Saves timed per row");
    cmd->add_option("--dir", dir, "Directory the checkpoint is written to (its disk is what is timed)");
    cmd->callback([] { run(sizes, samples, repeats, dir); });
}

}  // namespace edwards::bench
