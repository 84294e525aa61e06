// N spheres in structure-of-arrays form; spins and torques exist only for frictional scenes.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Particle state in reduced units (length d_L, mass rho d_L^3, time d_L sqrt(rho/G)).
/// Velocities are peculiar velocities: relative to the streaming profile
/// u(y) = shear_rate * y e_x of a Lees-Edwards box (identical to lab velocities
/// when the box is not sheared).
struct Particles {
    std::vector<Vec3> x;        ///< positions [d_L]
    std::vector<Vec3> v;        ///< peculiar velocities [d_L / t0]
    std::vector<Vec3> f;        ///< forces [G d_L^2]
    std::vector<double> radius; ///< [d_L]
    std::vector<double> mass;   ///< [rho d_L^3]
    std::vector<int> species;   ///< 0 = large, 1 = small (or any label from a file)
    std::vector<std::int64_t> id;          ///< original index (file / creation order)
    std::vector<Eigen::Vector3i> image;    ///< periodic images crossed (for unwrapping)
    std::vector<Vec3> omega;    ///< angular velocities [1/t0]; empty unless rotational
    std::vector<Vec3> torque;   ///< torques [G d_L^3]; empty unless rotational
    std::vector<Vec3> f_ext;    ///< constant external forces [G d_L^2]; empty unless a scene applies them

    std::size_t size() const { return x.size(); }
    bool rotational() const { return !omega.empty() || (size() == 0 && m_rotational); }

    /// Append one particle at rest.
    void add(const Vec3& position, double r, double m, int sp);
    /// Allocate spins and torques (frictional scenes only).
    void enable_rotation();
    /// Moment of inertia of a solid sphere, (2/5) m R^2.
    double inertia(std::size_t i) const { return 0.4 * mass[i] * radius[i] * radius[i]; }
    double max_radius() const;
    /// Reorder every array so that new index k holds old particle order[k].
    void permute(const std::vector<std::uint32_t>& order);
    /// Total momentum (peculiar) [rho d^3 * d/t0].
    Vec3 momentum() const;
    /// Kinetic energy of the peculiar (and rotational) motion [G d^3].
    double kinetic_energy() const;

private:
    bool m_rotational = false;
};

}  // namespace edwards
