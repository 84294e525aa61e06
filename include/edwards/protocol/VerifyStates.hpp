// The verification's X_E from the states of the sheared system: counted (measure "count") or sampled by
// replica exchange (measure "exchange"), in the cubic box at the shear's volume fraction.
#pragma once
#include "edwards/protocol/RunContext.hpp"
#include "edwards/protocol/VerifyProtocol.hpp"
#include "edwards/protocol/VerifySummary.hpp"

namespace edwards {

/// With out.shear done: X_E for the quenched (if any) and the sheared target on every measure, the
/// stage's diagnostics and results into `out`; DIR/states.xyz holds the count (the exchange's only
/// with a reference count). measure "count": the range of the roots is [min, max]_over_T_eff x T_eff
/// (verify.search); "exchange": the T* columns, T_star_over_T_eff x T_eff.
void verify_on_states(const VerifyScene& cfg, double T_eff, RunContext& ctx, VerifySummary& out);

}  // namespace edwards
