// Fuzz the scene reader: TOML text through every registered protocol's scene reader and the
// unknown-key check. A refused scene must be an InputError; anything else (a crash, another
// exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ProtocolRegistry.hpp"

using namespace edwards;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    for (const ProtocolEntry& p : protocols()) {
        try {
            Scene s = Scene::from_string(text, "fuzz.toml");
            p.read(s);
            s.finish();
        } catch (const InputError&) {
        }
    }
    return 0;
}
