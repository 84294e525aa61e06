// The mechanical class of a force-balanced state: rigid, floppy, saddle or unjammed.
#pragma once
#include <string>

namespace edwards {

/// By the backbone Hessian (rattlers removed) of a balanced state, eigenvalues lambda compared
/// with tol = zero_tol * lambda_max:
enum class StateKind {
    rigid,     ///< no lambda < -tol and exactly 3 |lambda| <= tol (the translations): mechanically stable
    floppy,    ///< no negative mode, more than 3 zero modes
    saddle,    ///< a mode with lambda < -tol
    unjammed,  ///< no backbone (every sphere a rattler, or no contact at all)
};

inline std::string to_string(StateKind k) {
    switch (k) {
        case StateKind::rigid: return "rigid";
        case StateKind::floppy: return "floppy";
        case StateKind::saddle: return "saddle";
        case StateKind::unjammed: return "unjammed";
    }
    return "?";
}

}  // namespace edwards
