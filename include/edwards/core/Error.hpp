// The engine's exception types: input errors (a user can fix) and physics failures.
#pragma once
#include <stdexcept>
#include <string>

namespace edwards {

/// Bad input: a scene key, a file, a command-line value. The message names
/// the source, the key and the allowed range.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The simulation cannot continue (non-finite force, overlap beyond the
/// allowed fraction of a radius, ...). The message names the step, the pair
/// and the values.
class PhysicsError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A stop request (SIGINT, SIGTERM) ended the run after its state was checkpointed; the
/// message says where the checkpoint is.
class Interrupted : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace edwards
