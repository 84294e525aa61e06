// The anneal protocol as a scene: schedule keys in a stated energy unit, outputs, the comparison with shear.
#pragma once
#include <optional>

#include "edwards/protocol/Anneal.hpp"
#include "edwards/protocol/AnnealSummary.hpp"
#include "edwards/protocol/RunContext.hpp"

namespace edwards {

class Scene;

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

/// Run it, write the series and end states into ctx.h5 and print the table of the paths' final
/// energies on stdout; the summary's to_json is the "results" part of summary.json. With
/// ctx.checkpoint, the jobs checkpoint and resume (run_anneal); its interval_seconds is taken from
/// the scene.
AnnealSummary run_anneal_protocol(const AnnealScene& cfg, RunContext& ctx);

}  // namespace edwards
