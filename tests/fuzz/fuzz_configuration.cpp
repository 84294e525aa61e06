// Fuzz the configuration readers (extended XYZ and LAMMPS data, recognised by content as `eval` does).
#include <cstddef>
#include <cstdint>

#include "FuzzInput.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = edwards::fuzz::as_file(data, size, ".cfg");
    try {
        edwards::read_configuration(path);
    } catch (const edwards::InputError&) {
    }
    return 0;
}
