// verify's evaluation cache (checkpoint/evaluations.json) is checked before a resume replays it.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "edwards/core/Error.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

TEST_CASE("An evaluation cache a resume could not replay is refused naming the entry and the key") {
    test::ScratchDir tmp("eval_cache");
    const nlohmann::json fp = checkpoint_fingerprint({{"seed", 1}});
    write_file_atomic(tmp.path / "scene.json", fp.dump(2));
    const std::string good = R"([{"T_star": 1e-4, "E_end": [1.5e-4, 1.6e-4], "steps": 1000,
                                  "packing": {"phi": 0.66}}, {"T_star": 2e-4, "E_end": [2e-4], "steps": 0}])";
    auto refusal = [&](const std::string& text) -> std::string {
        write_file_atomic(tmp.path / "evaluations.json", text);
        try {
            check_checkpoint_dir(tmp.path, fp);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    CHECK(refusal(good).empty());
    CHECK(refusal("[]").empty());
    CHECK_THAT(refusal(good.substr(0, good.size() / 2)), Contains("evaluations.json") && Contains("not valid JSON"));
    CHECK_THAT(refusal(R"({"T_star": 1})"), Contains("not a JSON array"));
    CHECK_THAT(refusal(R"([3])"), Contains("evaluation 0 is not an object"));
    CHECK_THAT(refusal(R"([{"E_end": [1], "steps": 1}])"), Contains("evaluation 0: T_star"));
    CHECK_THAT(refusal(R"([{"T_star": -1, "E_end": [1], "steps": 1}])"), Contains("evaluation 0: T_star"));
    CHECK_THAT(refusal(R"([{"T_star": 1, "E_end": [1], "steps": 1}, {"T_star": 1, "E_end": [], "steps": 1}])"),
               Contains("evaluation 1: E_end"));
    CHECK_THAT(refusal(R"([{"T_star": 1, "E_end": [1, null], "steps": 1}])"), Contains("evaluation 0: E_end"));
    CHECK_THAT(refusal(R"([{"T_star": 1, "E_end": [1], "steps": 1.5}])"), Contains("evaluation 0: steps"));
    CHECK_THAT(refusal(R"([{"T_star": 1, "E_end": [1], "steps": -2}])"), Contains("evaluation 0: steps"));
    CHECK_THAT(refusal(R"([{"T_star": 1, "E_end": [1], "steps": 2, "packing": 7}])"),
               Contains("evaluation 0: packing"));
}
