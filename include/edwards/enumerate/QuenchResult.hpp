// What one enumeration quench reports: iterations, the residual history of the Newton polish, the end.
#pragma once
#include <vector>

namespace edwards {

struct QuenchResult {
    long fire_iterations = 0;
    int newton_iterations = 0;
    /// Residual max_a |F_a| / mean contact force before each Newton step and at the end.
    std::vector<double> newton_residuals;
    double residual = 0;     ///< at the end (0 without contacts)
    bool converged = false;  ///< residual <= QuenchParams::force_tol (or no contact left)
    bool no_contacts = false;
};

}  // namespace edwards
