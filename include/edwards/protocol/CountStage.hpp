// The count as a protocol stage: run_enumeration with a progress line, and its states as DIR/states.xyz.
#pragma once
#include <filesystem>
#include <string>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"

namespace edwards {

/// run_enumeration(cfg) with a progress line named `label` on stderr (none when quiet).
EnumerationResult count_states(const EnumerationConfig& cfg, const std::string& label, bool quiet);

/// The count's states as one extended-XYZ frame each (SI), written atomically to `path`.
void write_counted_states(const std::filesystem::path& path, const EnumerationResult& r, const Material& material);

}  // namespace edwards
