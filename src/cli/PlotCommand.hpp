// The `edwards plot` subcommand: the seed's figures of a run directory, drawn by scripts/edwards_plot.py.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace CLI {
class App;
}

/// Register `plot DIR [--out FIGDIR] [--format png,pdf]` on `app`, with its callback: runs the figure
/// script (edwards_plot.py, matplotlib's Agg back end, no display needed) with /usr/bin/python3 (or
/// $EDWARDS_PYTHON) and returns its exit code: 0 done (figures whose data are absent are skipped,
/// each named with its reason), 1 a figure failed or could not be written, 2 bad input (DIR is not a
/// run directory), 4 python3, the script, numpy or matplotlib not found.
void add_plot_command(CLI::App& app);

/// Where the figure script is looked for, in order: $EDWARDS_PLOT_SCRIPT, the install tree beside the
/// executable (`<prefix>/bin/edwards` -> `<prefix>/share/edwards/edwards_plot.py`), this source tree.
std::vector<std::filesystem::path> plot_script_candidates();
