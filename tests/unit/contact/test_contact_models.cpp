// with_contact_model maps names to types; the damping law's shared-root forms equal its plain ones.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <type_traits>

#include "edwards/contact/WithContactModel.hpp"
#include "edwards/core/Error.hpp"

using namespace edwards;

TEST_CASE("with_contact_model builds the named model with the given parameters") {
    const ContactModelParams prm{1.25, 0.4, 0.7, 0.3};
    auto describe = [](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        std::string s = std::to_string(m.normal.E_star);
        if constexpr (M::damped)
            s += " gamma " + std::to_string(m.damping.gamma_n) + " " + std::to_string(m.damping.gamma_t);
        if constexpr (M::needs_history) s += " mu " + std::to_string(m.tangential.mu);
        return s;
    };
    CHECK(with_contact_model("frictionless", prm, describe) == "1.250000");
    CHECK(with_contact_model("damped", prm, describe) == "1.250000 gamma 0.700000 0.000000");
    CHECK(with_contact_model("frictional", prm, describe) == "1.250000 gamma 0.700000 0.700000 mu 0.300000");
    CHECK(with_contact_model("frictional", prm, [](const auto& m) {
        return std::is_same_v<std::decay_t<decltype(m)>, FrictionalContact>;
    }));
    try {
        with_contact_model("sticky", prm, describe);
        FAIL("no exception");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("frictionless, damped, frictional") && Catch::Contains("'sticky'"));
    }
}

TEST_CASE("ViscousDamping: the force loop's shared-root forms are the law's formulas") {
    const ViscousDamping d{0.8, 0.6};
    const double m = 0.37, kn = 12.5, vn = -0.02, ratio = 0.85;
    const double root = ViscousDamping::root_mass_stiffness(m, kn);
    // Bitwise on purpose: normal() is normal_from_root() of the same root.
    CHECK(d.normal(m, kn, vn) == d.normal_from_root(root, vn));
    CHECK(d.normal(m, kn, vn) == Approx(-0.8 * std::sqrt(m * kn) * vn).epsilon(1e-15));
    // sqrt(m kn) sqrt(k_t/k_n) = sqrt(m k_t) up to two roundings of the roots: 1e-15 relative.
    CHECK(d.tangential_coefficient_from_root(root, std::sqrt(ratio)) ==
          Approx(d.tangential_coefficient(m, ratio * kn)).epsilon(1e-15));
}
