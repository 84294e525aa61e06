// The anneal protocol's result, typed: the run's end states per path, in the scene's energy unit.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "edwards/protocol/Anneal.hpp"

namespace edwards {

class H5Output;

struct AnnealSummary {
    /// The scene's energy unit: its name, and conversions from reduced energies.
    struct EnergyScale {
        std::string name;
        double in_G = 1;  ///< one scene unit in G d^3
        double in_J = 1;  ///< ... in J
        double operator()(double reduced) const { return reduced / in_G; }
    };

    AnnealConfig config;                        ///< as run (steps scaled, T in the scene's unit)
    double steps_scale = 1;
    double T_eff = 0;                           ///< [scene unit]
    std::optional<double> sheared_mean_energy;  ///< [scene unit]
    std::optional<double> sheared_energy_std;   ///< [scene unit]
    AnnealResult result;
    EnergyScale unit;

    /// results of summary.json.
    nlohmann::json to_json() const;
    /// run.h5: the prepared packing, every (replica, branch) series in SI and their end states.
    void write_h5(H5Output& h5) const;
    /// dir/end_states/anneal_prepared and anneal_r<replica>_<path> (.xyz and .data, SI): the packing
    /// annealed and every path's end state, particles in the packing's order.
    void write_end_states(const std::filesystem::path& dir) const;
    /// The printed table: one row per path, then the legend.
    std::string table() const;
};

}  // namespace edwards
