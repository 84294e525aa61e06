// The anneal protocol as a scene: schedule keys in a stated energy unit, outputs, the comparison with shear.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "edwards/protocol/Anneal.hpp"

namespace edwards {

class Scene;
class H5Output;

struct AnnealScene {
    AnnealConfig config;                        ///< steps already multiplied by steps_scale; T in energy_unit
    double steps_scale = 1;                     ///< 1: the seed's 40e6 iterations per leg
    double T_eff = 2.8e-5;                      ///< [energy_unit]
    std::optional<double> sheared_mean_energy;  ///< <E> of a shear run at the same phi and N [energy_unit]
    std::optional<double> sheared_energy_std;   ///< its standard deviation (the distribution's width)
    double checkpoint_seconds = 300;            ///< wall time between checkpoints of a running job
};

/// Declare and read every key of [prepare] and [anneal] (and [material]); the schedule is
/// built and validated here, in the scene's energy unit. Keys: see protocols/anneal_seed.toml.
AnnealScene read_anneal_scene(Scene& scene);

/// Run it, write the series and end states into `h5`, return the "results" part of
/// summary.json and print the table of the paths' final energies on stdout.
/// With `checkpoint`, the jobs checkpoint and resume (run_anneal); its interval_seconds is
/// taken from the scene.
nlohmann::json run_anneal_protocol(const AnnealScene& cfg, const std::filesystem::path& out_dir, H5Output& h5,
                                   bool quiet, const CheckpointOptions* checkpoint = nullptr);

}  // namespace edwards
