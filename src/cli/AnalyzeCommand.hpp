// The `edwards analyze` subcommand: measurements on external data (for now `analyze tracers`, lab
// trajectories).
#pragma once
#include <iosfwd>

namespace CLI {
class App;
}

/// Register `analyze tracers FILE.csv --tracer-diameter M --tracer-density KG_M3
/// --background-density KG_M3 --gravity M_S2 --out DIR [--frame-interval S] [--min-samples N]
/// [--max-lag S] [--fit-window T1 T2] [--bootstrap N] [--seed N] [--overwrite]` on `app`, with its
/// callback (edwards::analyze_tracers). Output: a short table on stdout, DIR/summary.json.
/// Errors: a message on stderr starting with "edwards analyze tracers: ", exit code 2 for input
/// errors (bad or missing flags, CSV file, line and column named), 1 if the summary cannot be written.
void add_analyze_command(CLI::App& app);

/// The same with explicit streams for the table and the error message (for tests).
void add_analyze_command(CLI::App& app, std::ostream& out, std::ostream& err);
