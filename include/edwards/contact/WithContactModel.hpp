// The one place where a contact model's name (from a scene) becomes its compile-time type.
#pragma once
#include <string_view>

#include <fmt/format.h>

#include "edwards/contact/Contact.hpp"
#include "edwards/core/Error.hpp"

namespace edwards {

/// What the named models are built from (reduced units).
struct ContactModelParams {
    double E_star = 0;  ///< Hertz effective modulus E* [G]
    double G_star = 0;  ///< Mindlin G* [G] (frictional)
    double gamma = 0;   ///< ViscousDamping coefficient, normal and tangential [-] (damped, frictional)
    double mu = 0;      ///< Coulomb coefficient [-] (frictional)
};

/// Calls f(model) with the model the name stands for and returns its result:
///  - "frictionless": FrictionlessContact (Hertz only),
///  - "damped": DampedContact (Hertz with normal damping gamma),
///  - "frictional": FrictionalContact (Hertz-Mindlin, mu, damping gamma in both directions).
/// f is generic (`[&](const auto& model) { ... }`) and must return the same type for every model.
/// Throws InputError for any other name.
template <class F>
decltype(auto) with_contact_model(std::string_view name, const ContactModelParams& prm, F&& f) {
    if (name == "frictionless") return f(FrictionlessContact{HertzNormal{prm.E_star}});
    if (name == "damped") return f(DampedContact{HertzNormal{prm.E_star}, ViscousDamping{prm.gamma, 0.0}});
    if (name == "frictional")
        return f(FrictionalContact{HertzNormal{prm.E_star}, ViscousDamping{prm.gamma, prm.gamma},
                                   MindlinTangential{prm.G_star, prm.mu}});
    throw InputError(fmt::format(
        "with_contact_model: contact model must be one of frictionless, damped, frictional, got '{}'", name));
}

}  // namespace edwards
