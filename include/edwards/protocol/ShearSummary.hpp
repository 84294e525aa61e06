// The shear protocol's result, typed: per (model, rate) the T_eff estimators and state averages, the rate sweep.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/analysis/Blocking.hpp"
#include "edwards/analysis/Response.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/protocol/Shear.hpp"
#include "edwards/protocol/ShearTarget.hpp"

namespace edwards {

class H5Output;

/// Reduced units throughout (G d_L^3, G, t0, d_L) unless a name says SI; the JSON view converts.
struct ShearSummary {
    /// The quenched copies of the sheared states (ShearConfig::quench_every), pooled over replicas.
    struct InherentStructures {
        std::size_t count = 0;
        int converged = 0;
        BlockingResult energy, pressure, shear_stress;  ///< [G d^3], [G], [G]
        double E_min = 0, E_max = 0;                    ///< [G d^3]
        std::vector<double> energies;                   ///< every quench's E, replica by replica [G d^3]
        bool cubic = false;                             ///< quenched in the cubic box (ShearConfig::quench_unstrained)
    };
    /// One tracer species (large, small) among the tracers forced like the first set.
    struct Species {
        std::optional<ResponseEstimate> estimate;  ///< only with at least 2 such tracers
        std::optional<BlockingResult> T_k;         ///< kinetic temperature (m/3)<|c|^2> [G d^3]
    };
    /// One (model, inertial number), its replicas pooled.
    struct Run {
        std::string model;
        double inertial_number = 0;
        double shear_rate = 0;                 ///< gamma_dot [1/t0]
        ResponseEstimate estimate;             ///< every tracer forced like the first set
        std::vector<std::pair<std::string, ResponseEstimate>> tracer_sets;  ///< per set, in scene order
        std::array<Species, 2> species;        ///< large, small
        BlockingResult energy, pressure, shear_stress, Z;  ///< blocking over time within replicas, pooled
        std::optional<InherentStructures> inherent_structures;  ///< none below 2 quenches
        double phi = 0;                        ///< the first replica's measured volume fraction
        double phi_mean = 0;                   ///< over replicas
        std::vector<double> phi_replicas;
        bool common_phi = false;
        std::vector<double> phi_after_preshear;  ///< with common_phi: the volumes the pre-shears reached
        double phi_before_preshear = 0;        ///< the first replica's
        double strain = 0;                     ///< the first replica's total
        std::size_t replicas = 0;
        double wall_seconds_cpu = 0;
        std::optional<ShearTargetOutcome> target;  ///< only with ShearScene::target
        std::vector<double> energy_histogram_density, energy_histogram_edges;  ///< [1/(G d^3)], [G d^3]
        ShearRecord first_replica;             ///< its series and frames go to run.h5
        /// The large species' T_k and its error (NaN without one).
        double T_k_large() const;
        double T_k_large_err() const;
    };
    /// The chi-square test that one model's T_eff does not depend on the rate (at least 2 rates).
    struct RateSweep {
        std::string model;
        Consistency test;
    };

    Material material;
    double pressure = 0;  ///< the target pressure [G]
    /// Empty for the shear protocol; a state's name in shear_states: the run names of run.h5 and of the
    /// written files are then <label>_<model>_I<I> (run_name).
    std::string label;
    std::vector<Run> runs;  ///< models x inertial numbers, in scene order
    std::vector<RateSweep> rate_sweep;

    const Run& first() const { return runs.front(); }
    /// results of summary.json: the first run's keys at the top level, "runs", "rate_sweep", "table".
    nlohmann::json to_json() const;
    /// One run's JSON (the entries of "runs").
    nlohmann::json run_json(const Run& r) const;
    /// run.h5: shear/<model>_I<I> series, inherent structures and trajectories of the first replicas.
    void write_h5(H5Output& h5) const;
    /// dir/end_states/shear_<model>_I<I>.xyz and .data: the first replica's state at the end of the
    /// measurement (SI, its sheared box tilted by the Lees-Edwards offset, lab velocities).
    void write_end_states(const std::filesystem::path& dir) const;
    /// dir/trajectories/shear_<model>_I<I>.xyz: the first replica's extended XYZ trajectory (SI, one
    /// frame every output.xyz_every samples, the sheared cell as Lattice), when it has frames.
    void write_xyz_trajectories(const std::filesystem::path& dir) const;
    /// <model>_I<I>, after "<label>_" when there is a label.
    std::string run_name(const Run& r) const;
    /// write_h5, write_end_states and write_xyz_trajectories: every file a shear run writes.
    void write_outputs(H5Output& h5, const std::filesystem::path& dir) const;
    /// The printed table: one line per run.
    std::string table() const;
};

}  // namespace edwards
