// Shared helpers of the benchmarks: jammed test packings, timing, LAMMPS runs.
#pragma once
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards::bench {

/// A frictionless packing of n0 spheres prepared at pressure P_Pa, tiled `tiles`^3 times
/// (a periodic tiling of a jammed packing is itself jammed): N = n0 tiles^3.
void jammed_packing(std::size_t n0, int tiles, double P_Pa, std::uint64_t seed, Particles& p, PeriodicBox& box);

/// Periodic tiling of a packing, `tiles`^3 copies (wrapped positions).
void tile_packing(const Particles& q, const PeriodicBox& box_q, int tiles, Particles& p, PeriodicBox& box);

/// SI configuration of a packing (velocities included) for LAMMPS.
Configuration to_si(const Particles& p, const PeriodicBox& box, const Units& u);

/// Run tests/bench/lammps/run_lammps.sh; nullopt (with a note on stderr) if lmp is missing or fails.
std::optional<nlohmann::json> run_lammps(const std::filesystem::path& data, const std::string& model, double dt_s,
                                         double skin_m, long steps, const std::string& cpu,
                                         const std::string& shear_erate = "");

/// Pin the calling thread to one cpu (cpu < 0: leave it free), so that edwards and LAMMPS are
/// timed on the same core.
void pin_to_cpu(int cpu);

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// CPU time of the calling thread [s]: the figure that a shared machine does not distort (much).
double thread_seconds();

/// The clock of the one-thread timings: wall (steady_clock, the default) or, after
/// set_cpu_clock(true) (the benches' --cpu-clock), this thread's CPU time: on a shared machine the
/// wall time of a step also counts the other jobs' time slices. Timings on several threads stay on
/// the wall clock (the thread clock would count the calling thread only).
void set_cpu_clock(bool on);
bool cpu_clock();
/// Seconds on the clock chosen by set_cpu_clock (an arbitrary origin: use differences).
double now_seconds();

}  // namespace edwards::bench
