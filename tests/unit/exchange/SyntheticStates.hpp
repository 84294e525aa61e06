// Test support for the exchange tests: a counted state given by its energy and ln |det' H| alone.
#pragma once
#include "edwards/enumerate/EnumerationResult.hpp"

namespace edwards::test {

/// A rigid state of two spheres at the origin with energy `E` [G d^3] and `ln_det_H`: what the
/// exchange analysis reads of a counted state, for synthetic runs.
inline EnumeratedState synthetic_state(double E, double ln_det_H) {
    EnumeratedState s;
    s.analysis.E = E;
    s.analysis.ln_det_H = ln_det_H;
    s.analysis.kind = StateKind::rigid;
    s.x.assign(2, Vec3::Zero());
    return s;
}

}  // namespace edwards::test
