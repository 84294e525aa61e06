// Every scene file shipped in protocols/ reads and validates: all its keys known, typed and in range.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/EnumerateProtocol.hpp"
#include "edwards/protocol/PrepareProtocol.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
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
        const std::string protocol = s.get_string("protocol", std::nullopt, {"prepare", "shear", "anneal", "verify", "enumerate"});
        s.get_string("description", "");
        if (protocol == "prepare") (void)read_prepare_scene(s);
        if (protocol == "shear") (void)read_shear_scene(s);
        if (protocol == "anneal") (void)read_anneal_scene(s);
        if (protocol == "enumerate") (void)read_enumerate_scene(s);
        if (protocol == "verify") {
            const VerifyScene v = read_verify_scene(s);
            CHECK(v.shear.common_phi);  // the shipped verifications compare at one volume
            CHECK(v.anneal_at_shear_phi);
        }
        CHECK_NOTHROW(s.finish());  // no unknown key
    }
    CHECK(files >= 6);
}
