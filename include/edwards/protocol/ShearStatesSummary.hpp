// The shear_states protocol's result, typed: per state the shear protocol's summary, and the trends of
// T_eff and T_k against the states' volume fractions.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/analysis/Trend.hpp"
#include "edwards/protocol/ShearStatePiece.hpp"
#include "edwards/protocol/ShearSummary.hpp"

namespace edwards {

/// One state of the sweep: exactly one of pressure_Pa and phi is set (> 0).
struct ShearState {
    std::string name;        ///< [states.<name>]: letters, digits, '_' and '-' (it names files and run.h5 groups)
    double pressure_Pa = 0;  ///< a jammed state: prepared and pre-sheared at this pressure, sheared at the volume reached
    /// A state at a volume fraction (above or below jamming): prepared and pre-sheared at the scene's
    /// shear.pressure_MPa, brought to phi affinely over the transient (ShearConfig::phi) and sheared there.
    double phi = 0;
    /// [states.<name>] from = "PATH": the state is not run but taken from that earlier run's summary.json
    /// (read and checked with the scene: ShearStatePiece.hpp).
    std::string from;
    std::optional<LoadedShearState> loaded;
};

struct ShearStatesSummary {
    /// T_eff and T_k of one (model, rate) against the states' mean volume fractions: log_trend of each
    /// (d ln T / d phi), over the states where the value is finite and positive.
    struct PhiTrend {
        std::string model;
        double inertial_number = 0;
        std::vector<double> phi, T_eff, T_eff_err, T_k, T_k_err;  ///< per state, in scene order
        bool one_shear_rate = false;  ///< every state sheared at the same gamma_dot (shear.rate_pressure_MPa)
        Trend T_eff_trend, T_k_trend;
    };
    std::vector<ShearState> states;
    /// Per state, in scene order: the shear protocol's summary where the state ran here, empty where it
    /// was taken from an earlier run (ShearState::loaded).
    std::vector<std::optional<ShearSummary>> summaries;
    std::vector<PhiTrend> trends;  ///< per model and rate
    /// states, their shear results (each as the shear protocol's, its table apart; a loaded state's as its
    /// file holds them, with the file and its engine), the rate-independence verdicts per state and model,
    /// the trends against phi, and the table.
    nlohmann::json to_json() const;
    std::string table() const;
};

}  // namespace edwards
