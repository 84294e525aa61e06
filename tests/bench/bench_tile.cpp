// `edwards_bench tile`: a jammed frictionless packing of 1000 spheres at 10 MPa tiled K^3 times, written as
// LAMMPS data (SI), the input of the 10^6-sphere scale scene (protocols/shear_1e6_quick.toml).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "BenchCommon.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards::bench {

void add_tile_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("tile", "Write a tiled jammed packing (LAMMPS data, SI) for prepare.from");
    static int tiles = 10;
    static double pressure_MPa = 10.0;
    static std::string out;
    cmd->add_option("--tiles", tiles, "Copies per axis: N = 1000 tiles^3")->check(CLI::Range(1, 40));
    cmd->add_option("--pressure-MPa", pressure_MPa, "Pressure of the 1000-sphere packing");
    cmd->add_option("--out", out, "Output file (LAMMPS data)")->required();
    cmd->callback([] {
        const Material mat;
        const Units u(mat);
        Particles p;
        PeriodicBox box(1.0);
        // A periodic tiling of a balanced packing is balanced: every copy sees the same neighbours.
        jammed_packing(1000, tiles, pressure_MPa * 1e6, 7, p, box);
        write_lammps_data(out, to_si(p, box, u));
        fmt::print("{} spheres ({} tiles of 1000 at {} MPa), box {:.6g} d_L, written to {}\n", p.size(), tiles,
                   pressure_MPa, box.lengths().x(), out);
    });
}

}  // namespace edwards::bench
