// The `edwards eval` subcommand: Hertz energy, forces and stress of one configuration, as JSON on stdout.
#pragma once

namespace CLI {
class App;
}

/// Register `eval CONFIG --shear-modulus PA --poisson-ratio NU [--density KG_M3] [--scene FILE]`
/// on `app`, with its callback. Output: one JSON document on stdout (SI units,
/// doubles printed so that they parse back bit for bit). Errors: a message on
/// stderr starting with "edwards eval: ", exit code 2 for input errors (file,
/// key and range named) and 3 for a physics failure (non-finite force).
void add_eval_command(CLI::App& app);
