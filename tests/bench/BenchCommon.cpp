// Shared helpers of the benchmarks.
#include "BenchCommon.hpp"

#include <sched.h>
#include <time.h>

#include <array>
#include <cstdlib>
#include <memory>

#include "edwards/protocol/Prepare.hpp"

namespace {
bool g_cpu_clock = false;

std::string fmt_double(double x) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", x);
    return b;
}
}  // namespace

namespace edwards::bench {

void jammed_packing(std::size_t n0, int tiles, double P_Pa, std::uint64_t seed, Particles& p, PeriodicBox& box) {
    PrepareConfig c;
    c.n = n0;
    c.pressures_Pa = {P_Pa};
    c.seed = seed;
    auto res = run_prepare(c);
    tile_packing(res[0].particles, res[0].box, tiles, p, box);
}

void tile_packing(const Particles& q, const PeriodicBox& box_q, int tiles, Particles& p, PeriodicBox& box) {
    const double L = box_q.lengths().x();
    p = Particles{};
    for (int a = 0; a < tiles; ++a)
        for (int b = 0; b < tiles; ++b)
            for (int d = 0; d < tiles; ++d)
                for (std::size_t i = 0; i < q.size(); ++i) {
                    Vec3 x = q.x[i];
                    Eigen::Vector3i img = Eigen::Vector3i::Zero();
                    box_q.wrap(x, img);
                    p.add(x + L * Vec3(a, b, d), q.radius[i], q.mass[i], q.species[i]);
                }
    box = PeriodicBox(L * tiles);
}

double thread_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

void set_cpu_clock(bool on) { g_cpu_clock = on; }
bool cpu_clock() { return g_cpu_clock; }

double now_seconds() {
    if (g_cpu_clock) return thread_seconds();
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void pin_to_cpu(int cpu) {
    if (cpu < 0) return;
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    sched_setaffinity(0, sizeof set, &set);
}

Configuration to_si(const Particles& p, const PeriodicBox& box, const Units& u) {
    Configuration c;
    for (std::size_t i = 0; i < p.size(); ++i) {
        Vec3 x = p.x[i];
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        box.wrap(x, img);
        c.positions.push_back(x * u.length);
        c.radii.push_back(p.radius[i] * u.length);
        c.types.push_back(p.species[i] + 1);
        c.densities.push_back(u.density);
        c.velocities.push_back(p.v[i] * u.velocity());
    }
    c.box = box.matrix() * u.length;
    return c;
}

std::optional<nlohmann::json> run_lammps(const std::filesystem::path& data, const std::string& model, double dt_s,
                                         double skin_m, long steps, const std::string& cpu,
                                         const std::string& shear_erate) {
    const std::string script = std::string(EDWARDS_SOURCE_DIR) + "/tests/bench/lammps/run_lammps.sh";
    const std::string cmd = (cpu.empty() ? std::string() : "taskset -c " + cpu + " ") + "bash " + script + " " +
                            data.string() + " " + model + " " + fmt_double(dt_s) + " " + fmt_double(skin_m) + " " +
                            std::to_string(steps) + (shear_erate.empty() ? "" : " " + shear_erate);
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
    if (!pipe) return std::nullopt;
    std::string out;
    std::array<char, 4096> buf;
    while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
    try {
        return nlohmann::json::parse(out);
    } catch (...) {
        std::fprintf(stderr, "LAMMPS run failed or lmp is missing (apt-get install -y lammps): %s\n", out.c_str());
        return std::nullopt;
    }
}

}  // namespace edwards::bench
