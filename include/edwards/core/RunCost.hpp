// What a result cost, in work and time: the `cost` entry of every run with a target error.
#pragma once

namespace edwards {

/// What a result cost: the steps of its runs (MD steps, or a count's FIRE and Newton iterations;
/// each protocol's summary says which in `cost_definition`), steps x N, and their seconds.
struct RunCost {
    long steps = 0;
    long atom_steps = 0;
    double wall_seconds = 0;
};

}  // namespace edwards
