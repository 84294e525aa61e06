// A summary's results without the entries a resumed or rerun job may change: wall-clock times and rates,
// the printed table and the resume counters. Bitwise resume tests compare what is left.
#pragma once
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

namespace edwards::test {

/// summary["results"] with every wall-clock entry (times, rates, overheads, assignment fractions), the
/// table (it ends with the wall time) and md_steps_resumed / rounds_resumed removed.
inline nlohmann::json results_without_clocks(const nlohmann::json& summary) {
    nlohmann::json flat = summary.at("results").flatten();
    for (auto it = flat.begin(); it != flat.end();) {
        const std::string& k = it.key();
        const bool clock = k.find("wall") != std::string::npos || k.find("per_second") != std::string::npos ||
                           k.find("seconds") != std::string::npos || k.find("overhead") != std::string::npos ||
                           (k.find("fraction") != std::string::npos && k.find("assign") != std::string::npos) ||
                           k == "/table" || k == "/md_steps_resumed" || k == "/rounds_resumed";
        it = clock ? flat.erase(it) : std::next(it);
    }
    return flat.unflatten();
}

}  // namespace edwards::test
