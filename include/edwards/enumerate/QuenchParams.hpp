// Settings of one enumeration quench: FIRE on the Hertz energy, then Newton on the dense Hessian.
#pragma once

namespace edwards {

/// How a random start is brought to force balance (reduced units: lengths d_L, forces G d_L^2).
/// Residuals are max_a |F_a| over the mean contact force.
struct QuenchParams {
    /// FIRE on E until the residual is below fire_force_tol (or fire_max_iterations pass). It
    /// need only bring the state into Newton's basin; 1e-7 leaves displacements ~1e-7 f/lambda_min,
    /// far below the overlaps, so no contact changes during the polish.
    double fire_force_tol = 1e-7;
    long fire_max_iterations = 200000;
    /// Newton on F(x) = 0 with the pseudo-inverse of the dense H (modes with |lambda| <=
    /// newton_zero_tol lambda_max get no step: the 3 translations, free rattlers), until the
    /// residual is <= force_tol.
    double force_tol = 1e-12;
    int newton_max_iterations = 30;
    double newton_zero_tol = 1e-10;
    /// The neighbour-list skin [d_L].
    double skin = 0.15;
};

}  // namespace edwards
