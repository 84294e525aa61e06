// The shear scene's volume keys: shear.phi (one given volume fraction) and shear.common_phi.
#include <catch2/catch.hpp>

#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ShearProtocol.hpp"

using namespace edwards;
using Catch::Matchers::Contains;

namespace {
ShearScene read(const std::string& shear_keys) {
    Scene s = Scene::from_string("protocol = \"shear\"\n[shear]\nn = 64\n" + shear_keys +
                                     "[shear.tracers.half]\nfraction = 0.5\n",
                                 "volume_keys");
    s.get_string("protocol", std::nullopt);
    ShearScene c = read_shear_scene(s);
    s.finish();
    return c;
}
}  // namespace

TEST_CASE("Shear scene: shear.phi sets the constant-volume phi, common_phi the replicas' mean, not both") {
    CHECK(read("").base.phi == 0);
    CHECK_FALSE(read("").common_phi);
    CHECK(read("phi = 0.66\n").base.phi == 0.66);
    CHECK(read("common_phi = true\n").common_phi);
    CHECK_THROWS_WITH(read("phi = 0.66\ncommon_phi = true\n"), Contains("shear.phi") && Contains("shear.common_phi"));
    CHECK_THROWS_WITH(read("phi = 1.2\n"), Contains("shear.phi") && Contains("(0, 1)") && Contains("1.2"));
    CHECK_THROWS_WITH(read("common_phi = true\nequilibration_strain = 0.0\n"),
                      Contains("shear.common_phi") && Contains("shear.equilibration_strain"));
}
