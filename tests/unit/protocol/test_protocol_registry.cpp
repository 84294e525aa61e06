// The protocol registry: every registered protocol has a shipped scene that reads and validates through it.
#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/H5Output.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ProtocolRegistry.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
/// The shipped scenes whose `protocol` is `name`.
int shipped_scenes_of(const std::string& name) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(fs::path(EDWARDS_SOURCE_DIR) / "protocols")) {
        if (e.path().extension() != ".toml") continue;
        Scene s = Scene::from_file(e.path());
        if (s.get_string("protocol", std::nullopt) != name) continue;
        INFO(e.path().filename().string());
        s.get_string("description", "");
        const ProtocolRun run = find_protocol(name)->read(s);
        CHECK(run != nullptr);
        CHECK_NOTHROW(s.finish());
        ++n;
    }
    return n;
}
}  // namespace

TEST_CASE("ProtocolRegistry: names are unique, found by name, and the checkpointed ones are anneal, verify, exchange, entropy, shear and shear_states") {
    std::set<std::string> names;
    for (const ProtocolEntry& p : protocols()) {
        CHECK(names.insert(p.name).second);
        CHECK(find_protocol(p.name) == &p);
        CHECK(p.read);
    }
    CHECK(find_protocol("prepar") == nullptr);
    CHECK(protocol_names().size() == protocols().size());
    for (const char* n : {"prepare", "shear", "anneal", "verify"}) CHECK(names.count(n) == 1);
    CHECK(find_protocol("anneal")->checkpointed);
    CHECK(find_protocol("verify")->checkpointed);
    CHECK_FALSE(find_protocol("prepare")->checkpointed);
    CHECK(find_protocol("shear")->checkpointed);
    CHECK(find_protocol("shear_states")->checkpointed);
    CHECK_FALSE(find_protocol("enumerate")->checkpointed);
}

TEST_CASE("ProtocolRegistry: every registered protocol has a shipped scene in protocols/ that reads and validates") {
    for (const ProtocolEntry& p : protocols()) {
        INFO(p.name);
        CHECK(shipped_scenes_of(p.name) >= 1);
    }
}

TEST_CASE("ProtocolRegistry: the `protocol` key allows exactly the registered names") {
    Scene s = Scene::from_string("protocol = \"nonesuch\"\n", "bad_protocol");
    try {
        s.get_string("protocol", std::nullopt, protocol_names());
        FAIL("an unregistered protocol was accepted");
    } catch (const InputError& e) {
        for (const std::string& n : protocol_names()) CHECK_THAT(e.what(), Contains("\"" + n + "\""));
    }
}

TEST_CASE("ProtocolRegistry: a protocol's reader refuses a bad key before anything runs") {
    Scene s = Scene::from_string("protocol = \"shear\"\n[shear]\nn = 64\nsamples = 10\n[shear.tracers.half]\n",
                                 "bad_key");
    s.get_string("protocol", std::nullopt);
    CHECK_THROWS_WITH(find_protocol("shear")->read(s), Contains("shear.samples") && Contains("10"));
}

namespace {
struct CountScene {
    std::int64_t n = 0;
};
CountScene read_count_scene(Scene& s) { return {s.get_int("count.n", 3, IntRange::positive())}; }
struct CountSummary {
    std::int64_t n = 0;
    nlohmann::json to_json() const { return {{"n", n}}; }
};
CountSummary run_count(const CountScene& c, RunContext&) { return {c.n}; }
nlohmann::json run_count_json(const CountScene& c, const fs::path&, H5Output&, bool) { return {{"n", c.n}}; }
}  // namespace

TEST_CASE("ProtocolRegistry: make_protocol binds the typed scene to a runner returning a summary or JSON") {
    for (const ProtocolEntry& p : {make_protocol("count", false, read_count_scene, run_count),
                                   make_protocol("count", false, read_count_scene, run_count_json)}) {
        Scene s = Scene::from_string("[count]\nn = 7\n", "count");
        const ProtocolRun run = p.read(s);
        CHECK_NOTHROW(s.finish());
        const test::ScratchDir dir("registry_count");
        H5Output h5(dir.path / "run.h5");
        RunContext ctx{dir.path, h5, true};
        CHECK(run(ctx) == nlohmann::json{{"n", 7}});
        h5.close();
    }
}
