// Writing summary.json and the small value/unit helpers it is built from.
#include "edwards/io/Summary.hpp"

#include <cmath>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "edwards/io/AtomicFile.hpp"

namespace edwards {

void write_summary(const std::filesystem::path& dir, nlohmann::json summary) {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error)
        throw std::system_error(error,
                                fmt::format("write_summary: cannot create '{}'", dir.string()));
    std::string text = summary.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
    text += '\n';
    write_file_atomic(dir / "summary.json", text);
}

nlohmann::json value_with_error(double value, double error, std::string unit) {
    return {{"value", value}, {"error", error}, {"unit", std::move(unit)}};
}

nlohmann::json value_with_unit(double value, std::string unit) {
    return {{"value", value}, {"unit", std::move(unit)}};
}

nlohmann::json finite_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json finite_or_null(const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double x : v) a.push_back(finite_or_null(x));
    return a;
}

nlohmann::json cost_json(const RunCost& cost) {
    return {{"steps", cost.steps}, {"atom_steps", cost.atom_steps}, {"wall_seconds", cost.wall_seconds}};
}

}  // namespace edwards
