// DIR/summary.json: the machine-readable result of a run (nlohmann::json, written atomically).
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/RunCost.hpp"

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

/// x, or null where x is not finite (NaN: not measured or undefined), already in the json built in
/// memory (write_summary nulls the rest only as it writes).
nlohmann::json finite_or_null(double x);
/// An array of finite_or_null(x) over v.
nlohmann::json finite_or_null(const std::vector<double>& v);

/// `{"steps", "atom_steps", "wall_seconds"}` of a run with a target error (its `cost`).
nlohmann::json cost_json(const RunCost& cost);

}  // namespace edwards
