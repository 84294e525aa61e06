// The shear_states scene: [states.<name>] with exactly one of pressure_MPa and phi, each refusal naming
// the file, the key and the allowed range; each state's shear scene.
#include <catch2/catch.hpp>

#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ShearStatesProtocol.hpp"

using namespace edwards;
using Catch::Matchers::Contains;

namespace {
ShearStatesScene read(const std::string& shear_keys, const std::string& states) {
    Scene s = Scene::from_string("protocol = \"shear_states\"\n[shear]\nn = 64\npressure_MPa = 2.0\n" + shear_keys +
                                     "[shear.tracers.half]\nfraction = 0.5\n" + states,
                                 "states_scene");
    s.get_string("protocol", std::nullopt);
    ShearStatesScene c = read_shear_states_scene(s);
    s.finish();
    return c;
}
}  // namespace

TEST_CASE("shear_states scene: states in file order, each a pressure or a volume fraction") {
    const ShearStatesScene c = read("common_phi = true\n", "[states.P10]\npressure_MPa = 10.0\n[states.phi0_61]\nphi = 0.61\n"
                                                           "[states.P1]\npressure_MPa = 1\n");
    REQUIRE(c.states.size() == 3);
    CHECK(c.states[0].name == "P10");
    CHECK(c.states[0].pressure_Pa == 10e6);
    CHECK(c.states[0].phi == 0);
    CHECK(c.states[1].name == "phi0_61");
    CHECK(c.states[1].phi == 0.61);
    CHECK(c.states[1].pressure_Pa == 0);
    CHECK(c.states[2].pressure_Pa == 1e6);

    // A pressure state: the shear at its pressure, the scene's volume keys kept (common_phi here).
    const ShearScene p = c.state_scene(c.states[0]);
    CHECK(p.base.pressure_Pa == 10e6);
    CHECK(p.base.phi == 0);
    CHECK(p.common_phi);
    // A volume state: prepared at shear.pressure_MPa, sheared at its phi, common_phi off (one given volume).
    const ShearScene v = c.state_scene(c.states[1]);
    CHECK(v.base.pressure_Pa == 2e6);
    CHECK(v.base.phi == 0.61);
    CHECK_FALSE(v.common_phi);
    CHECK(v.n == 64);
}

TEST_CASE("shear_states scene: refusals name the file, the key and the allowed range") {
    CHECK_THROWS_WITH(read("", ""), Contains("states_scene") && Contains("[states.<name>]"));
    CHECK_THROWS_WITH(read("", "[states.a]\npressure_MPa = 1.0\nphi = 0.6\n"),
                      Contains("states_scene") && Contains("[states.a]") && Contains("both") &&
                          Contains("(0, 1e4]") && Contains("(0, 1)"));
    CHECK_THROWS_WITH(read("", "[states.a]\n"), Contains("[states.a]") && Contains("neither"));
    CHECK_THROWS_WITH(read("", "[states.a]\nphi = 1.5\n"), Contains("states.a.phi") && Contains("(0, 1)"));
    CHECK_THROWS_WITH(read("", "[states.a]\npressure_MPa = -3\n"),
                      Contains("states.a.pressure_MPa") && Contains("(0, 1e4]"));
    CHECK_THROWS_WITH(read("phi = 0.62\n", "[states.a]\npressure_MPa = 1.0\n"),
                      Contains("shear.phi") && Contains("[states.<name>]"));
    CHECK_THROWS_WITH(read("equilibration_strain = 0.0\n", "[states.a]\nphi = 0.6\n"),
                      Contains("states.a.phi") && Contains("shear.equilibration_strain"));
    CHECK_THROWS_WITH(read("", "[states.\"a b\"]\npressure_MPa = 1.0\n"), Contains("a b") && Contains("letters"));
    // An unknown key in a state is reported by the scene's finish(), like any unknown key.
    CHECK_THROWS_WITH(read("", "[states.a]\npressure_MPa = 1.0\npresure = 2\n"), Contains("presure"));
}
