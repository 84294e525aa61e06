// Mean and standard error of a correlated time series (elastic energy E(t), pressure, ...) by blocking.
#pragma once
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

namespace edwards {

/// One level of the Flyvbjerg-Petersen transformation: the series averaged in blocks of
/// `block_size` consecutive samples.
struct BlockingLevel {
    std::size_t block_size = 0;         ///< samples per block (2^level)
    std::size_t n_blocks = 0;           ///< blocks at this level
    double standard_error = NAN;        ///< of the mean, if the block means were uncorrelated [unit of x]
    double standard_error_error = NAN;  ///< its own one-sigma error, standard_error / sqrt(2 (n_blocks - 1))
};

/// Result of blocking_analysis().
struct BlockingResult {
    std::size_t n = 0;                  ///< samples
    double mean = NAN;                  ///< mean of all samples [unit of x]
    double variance = NAN;              ///< sample variance, 1/(n-1) [unit of x ^2]
    double standard_error = NAN;        ///< standard error of the mean at the chosen level [unit of x]
    double standard_error_error = NAN;  ///< one-sigma error of standard_error
    /// Integrated autocorrelation time in samples, tau_int = 1/2 + sum_{t>=1} rho(t), from
    /// standard_error^2 = 2 tau_int variance / n (white noise: 0.5; AR(1) with coefficient a:
    /// (1 + a) / (2 (1 - a))). Multiply by the sampling interval for a time.
    double tau_int = NAN;
    double n_effective = NAN;    ///< n / (2 tau_int): independent samples worth of data
    std::size_t level = 0;       ///< the chosen plateau level (index into levels)
    std::size_t block_size = 1;  ///< its block size, 2^level
    /// True when the plateau criterion was met at a level with at least min_blocks blocks; false
    /// means the series is too short for its correlation time (the error is then a lower bound).
    bool converged = false;
    std::vector<BlockingLevel> levels;  ///< every level with >= 2 blocks
};

struct BlockingOptions {
    /// Fewest blocks at the chosen level for the result to count as converged (>= 2).
    std::size_t min_blocks = 16;
};

/// Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989): pairwise averaging of neighbours leaves the
/// mean unchanged; the naive standard error of the block means grows with the block size until the
/// blocks are longer than the correlation time, then stays flat (the plateau).
///
/// Plateau rule (automatic, reported as `level`): the smallest block size B with
///     B^3 > 2 n (SE(B) / SE(1))^4,
/// the optimal block size of Wolff [Comput. Phys. Commun. 156, 143 (2004), Eq. 47] and Lee et al.
/// [Phys. Rev. E 83, 066706 (2011), Eq. 14], with (SE(B)/SE(1))^2 = 2 tau_int estimated at the level
/// itself (the rule of pyblock). It balances the bias of too-short blocks (relative ~ tau/B) against
/// the noise of too few blocks (1/sqrt(2 n/B)). Levels with fewer than 4 blocks are not considered;
/// if none qualifies, the deepest level with >= 4 blocks is reported with converged = false.
///
/// At each level an odd trailing sample is dropped (as in pyblock); the mean is always that of all
/// n samples. Throws InputError for n < 8 or a non-finite sample.
BlockingResult blocking_analysis(std::span<const double> x, const BlockingOptions& options = {});

/// {"mean", "error", "error_error", "unit", "n", "tau_int", "n_effective", "block_size",
/// "n_blocks", "converged", "tau_int_unit"}; with dt > 0 also "tau_int_time" in time_unit.
nlohmann::json to_json(const BlockingResult& r, const std::string& unit, double dt = NAN,
                       const std::string& time_unit = "");

}  // namespace edwards
