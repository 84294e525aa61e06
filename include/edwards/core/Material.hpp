// The SI material block and the reduced unit system, with conversions both ways.
#pragma once
#include <cmath>
#include <numbers>

namespace edwards {

/// Material of the grains in SI units. Defaults: glass-like beads.
struct Material {
    double shear_modulus = 29e9;   ///< G [Pa]
    double poisson_ratio = 0.2;    ///< nu [-], in (-1, 0.5)
    double density = 2.6e3;        ///< rho [kg/m^3]
    double radius_large = 1e-4;    ///< R_L [m]
    double radius_ratio = 0.818;   ///< R_S / R_L [-], in (0, 1]

    /// Throws InputError if a value is out of range (message names the key).
    void validate() const;
};

/// Reduced units. Length: the large diameter d = 2 R_L. Stress: the shear
/// modulus G. Density: rho. Hence
///   mass   m0 = rho d^3,           time  t0 = d sqrt(rho / G),
///   energy e0 = G d^3,             force f0 = G d^2,
///   velocity v0 = sqrt(G / rho),   stiffness (force/length) G d.
/// A reduced value times the unit gives SI; SI divided by the unit gives reduced.
struct Units {
    double length;    ///< [m]
    double stress;    ///< [Pa]
    double density;   ///< [kg/m^3]

    explicit Units(const Material& m)
        : length(2.0 * m.radius_large), stress(m.shear_modulus), density(m.density) {}

    double mass() const { return density * length * length * length; }
    double time() const { return length * std::sqrt(density / stress); }
    double energy() const { return stress * length * length * length; }
    double force() const { return stress * length * length; }
    double velocity() const { return std::sqrt(stress / density); }
    double rate() const { return 1.0 / time(); }
};

/// Reduced elastic constants of a material (in units of G).
struct ReducedElastic {
    double E_star;   ///< E* = G / (1 - nu) for identical grains [G]
    double G_star;   ///< G* = G / (2 (2 - nu)) for identical grains [G]
    double nu;

    explicit ReducedElastic(double poisson_ratio)
        : E_star(1.0 / (1.0 - poisson_ratio)),
          G_star(1.0 / (2.0 * (2.0 - poisson_ratio))),
          nu(poisson_ratio) {}
};

inline double sphere_volume(double radius) {
    return 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

}  // namespace edwards
