// edwards_bench: benchmarks run on demand, printing figures (never part of ctest).
#include <CLI/CLI.hpp>

namespace edwards::bench {
void add_force_benchmark(CLI::App& app);
void add_shear_benchmark(CLI::App& app);
void add_sampler_benchmark(CLI::App& app);
void add_enumerate_benchmark(CLI::App& app);
void add_tile_command(CLI::App& app);
void add_accuracy_benchmarks(CLI::App& app);
void add_checkpoint_benchmark(CLI::App& app);
void add_options_benchmark(CLI::App& app);
}

int main(int argc, char** argv) {
    CLI::App app{"edwards benchmarks (figures on stdout; ratios against LAMMPS when lmp is installed)"};
    app.require_subcommand(1);
    edwards::bench::add_force_benchmark(app);
    edwards::bench::add_shear_benchmark(app);
    edwards::bench::add_sampler_benchmark(app);
    edwards::bench::add_enumerate_benchmark(app);
    edwards::bench::add_tile_command(app);
    edwards::bench::add_accuracy_benchmarks(app);
    edwards::bench::add_checkpoint_benchmark(app);
    edwards::bench::add_options_benchmark(app);
    CLI11_PARSE(app, argc, argv);
    return 0;
}
