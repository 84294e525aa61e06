// Test support for the hard cases: packings prepared at a pressure, the contact models, random
// velocities, force checks, a sparse set of spheres and the PhysicsError of one force pass.
#pragma once
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/TimeStep.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/Prepare.hpp"

namespace edwards::test {

inline const ReducedElastic k_glass(0.2);  // the default material (nu = 0.2), reduced units

/// One packing of n spheres of `material` prepared at P_Pa [Pa]; REQUIREs that it converged.
inline PreparedPacking prepare_one(std::size_t n, double P_Pa, bool frictional, std::uint64_t seed,
                                   const Material& material = Material{}) {
    PrepareConfig c;
    c.material = material;
    c.n = n;
    c.pressures_Pa = {P_Pa};
    c.frictional = frictional;
    c.seed = seed;
    auto out = run_prepare(c);
    REQUIRE(out.size() == 1);
    REQUIRE(out[0].report.converged);
    return out[0];
}

inline FrictionlessContact frictionless_model() { return FrictionlessContact{HertzNormal{k_glass.E_star}}; }

inline FrictionalContact frictional_model() {
    const double gamma = damping_from_restitution(0.5);
    return FrictionalContact{HertzNormal{k_glass.E_star}, ViscousDamping{gamma, gamma},
                             MindlinTangential{k_glass.G_star, 0.3}};
}

/// Random velocities (and spins, if allocated) with zero total momentum, scaled so
/// that the kinetic energy is `kinetic` [G d^3].
inline void give_random_velocities(Particles& p, double kinetic, std::uint64_t seed) {
    Random rng(seed);
    for (auto& v : p.v) v = Vec3(rng.normal(), rng.normal(), rng.normal());
    for (auto& w : p.omega) w = Vec3(rng.normal(), rng.normal(), rng.normal());
    double M = 0;
    for (double m : p.mass) M += m;
    const Vec3 vcm = p.momentum() / M;
    for (auto& v : p.v) v -= vcm;
    const double s = std::sqrt(kinetic / p.kinetic_energy());
    for (auto& v : p.v) v *= s;
    for (auto& w : p.omega) w *= s;
}

inline double max_force_norm(const Particles& p) {
    double m = 0;
    for (const auto& f : p.f) m = std::max(m, f.norm());
    return m;
}

inline bool all_finite(const Particles& p) {
    for (const auto& f : p.f)
        if (!f.allFinite()) return false;
    for (const auto& t : p.torque)
        if (!t.allFinite()) return false;
    return true;
}

/// A handful of well separated spheres in a periodic box (ids deliberately differ from indices).
inline Particles sparse_set(PeriodicBox& box) {
    box = PeriodicBox(6.0);
    Particles p;
    const double R = 0.5, r = 0.409;
    p.add(Vec3(0.5, 0.5, 0.5), R, sphere_volume(R), 0);
    p.add(Vec3(2.0, 0.5, 0.5), r, sphere_volume(r), 1);
    p.add(Vec3(0.5, 3.0, 0.5), R, sphere_volume(R), 0);
    p.add(Vec3(4.0, 4.0, 4.0), r, sphere_volume(r), 1);
    p.add(Vec3(3.0, 1.5, 4.5), R, sphere_volume(R), 0);
    p.add(Vec3(1.0, 4.5, 2.5), r, sphere_volume(r), 1);
    for (std::size_t k = 0; k < p.size(); ++k) p.id[k] = 100 + 7 * static_cast<std::int64_t>(k);
    return p;
}

/// Runs update + compute and returns the PhysicsError message ("" if none was thrown).
template <class Model>
inline std::string physics_error_of(const Model& model, Particles p, const PeriodicBox& box, double limit = -1) {
    ForceField<Model, PeriodicBox> ff(model, 0.1);
    if (limit > 0) ff.set_overlap_limit(limit);
    ff.update(p, box);
    try {
        ff.compute(p, box, 0.0);
    } catch (const PhysicsError& e) {
        return e.what();
    }
    return "";
}

inline bool names_pair(const std::string& msg, std::int64_t a, std::int64_t b) {
    const std::string sa = "id " + std::to_string(a), sb = "id " + std::to_string(b);
    return msg.find(sa) != std::string::npos && msg.find(sb) != std::string::npos;
}

}  // namespace edwards::test
