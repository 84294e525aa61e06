// The shear protocol as a scene: models x shear rates x replicas, T_eff estimators, sweep report.
#pragma once
#include <string>
#include <vector>

#include "edwards/protocol/RunContext.hpp"
#include "edwards/protocol/Shear.hpp"
#include "edwards/protocol/ShearTarget.hpp"
#include "edwards/protocol/ShearSummary.hpp"

namespace edwards {

class Scene;

struct ShearScene {
    ShearConfig base;                    ///< shear_rate, frictional and seed set per job
    std::size_t n = 1000;                ///< spheres
    std::vector<std::string> models;     ///< "frictionless", "frictional"
    std::vector<double> inertial_numbers = {1e-3};  ///< I = gamma_dot d sqrt(rho / P)
    /// > 0: the P of I = gamma_dot d sqrt(rho / P) [Pa] (scene key shear.rate_pressure_MPa, read only
    /// when given); 0: the shear's pressure. Lets states at several pressures share one shear rate.
    double rate_pressure_Pa = 0;
    double quasi_static_max_I = 1e-2;    ///< warn above this inertial number
    std::vector<double> tracer_force_over_Pd2;  ///< per tracer set, F / (P d_L^2)
    int replicas = 1;                    ///< independent packings, pooled tracers
    /// Shear every replica of a (model, rate) at one volume fraction: the mean of the volumes their
    /// pressure-controlled pre-shears reach (run_preshear first, then each run at ShearConfig::phi).
    /// Without it each replica keeps its own volume, and the pooled distributions mix volumes.
    bool common_phi = false;
    int threads = 0;
    int energy_bins = 50;
    /// Wall time between checkpoints of a running job [s] (scene key shear.checkpoint_seconds, read
    /// only when given; it does not change results).
    double checkpoint_seconds = 300;
    /// Measure each (model, rate) until T_eff (and/or <E>) reaches a relative error, within a budget.
    ShearTarget target;
};

/// Every key of [shear] (and [material], seed, output.trajectory_every); defaults: ShearScene's and
/// ShearConfig's (read_shear_config).
ShearScene read_shear_scene(Scene& scene);
/// The volume keys of a shear under `prefix` ("shear." or "verify.shear."): `common_phi` (default
/// c.common_phi) or `phi` (then common_phi is off; both set true is refused), either needing
/// `equilibration_strain` > 0, which must already be in c.base.
void read_volume_keys(Scene& scene, const std::string& prefix, ShearScene& c);
/// The target keys (shear.target_rel_error, shear.target_rel_error_E, shear.max_measure_strain,
/// shear.max_wall_seconds), read only when given; c.base.measure_strain must already be read.
void read_target_keys(Scene& scene, ShearScene& c);
/// The sweep's runs and estimates (nothing written; progress on stderr unless quiet). With
/// `checkpoint` (enabled) every job checkpoints into its directory, under names starting with `name`
/// (a state of shear_states; empty for the shear protocol), and a resume continues them: the result
/// is bitwise that of an uninterrupted run.
ShearSummary measure_shear(const ShearScene& cfg, bool quiet, const CheckpointOptions* checkpoint = nullptr,
                           const std::string& name = "");
/// The protocol: measure_shear, its series into run.h5 and its table on stdout.
ShearSummary run_shear_protocol(const ShearScene& cfg, RunContext& ctx);

}  // namespace edwards
