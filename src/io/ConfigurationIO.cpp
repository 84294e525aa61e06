// read_configuration: the format chosen by extension, else by content.
#include "edwards/io/Configuration.hpp"

#include <string>

#include <fmt/format.h>

#include "ConfigurationText.hpp"
#include "edwards/core/Error.hpp"

namespace edwards {

Configuration read_configuration(const std::filesystem::path& path) {
    const std::string ext = config_io::lower(path.extension().string());
    if (ext == ".xyz" || ext == ".extxyz") return read_extxyz(path);
    if (ext == ".data" || ext == ".lmp") return read_lammps_data(path);
    if (config_io::looks_like_extxyz(path)) return read_extxyz(path);
    if (config_io::looks_like_lammps_data(path)) return read_lammps_data(path);
    throw InputError(
        fmt::format("config '{}': cannot tell the format: expected extension .xyz/.extxyz "
                    "(extended XYZ) or .data/.lmp (LAMMPS data), or content starting like one",
                    path.string()));
}

}  // namespace edwards
