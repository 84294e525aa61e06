// A state of a shear_states scene taken from an earlier run's summary.json instead of being run
// ([states.<name>] from = "PATH"), and the numbers of each state that the trends against phi use. A sweep
// too long for one machine session is run one state at a time (only_state = "<name>") and put back
// together: the combined summary is bitwise the one-run summary, each loaded state marked with its
// file and the engine that measured it.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/protocol/ShearSummary.hpp"

namespace edwards {

class Scene;

/// One (model, rate) of a state, as the trends against phi read it.
struct ShearTrendPoint {
    std::string model;
    double inertial_number = 0, shear_rate = 0, phi_mean = 0;
    double T_eff = 0, T_eff_err = 0, T_k = 0, T_k_err = 0;  ///< T_k of the large species
};

/// The points of a state run here.
std::vector<ShearTrendPoint> trend_points(const ShearSummary& s);

/// A state read from an earlier run.
struct LoadedShearState {
    std::string file;
    nlohmann::json engine;    ///< of the run that measured it (its summary's "engine")
    nlohmann::json entry;     ///< its results.states[] entry, verbatim (with its "table")
    nlohmann::json verdicts;  ///< its results.rate_independence entries, verbatim
    std::vector<ShearTrendPoint> points;
};

/// State `name` from the shear_states summary at `file` (key `key` names it in errors). The run that
/// wrote it must have had this scene's results fingerprint but for the other states, only_state and
/// the state's own `from`; InputError names the file, the key and what differs.
LoadedShearState load_shear_state(const std::filesystem::path& file, const std::string& name, const std::string& key,
                                  const Scene& scene);

}  // namespace edwards
