// The shear_states protocol: the shear protocol's sweep (models x rates x replicas) run for several
// states, jammed ones at a pressure and unjammed ones at a volume fraction, and the trends of T_eff and
// T_k across the states' volume fractions (the seed's shear figure as one scene: protocols/shear_seed.toml).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/analysis/Response.hpp"
#include "edwards/analysis/Trend.hpp"
#include "edwards/protocol/RunContext.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/ShearSummary.hpp"

namespace edwards {

class Scene;

/// One state of the sweep: exactly one of pressure_Pa and phi is set (> 0).
struct ShearState {
    std::string name;        ///< [states.<name>]: letters, digits, '_' and '-' (it names files and run.h5 groups)
    double pressure_Pa = 0;  ///< a jammed state: prepared and pre-sheared at this pressure, sheared at the volume reached
    /// A state at a volume fraction (above or below jamming): prepared and pre-sheared at the scene's
    /// shear.pressure_MPa, brought to phi affinely over the transient (ShearConfig::phi) and sheared there.
    double phi = 0;
};

struct ShearStatesScene {
    ShearScene shear;  ///< every [shear] key as the shear protocol reads it; each state overrides its volume
    std::vector<ShearState> states;
    /// The shear scene of one state: shear with the state's pressure, or with its phi (common_phi off).
    ShearScene state_scene(const ShearState& s) const;
};

struct ShearStatesSummary {
    /// T_eff and T_k of one (model, rate) against the states' mean volume fractions: log_trend of each
    /// (d ln T / d phi), over the states where the value is finite and positive.
    struct PhiTrend {
        std::string model;
        double inertial_number = 0;
        std::vector<double> phi, T_eff, T_eff_err, T_k, T_k_err;  ///< per state, in scene order
        Trend T_eff_trend, T_k_trend;
    };
    std::vector<ShearState> states;
    std::vector<ShearSummary> summaries;  ///< per state, in scene order
    std::vector<PhiTrend> trends;         ///< per model and rate
    /// states, their shear results (each as the shear protocol's, without its table), the rate-independence
    /// verdicts per state and model, the trends against phi, and the table.
    nlohmann::json to_json() const;
    std::string table() const;
};

/// [shear] as read_shear_scene reads it (shear.phi refused: the states set the volumes) and every
/// [states.<name>] with pressure_MPa or phi.
ShearStatesScene read_shear_states_scene(Scene& scene);
/// Every state's measure_shear, then the trends (nothing written).
ShearStatesSummary measure_shear_states(const ShearStatesScene& cfg, bool quiet);
/// The protocol: measure_shear_states; each state's series into run.h5 and its files under the state's
/// name; the table on stdout.
ShearStatesSummary run_shear_states_protocol(const ShearStatesScene& cfg, RunContext& ctx);

}  // namespace edwards
