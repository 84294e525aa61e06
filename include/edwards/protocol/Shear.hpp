// The shear stage: constant-volume Lees-Edwards shear of a prepared packing, with tracers under a force.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/sampler/SamplerTypes.hpp"

namespace edwards {

class ArchiveReader;
class ArchiveWriter;

/// A set of tracers pulled along +z by a constant force (reduced units G d_L^2).
/// Members: species (-1 = any) and a random fraction of them, or explicit ids.
struct TracerSet {
    std::string name;
    int species = -1;
    double fraction = 1.0;
    std::vector<std::int64_t> ids;  ///< if not empty, exactly these particles
    double force = 0.0;             ///< F along z on each member [G d_L^2]
};

struct ShearConfig {
    Material material;
    bool frictional = false;
    double mu = 0.3;
    double restitution = 0.5;        ///< sets gamma_n (and gamma_t) of ViscousDamping
    double pressure_Pa = 10e6;       ///< target of the pressure-controlled pre-shear stage
    double shear_rate = 1e-5;        ///< gamma_dot [1/t0]
    double dt_fraction = 0.04;       ///< dt = dt_fraction * Hertz contact time at pressure_Pa
    double skin = 0.1;               ///< [d_L]
    double preshear_strain = 1.0;    ///< pressure-controlled stage (0: none)
    double barostat_time = 200.0;    ///< Berendsen time of the pre-shear stage, in contact times
    double equilibration_strain = 0.5;  ///< constant-volume transient discarded
    /// > 0: the volume fraction of the constant-volume stages. The state left by the pre-shear is
    /// brought to it affinely (box and positions, like the barostat) over the first half of the
    /// transient (equilibration_strain > 0 required), e.g. a common phi for every replica (run_preshear).
    double phi = 0;
    double measure_strain = 5.0;     ///< constant-volume measurement
    int samples = 2000;              ///< samples over the measurement
    std::vector<TracerSet> tracers;
    /// ShearRecord::z of the tracers only (tracer_set >= 0), the others' left empty: the tracers' are
    /// all the estimators read; at N = 10^6 and 80 samples the series are 0.64 GB, 0.16 GB of them the
    /// tracers' in the scale scene (scene key shear.z_series = "tracers"; default "all").
    bool z_tracers_only = false;
    int trajectory_every = 0;        ///< keep positions/velocities every this many samples (0: none)
    int xyz_every = 0;               ///< keep frames for the extended XYZ trajectory every this many samples (0: none)
    /// Every this many samples (0: never), a copy of the sheared state is quenched by FIRE on the
    /// frictionless Hertz energy at its box and strain, without tracer forces: its "inherent
    /// structure", the force-balanced state the flat sampler's T_aux -> 0 descent compares with.
    int quench_every = 0;
    /// The box the copies are quenched in: false, the sheared box at its strain; true, the cubic box
    /// of the enumeration and the exchange sampler: the copy is first unstrained affinely by the offset
    /// brought into [-Lx/2, Lx/2) (x -= (offset / Ly) y; the images of the sheared lattice map onto
    /// those of the unsheared one), then quenched at offset 0. The copies are then taken once per
    /// strain unit, at the first sample after the offset passes through 0 (quench_every > 0 only
    /// switches them on), so that the affine step is at most one sample's strain. At small N the two
    /// boxes have different states; at large N the offset's effect vanishes.
    bool quench_unstrained = false;
    double quench_force_tol = 1e-8;  ///< FIRE stops at max |F_i| < this * mean contact force
    std::uint64_t seed = 1;
    /// Not empty: the packing is compressed to pressure_Pa from this file (PrepareConfig::from, scene
    /// key prepare.from) instead of from a random start. Read by the protocols, not by run_shear.
    std::filesystem::path from;
};

/// Raw record of a shear run, reduced units; sample k at time t[k] since the measurement began.
struct ShearRecord {
    double dt = 0, dt_sample = 0, shear_rate = 0;
    double phi = 0, volume = 0;      ///< of the measured (constant-volume) state
    double preshear_phi_start = 0;   ///< phi before the pressure-controlled stage
    double preshear_pressure_end = 0;
    long steps = 0;
    std::vector<double> t, energy, pressure, pressure_static, shear_stress, Z, strain;
    std::vector<std::vector<double>> T_k;            ///< [species][sample], (m/3)<|c|^2>
    std::vector<Mat3> stress;                        ///< total stress tensor per sample (positive compressive)
    std::vector<std::vector<double>> z;              ///< [id][sample] unwrapped z (ShearConfig::z_tracers_only: empty but the tracers')
    std::vector<int> species;                        ///< by id
    std::vector<double> mass;                        ///< by id
    std::vector<double> radius;                      ///< by id [d_L]
    std::vector<int> tracer_set;                     ///< by id: index into cfg.tracers, -1 if none
    /// Trajectory frames (only when cfg.trajectory_every > 0), particles in id order, wrapped.
    std::vector<std::vector<Vec3>> frame_x, frame_v;  ///< [d_L], lab velocities [d_L/t0]
    std::vector<Mat3> frame_box;                      ///< box vectors as rows [d_L]
    std::vector<long> frame_step;
    /// Per frame, by id: the H5MD image, unwrapped = x + image . box rows (LeesEdwardsImages).
    std::vector<std::vector<Eigen::Vector3i>> frame_image;
    /// Extended XYZ trajectory frames (only when cfg.xyz_every > 0), as frame_x, frame_v and
    /// frame_step are for the H5MD trajectory; xyz_box holds the box vectors as columns [d_L].
    std::vector<std::vector<Vec3>> xyz_x, xyz_v;
    std::vector<Mat3> xyz_box;
    std::vector<long> xyz_step;
    /// The state at the end of the measurement, particles in id order: wrapped positions [d_L], lab
    /// velocities [d_L/t0], box vectors as columns [d_L] (b = (offset, Ly, 0)). Empty for run_preshear.
    std::vector<Vec3> end_x, end_v;
    Mat3 end_box = Mat3::Zero();
    /// Inherent structures (cfg.quench_every): Hertz energy [G d^3], pressure and shear stress
    /// [G] of the quenched copies, the sample index they were taken at, and whether FIRE converged.
    std::vector<double> quenched_energy, quenched_pressure, quenched_shear_stress;
    std::vector<long> quenched_sample;
    std::vector<int> quenched_converged;
    long quench_iterations = 0;  ///< FIRE iterations of all the quenches (0: no FIRE ran)
    double wall_seconds = 0;
};

/// A shear run that can measure longer: built, it runs run_shear's stages (pre-shear, transient and
/// cfg.samples samples over cfg.measure_strain) into record(); extend() then continues the
/// measurement at the same sample spacing, bitwise as one longer loop would have. Used by the
/// shear protocol's stop at a target error (ShearTarget); run_shear is ShearRun(...).take_record().
///
/// Checkpoints. With a RunControl the measurement looks at the control at every sample boundary:
/// after `checkpoint_seconds` of wall time it calls `checkpoint` (where save() captures the run
/// exactly), and on a stop request it returns with the measurement unfinished (samples_due() > 0;
/// finish() continues it). A run saved, loaded into a ShearRun built from the archive and continued
/// is bitwise the uninterrupted one. The pre-shear and the transient are not checkpointed: a stop
/// there throws Interrupted (the job starts again).
class ShearRun {
public:
    ShearRun(const ShearConfig& cfg, Particles p, const PeriodicBox& box);
    /// The pre-shear and the transient under `control` (a stop request throws Interrupted); the first
    /// cfg.samples samples are then due: finish() measures them.
    ShearRun(const ShearConfig& cfg, Particles p, const PeriodicBox& box, const RunControl& control);
    /// The run save() wrote, for the same cfg (InputError naming the archive and the record when the
    /// state does not fit: another contact model, sizes, counters out of range).
    ShearRun(const ShearConfig& cfg, ArchiveReader& a);
    ~ShearRun();
    ShearRun(const ShearRun&) = delete;
    ShearRun& operator=(const ShearRun&) = delete;

    /// `samples` (>= 1) more samples appended to record(): its series, frames, quenches, end state,
    /// steps and wall_seconds follow.
    void extend(long samples);
    /// As extend(samples), under `control`: false when a stop request left samples due.
    bool extend(long samples, const RunControl& control);
    /// The samples still due of the measurement in progress (one a stop interrupted, or the first
    /// of a run built with a control; 0: none).
    long samples_due() const;
    /// Continue the measurement in progress to its end (none: nothing to do); false when stopped again.
    bool finish(const RunControl& control);
    /// The whole state between two samples (particles, box, neighbour list, contact histories,
    /// counters, images, the record so far), bitwise.
    void save(ArchiveWriter& a) const;
    const ShearRecord& record() const;
    /// The record, moved out: the run is spent.
    ShearRecord take_record();

    struct Impl;  ///< the state between blocks, typed by contact model (Shear.cpp)

private:
    std::unique_ptr<Impl> m;
};

/// Shear a prepared packing (positions, radii, masses; spins allocated if frictional).
ShearRecord run_shear(const ShearConfig& cfg, Particles p, const PeriodicBox& box);

/// Only the pressure-controlled pre-shear of run_shear (bitwise the same stage): a record with phi
/// (the volume fraction it reached), volume, preshear_phi_start, preshear_pressure_end, steps. With a
/// control, a stop request throws Interrupted.
ShearRecord run_preshear(const ShearConfig& cfg, Particles p, const PeriodicBox& box,
                         const RunControl* control = nullptr);

/// Members of each tracer set (ids), drawn reproducibly from cfg.seed; sets are disjoint.
std::vector<std::vector<std::int64_t>> assign_tracers(const ShearConfig& cfg, const Particles& p);

}  // namespace edwards
