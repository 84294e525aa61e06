// Fuzz support: the input as a file (the readers take paths), one per process, removed at exit.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace edwards::fuzz {

/// Writes `size` bytes to this process's scratch file with extension `ext` and returns its path.
inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size, const std::string& ext) {
    static const std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("edwards_fuzz_" + std::to_string(::getpid()) + ext);
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                  static_cast<std::streamsize>(size));
    return path;
}

}  // namespace edwards::fuzz
