// Every scene file shipped in protocols/ reads and validates: all its keys known, typed and in range.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ProtocolRegistry.hpp"
#include "edwards/protocol/VerifyProtocol.hpp"

using namespace edwards;
namespace fs = std::filesystem;

TEST_CASE("Every scene in protocols/ reads and validates") {
    int files = 0;
    for (const auto& e : fs::directory_iterator(fs::path(EDWARDS_SOURCE_DIR) / "protocols")) {
        if (e.path().extension() != ".toml") continue;
        ++files;
        INFO(e.path().filename().string());
        Scene s = Scene::from_file(e.path());
        const std::string protocol = s.get_string("protocol", std::nullopt, protocol_names());
        s.get_string("description", "");
        const ProtocolEntry* entry = find_protocol(protocol);
        REQUIRE(entry != nullptr);
        CHECK(entry->read(s) != nullptr);
        CHECK_NOTHROW(s.finish());  // no unknown key
        if (protocol == "verify") {
            Scene again = Scene::from_file(e.path());
            again.get_string("protocol", std::nullopt);
            again.get_string("description", "");
            const VerifyScene v = read_verify_scene(again);
            // The shipped verifications compare at one volume: the anneal at the shear's common phi,
            // the count and the sampler at the shear's fixed phi, in the box they count in.
            if (v.measure == "anneal") {
                CHECK(v.shear.common_phi);
                CHECK(v.anneal_at_shear_phi);
            } else {
                CHECK(v.shear.base.phi == v.states.system.phi);
                CHECK(v.shear.base.quench_unstrained);
            }
        }
    }
    CHECK(files >= 6);
}
