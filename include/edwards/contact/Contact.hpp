// Compile-time composition of a contact model from a normal law, a damping law and a tangential law.
#pragma once
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/contact/MindlinTangential.hpp"
#include "edwards/contact/ViscousDamping.hpp"

namespace edwards {

/// A contact model is three laws fixed at compile time. The force loop
/// (ForceField) asks the traits what to load and store: a model without a
/// tangential law keeps no history and produces no torques, a model without
/// damping or friction never reads velocities.
template <class Normal, class Damping, class Tangential>
struct Contact {
    using normal_type = Normal;
    using damping_type = Damping;
    using tangential_type = Tangential;

    static constexpr bool needs_history = Tangential::needs_history;
    static constexpr bool needs_rotation = Tangential::needs_history;
    static constexpr bool needs_velocity = Damping::needs_velocity || Tangential::needs_velocity;
    static constexpr bool damped = Damping::needs_velocity;

    Normal normal;
    Damping damping{};
    Tangential tangential{};
};

/// Hertz only: the conservative model of the flat sampler and of FIRE minimisation.
using FrictionlessContact = Contact<HertzNormal, NoDamping, NoTangential>;
/// Hertz with viscous normal damping: frictionless shear.
using DampedContact = Contact<HertzNormal, ViscousDamping, NoTangential>;
/// Hertz-Mindlin with Coulomb sliding and damping: frictional shear.
using FrictionalContact = Contact<HertzNormal, ViscousDamping, MindlinTangential>;
/// Hertz-Mindlin without damping (tests, energy-conserving friction checks).
using UndampedFrictionalContact = Contact<HertzNormal, NoDamping, MindlinTangential>;

}  // namespace edwards
