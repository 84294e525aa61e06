// The anneal protocol (library part): a prepared frictionless packing annealed along a branched (T*, T_aux)
// schedule.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "edwards/analysis/SeriesError.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"
#include "edwards/sampler/ScheduleTree.hpp"

namespace edwards {

/// The unit of T*, T_aux, T_eff and of the reported energies in a scene.
///  - seed: the seed paper's unitless numbers. One unit is E_prepared / seed_mean_energy,
///    E_prepared the Hertz energy of the prepared packing: the seed quotes the sheared
///    system's mean energy, <E> = 8.4e-4, for the same system, and the sheared states at a
///    vanishing rate are near-jammed states at the packing's volume fraction. The seed's
///    unit-free ratios (T*/<E>, T_aux/T*, T*/T_eff) are then reproduced exactly; the
///    assumption is <E>_shear = E_prepared (replace it by a shear run's <E> with "J").
///  - G_d3: the engine's reduced energy G d_L^3.
///  - J: joule.
enum class EnergyUnit { seed, G_d3, J };

/// One branch of the scene's schedule, in the scene's energy unit.
struct AnnealBranchSpec {
    std::string name;
    std::vector<ScheduleSegment> segments;
    bool descent = true;  ///< end with T_aux -> 0 exactly (EdwardsSampler::descend)
};

/// Typed configuration (reduced units unless marked).
struct AnnealConfig {
    PrepareConfig prepare;  ///< one frictionless pressure (prepare.pressures_Pa[0])
    EnergyUnit energy_unit = EnergyUnit::seed;
    double seed_mean_energy = 8.4e-4;    ///< [seed unit] anchor of EnergyUnit::seed
    TemperaturePoint trunk_start;        ///< [energy_unit]
    std::vector<ScheduleSegment> trunk;  ///< [energy_unit]
    std::vector<AnnealBranchSpec> branches;
    double c_factor = 1.0;                   ///< c = c_factor / k_ref (jammed_energy_constant)
    double friction_per_contact_time = 0.5;  ///< Langevin gamma t_c (t_c: Hertz contact time at the pressure)
    SamplerParams sampler;                   ///< friction is set from friction_per_contact_time
    DescentParams descent;
    double hessian_zero_tol = 1e-9;
    double skin = 0.1;           ///< [d_L]
    int replicas = 2;            ///< independent noise streams from the same packing
    int threads = 0;             ///< 0: all cores
    double tail_fraction = 0.1;  ///< last part of a branch path averaged for <E> (blocking)
    /// > 0: the prepared packing is brought to this volume fraction (rescale_to_phi) before
    /// sampling, e.g. the sheared system's, so that both are compared at the same volume.
    double target_phi = 0;
};

/// One branch of one replica.
struct AnnealBranchResult {
    std::string name;
    std::vector<SamplerSample> series;
    DescentResult descent;
    HessianReport hessian;
    bool descended = false;
    double E_annealed = 0;        ///< E before the descent [G d^3]
    SeriesError E_tail;           ///< <E> over the last tail_fraction of the path [G d^3]
    std::vector<Vec3> positions;  ///< end state (wrapped) [d_L]
    double wall_seconds = 0;
};

struct AnnealReplicaResult {
    int replica = 0;
    std::uint64_t noise_seed = 0;
    std::vector<SamplerSample> trunk;
    std::vector<Vec3> trunk_positions;  ///< state at the end of the trunk [d_L]
    std::vector<AnnealBranchResult> branches;
    double trunk_wall_seconds = 0;
};

struct AnnealResult {
    PreparedPacking packing;
    double E_prepared = 0;    ///< [G d^3]
    HessianReport prepared_hessian;  ///< of the prepared packing (mean_log_lambda: compare end states)
    double energy_unit = 1;   ///< one scene energy unit in G d^3
    double c = 0;             ///< [1/(G d)]
    double contact_time = 0;  ///< t_c [t0]
    double friction = 0;      ///< gamma [1/t0]
    ScheduleTree schedule;    ///< in G d^3
    std::vector<AnnealReplicaResult> replicas;
    long total_steps = 0;    ///< MD steps over all replicas and branches
    long steps_resumed = 0;  ///< of them, done before a resume (loaded from checkpoints)
    double wall_seconds = 0;
};

/// Prepare the packing, map the schedule to G d^3, run every replica's trunk and then every
/// (replica, branch) on threads (results do not depend on the thread count), descend and
/// analyse the end states. `progress(steps_done, steps_total)` is called from the calling
/// thread about twice a second. With `checkpoint` (CheckpointOptions), every job (a replica's
/// trunk, a (replica, branch)) checkpoints into checkpoint->dir, a stop request checkpoints and
/// throws Interrupted, and a resumed run ends bitwise as an uninterrupted one (the preparation,
/// deterministic, is recomputed; so are the descents and Hessians of finished branches).
AnnealResult run_anneal(const AnnealConfig& cfg, const std::function<void(long, long)>& progress = nullptr,
                        const CheckpointOptions* checkpoint = nullptr);

/// One scene energy unit in G d^3 (for EnergyUnit::seed, E_prepared / seed_mean_energy).
double energy_unit_in_reduced(EnergyUnit unit, double seed_mean_energy, double E_prepared, const Units& u);
/// "seed", "G_d3", "J".
std::string to_string(EnergyUnit unit);

}  // namespace edwards
