// Fuzz the tracer CSV reader of `analyze tracers` (with and without a frame interval).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "edwards/analysis/TracerCsv.hpp"
#include "edwards/core/Error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    for (bool with_interval : {false, true}) {
        edwards::TracerCsvOptions opt;
        opt.min_samples = 2;
        if (with_interval) opt.frame_interval = 0.5;
        std::istringstream in(text);
        try {
            edwards::parse_tracer_csv(in, "fuzz.csv", opt);
        } catch (const edwards::InputError&) {
        }
    }
    return 0;
}
