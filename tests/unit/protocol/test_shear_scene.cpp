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

TEST_CASE("Shear scene: shear.rate_pressure_MPa, read only when given, sets the P that turns I into a shear rate") {
    CHECK(read("").rate_pressure_Pa == 0);
    CHECK(read("rate_pressure_MPa = 2.5\n").rate_pressure_Pa == 2.5e6);
    CHECK_THROWS_WITH(read("rate_pressure_MPa = -1.0\n"),
                      Contains("volume_keys") && Contains("shear.rate_pressure_MPa") && Contains("(0, 1e4]"));
}

TEST_CASE("Shear scene: the target error keys are read only when given, and bad values are refused naming the "
          "file, the key and the range") {
    const ShearScene none = read("");
    CHECK_FALSE(none.target.active());
    CHECK(none.target.max_measure_strain == 0);  // not read without a target: scenes resolve as before

    const ShearScene t = read("measure_strain = 4.0\ntarget_rel_error = 0.05\n");
    CHECK(t.target.rel_error_T_eff == 0.05);
    CHECK(t.target.rel_error_E == 0);
    CHECK(t.target.max_measure_strain == 40.0);  // default budget: ten first measurements
    CHECK(t.target.max_wall_seconds == 0);
    const ShearScene e = read("measure_strain = 4.0\ntarget_rel_error_E = 0.01\nmax_measure_strain = 4.0\n"
                              "max_wall_seconds = 60\n");
    CHECK(e.target.active());
    CHECK(e.target.rel_error_E == 0.01);
    CHECK(e.target.max_measure_strain == 4.0);  // the budget may equal measure_strain: no extension
    CHECK(e.target.max_wall_seconds == 60.0);

    // The file ("volume_keys", read()'s source name), the key, the range and the value in each refusal.
    for (const char* bad : {"0.0", "-0.1", "1.0", "1.5", "nan", "inf"}) {
        INFO(bad);
        CHECK_THROWS_WITH(read(std::string("target_rel_error = ") + bad + "\n"),
                          Contains("volume_keys") && Contains("shear.target_rel_error") && Contains("(0, 1)"));
        CHECK_THROWS_WITH(read(std::string("target_rel_error_E = ") + bad + "\n"),
                          Contains("volume_keys") && Contains("shear.target_rel_error_E") && Contains("(0, 1)"));
    }
    CHECK_THROWS_AS(read("target_rel_error = 0.05\nmax_measure_strain = 3.9\nmeasure_strain = 4.0\n"), InputError);
    CHECK_THROWS_WITH(read("target_rel_error = 0.05\nmax_measure_strain = 3.9\nmeasure_strain = 4.0\n"),
                      Contains("volume_keys") && Contains("shear.max_measure_strain") && Contains("[4, inf)") &&
                          Contains("3.9"));
    for (const char* bad : {"0.0", "-5", "nan"}) {
        INFO(bad);
        CHECK_THROWS_WITH(read(std::string("target_rel_error = 0.05\nmax_wall_seconds = ") + bad + "\n"),
                          Contains("volume_keys") && Contains("shear.max_wall_seconds") && Contains("(0, inf)"));
    }
    // A budget without a target is a mistake, not a no-op.
    CHECK_THROWS_WITH(read("max_measure_strain = 40\n"),
                      Contains("volume_keys") && Contains("shear.max_measure_strain") &&
                          Contains("shear.target_rel_error"));
    CHECK_THROWS_WITH(read("max_wall_seconds = 40\n"), Contains("shear.max_wall_seconds"));
}
