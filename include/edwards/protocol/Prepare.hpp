// The prepare protocol: bidisperse Hertz(-Mindlin) packings compressed to target pressures.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/integrate/Fire.hpp"

namespace edwards {

/// Typed configuration of the prepare protocol (SI where marked, else reduced).
struct PrepareConfig {
    Material material;
    std::size_t n = 1000;
    double small_fraction = 0.5;
    std::vector<double> pressures_Pa = {1e6, 10e6, 100e6};
    bool frictional = false;
    double mu = 0.3;                 ///< Coulomb coefficient (frictional)
    double restitution = 0.5;        ///< sets the damping of frictional relaxation
    std::string route = "sequential";  ///< "sequential": each pressure from the previous; "independent"
    double phi_start = 0.3;          ///< volume fraction of the random start
    double pressure_tol = 1e-4;      ///< |P - P_t| / P_t
    double force_tol = 1e-9;         ///< max |F_i| / mean contact force
    double skin = 0.1;               ///< Verlet skin [d_L]
    std::uint64_t seed = 1;
    /// Not empty: the compression starts from this file's packing (read_packing_file, N = n) instead
    /// of a random one (scene key prepare.from); seed, small_fraction and phi_start are then unused.
    std::filesystem::path from;
};

/// Everything reported for one packing (reduced units unless the name says SI).
struct PackingReport {
    double target_pressure_Pa = 0;
    double phi = 0;
    double pressure = 0;              ///< static pressure [G]
    Mat3 stress = Mat3::Zero();       ///< static stress tensor, sum r (x) F / V [G] (positive = compressive)
    double Z = 0, Z_without_rattlers = 0, rattler_fraction = 0;
    double energy_per_particle = 0;   ///< [G d^3]
    double max_overlap_ratio = 0;     ///< max delta / R (smaller radius of the pair)
    double residual = 0;              ///< max |F_i| / mean contact force
    double box_length = 0;            ///< [d_L]
    bool converged = false;
    int cycles = 0;
    long fire_iterations = 0;
    double wall_seconds = 0;
    std::vector<double> phi_history, pressure_history;  ///< compression path [-, G]
};

struct PreparedPacking {
    PackingReport report;
    Particles particles;
    PeriodicBox box{1.0};
};

/// Run the protocol: one packing per target pressure.
std::vector<PreparedPacking> run_prepare(const PrepareConfig& cfg);

/// A frictionless packing brought to volume fraction `phi`: box and positions scaled isotropically,
/// then relaxed by FIRE to cfg.force_tol. For comparisons at a fixed volume (the anneal at the
/// sheared system's phi). Its report's state is recomputed (phi, pressure, stress, Z, energy, residual,
/// converged); the compression history (phi_history, cycles) stays the original compression's, and
/// fire_iterations and wall_seconds add the relaxation. InputError for a frictional packing or phi
/// outside (0, 1).
PreparedPacking rescale_to_phi(const PreparedPacking& packing, double phi, const PrepareConfig& cfg);

}  // namespace edwards
