// Quench a configuration of frictionless Hertz spheres to force balance: FIRE, then Newton on the dense H.
#pragma once
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/enumerate/QuenchParams.hpp"
#include "edwards/enumerate/QuenchResult.hpp"

namespace edwards {

/// Moves `p` (in place) to a force-balanced state of the Hertz energy E in `box`:
///  1. FIRE on E (two stages: from the start with a time step set by its stiffness, then
///     re-set at the relaxed state) to QuenchParams::fire_force_tol;
///  2. rattlers (fewer than 4 contacts, removed iteratively) that still touch are moved along
///     their net force out of contact (their contacts carry forces below fire_force_tol; Newton
///     would creep on them, F ~ delta^{3/2});
///  3. Newton on F(x) = 0: dx = H^+ F over the dense Hessian of every contact (every periodic
///     image of a pair counts in E, F and H), pseudo-inverse over the modes with |lambda| >
///     newton_zero_tol lambda_max, step halved until |F|^2 decreases, until the residual is <=
///     force_tol. Forces are summed compensated (two-sum) in this stage.
/// Newton converges quadratically near a non-degenerate balanced state (the residual history
/// is in the result). Overlaps of any size are allowed (random starts overlap).
QuenchResult quench_to_balance(Particles& p, const PeriodicBox& box, const HertzNormal& law,
                               const QuenchParams& prm);

/// Stage 3 alone: Newton on F(x) = 0 from `p` as it is (no FIRE, no rattler moves), so a state near
/// force balance goes to the balanced state it fluctuates about (a minimum or a saddle of E), not to
/// the minimum an energy descent would reach. Used on the exchange sampler's bottom-rung samples.
QuenchResult polish_to_balance(Particles& p, const PeriodicBox& box, const HertzNormal& law,
                               const QuenchParams& prm);

}  // namespace edwards
