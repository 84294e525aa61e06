// Flyvbjerg-Petersen blocking with the Wolff / Lee et al. optimal-block plateau rule.
#include "edwards/analysis/Blocking.hpp"

#include <fmt/format.h>

#include <utility>
#include <vector>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

/// The blocking levels of the deviations `block` (overwritten): block sizes 1, 2, 4, ... while at least
/// 2 blocks remain, each with the standard error of the mean it implies and that error's own error.
std::vector<BlockingLevel> blocking_levels(std::vector<double>& block) {
    std::vector<BlockingLevel> levels;
    std::size_t size = 1;
    std::size_t m = block.size();
    while (m >= 2) {
        double bm = 0;
        for (std::size_t i = 0; i < m; ++i) bm += block[i];
        bm /= static_cast<double>(m);
        double s2 = 0;
        for (std::size_t i = 0; i < m; ++i) s2 += (block[i] - bm) * (block[i] - bm);
        BlockingLevel level;
        level.block_size = size;
        level.n_blocks = m;
        level.standard_error = std::sqrt(s2 / static_cast<double>(m - 1) / static_cast<double>(m));
        level.standard_error_error = level.standard_error / std::sqrt(2.0 * static_cast<double>(m - 1));
        levels.push_back(level);
        const std::size_t half = m / 2;  // an odd trailing block is dropped
        for (std::size_t i = 0; i < half; ++i) block[i] = 0.5 * (block[2 * i] + block[2 * i + 1]);
        m = half;
        size *= 2;
    }
    return levels;
}

/// The plateau level (Wolff / Lee et al.): the first with B^3 > 2 n (se_B / se_1)^4 among those with at
/// least 4 blocks, and whether one was found (else the deepest such level).
std::pair<std::size_t, bool> plateau_level(const std::vector<BlockingLevel>& levels, std::size_t n) {
    const double se0 = levels.front().standard_error;
    std::size_t deepest = 0;
    for (std::size_t k = 0; k < levels.size(); ++k) {
        const BlockingLevel& l = levels[k];
        if (l.n_blocks < 4) break;
        deepest = k;
        const double B = static_cast<double>(l.block_size);
        const double ratio = se0 > 0 ? l.standard_error / se0 : 1.0;
        if (B * B * B > 2.0 * static_cast<double>(n) * ratio * ratio * ratio * ratio) return {k, true};
    }
    return {deepest, false};
}

}  // namespace

BlockingResult blocking_analysis(std::span<const double> x, const BlockingOptions& options) {
    const std::size_t n = x.size();
    if (n < 8) throw InputError(fmt::format("blocking_analysis: need at least 8 samples, got {}", n));
    if (options.min_blocks < 2)
        throw InputError(
            fmt::format("blocking_analysis: min_blocks must be >= 2, got {}", options.min_blocks));
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(x[i]))
            throw InputError(fmt::format("blocking_analysis: sample {} is not finite ({})", i, x[i]));

    BlockingResult r;
    r.n = n;
    // Two-pass mean and variance; blocks are built from deviations so large offsets cost no precision.
    double sum = 0;
    for (double v : x) sum += v;
    r.mean = sum / static_cast<double>(n);
    std::vector<double> block(n);
    double ss = 0;
    for (std::size_t i = 0; i < n; ++i) {
        block[i] = x[i] - r.mean;
        ss += block[i] * block[i];
    }
    r.variance = ss / static_cast<double>(n - 1);
    r.levels = blocking_levels(block);

    const auto [chosen, found] = plateau_level(r.levels, n);
    const BlockingLevel& c = r.levels[chosen];
    r.level = chosen;
    r.block_size = c.block_size;
    r.standard_error = c.standard_error;
    r.standard_error_error = c.standard_error_error;
    r.converged = found && c.n_blocks >= options.min_blocks;
    if (r.variance > 0) {
        r.tau_int = 0.5 * static_cast<double>(n) * r.standard_error * r.standard_error / r.variance;
        r.n_effective = static_cast<double>(n) / (2.0 * r.tau_int);
    } else {  // a constant series: no fluctuation, no correlation to speak of
        r.tau_int = 0.5;
        r.n_effective = static_cast<double>(n);
    }
    return r;
}

nlohmann::json to_json(const BlockingResult& r, const std::string& unit, double dt,
                       const std::string& time_unit) {
    nlohmann::json j = {{"mean", r.mean},
                        {"error", r.standard_error},
                        {"error_error", r.standard_error_error},
                        {"unit", unit},
                        {"n", r.n},
                        {"std", std::sqrt(r.variance)},
                        {"tau_int", r.tau_int},
                        {"tau_int_unit", "samples"},
                        {"n_effective", r.n_effective},
                        {"block_size", r.block_size},
                        {"n_blocks", r.levels[r.level].n_blocks},
                        {"converged", r.converged},
                        {"method", "Flyvbjerg-Petersen blocking, plateau B^3 > 2 n (SE_B/SE_1)^4"}};
    if (dt > 0) {
        j["tau_int_time"] = r.tau_int * dt;
        j["tau_int_time_unit"] = time_unit;
    }
    return j;
}

}  // namespace edwards
