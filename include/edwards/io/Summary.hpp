// DIR/summary.json: the machine-readable result of a run (nlohmann::json, written atomically).
#pragma once
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace edwards {

/// Write `summary` to `dir / "summary.json"`, pretty-printed (indent 2, final
/// newline), through write_file_atomic so a reader never sees half a file.
/// Creates `dir` if missing. Non-finite doubles (NaN, +-inf) are written as
/// null; invalid UTF-8 in strings is replaced by U+FFFD rather than losing the
/// summary. Throws std::system_error if the file cannot be written.
void write_summary(const std::filesystem::path& dir, nlohmann::json summary);

/// `{"value": value, "error": error, "unit": unit}`; `error` is the one-sigma
/// uncertainty of `value`, both in `unit` (e.g. "Pa", "d_L", "G").
nlohmann::json value_with_error(double value, double error, std::string unit);

/// `{"value": value, "unit": unit}`; `value` in `unit`.
nlohmann::json value_with_unit(double value, std::string unit);

}  // namespace edwards
