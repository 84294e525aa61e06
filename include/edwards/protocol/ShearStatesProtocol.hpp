// The shear_states protocol: the shear protocol's sweep (models x rates x replicas) run for several
// states, jammed ones at a pressure and unjammed ones at a volume fraction, and the trends of T_eff and
// T_k across the states' volume fractions (the seed's shear figure as one scene: protocols/shear_seed.toml).
#pragma once
#include <string>
#include <vector>

#include "edwards/protocol/RunContext.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/ShearStatesSummary.hpp"

namespace edwards {

class Scene;

struct ShearStatesScene {
    ShearScene shear;  ///< every [shear] key as the shear protocol reads it; each state overrides its volume
    std::vector<ShearState> states;
    /// only_state = "<name>": run that state alone (a piece of a sweep too long for one session; no trends),
    /// its results bitwise those of the whole scene's run. Empty: every state.
    std::string only_state;
    /// The shear scene of one state: shear with the state's pressure, or with its phi (common_phi off).
    ShearScene state_scene(const ShearState& s) const;
};

/// [shear] as read_shear_scene reads it (shear.phi refused: the states set the volumes) and every
/// [states.<name>] with pressure_MPa or phi.
ShearStatesScene read_shear_states_scene(Scene& scene);
/// Every state's measure_shear, then the trends (nothing written).
ShearStatesSummary measure_shear_states(const ShearStatesScene& cfg, bool quiet,
                                        const CheckpointOptions* checkpoint = nullptr);
/// The protocol: measure_shear_states; each state's series into run.h5 and its files under the state's
/// name; the table on stdout.
ShearStatesSummary run_shear_states_protocol(const ShearStatesScene& cfg, RunContext& ctx);

}  // namespace edwards
