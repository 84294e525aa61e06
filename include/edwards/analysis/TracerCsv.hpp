// Reading measured tracer trajectories from CSV (particle, t or frame, z; SI units) into a TrajectorySet.
#pragma once
#include <cstddef>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "edwards/analysis/Displacement.hpp"

namespace edwards {

struct TracerCsvOptions {
    /// Sampling interval [s]. Required with a `frame` column (t = frame * interval); with a `t`
    /// column it fixes the grid instead of the median time step between consecutive rows.
    std::optional<double> frame_interval;
    /// Fewest samples a particle must have (>= 2).
    std::size_t min_samples = 16;
    /// A step between consecutive rows may differ from a whole number of sampling intervals by this
    /// fraction of one (timestamp jitter), in (0, 0.5).
    double grid_tolerance = 0.05;
};

/// The trajectories of a CSV file and where they came from.
struct TracerCsvData {
    TrajectorySet trajectories;    ///< z [m], dt [s]; tracer i = ids[i]; gaps are NaN samples
    std::vector<std::string> ids;  ///< particle labels, in order of first appearance
    std::vector<double> t_start;   ///< time of each tracer's first sample [s]
    std::vector<std::size_t> first_line, last_line;  ///< lines of each particle's first and last row
    std::vector<std::size_t> n_rows;                 ///< rows (samples) per particle
    std::size_t total_rows = 0;
    std::size_t missing_samples = 0;           ///< grid points inside a particle's range without a row
    std::string time_column;                   ///< "t" or "frame"
    bool has_xy = false;                       ///< x and y columns were present (read and checked, not used)
    std::vector<std::string> ignored_columns;  ///< other columns (not used)
    bool dt_inferred = false;                  ///< dt was fitted to the times (no frame_interval given)
};

/// Parse a tracer CSV. Format: comment lines start with '#', blank lines are skipped; the first
/// other line is the header; fields are separated by commas (surrounding blanks and double quotes
/// are stripped). Required columns: `particle` (any label), `z` [m, positive upward], and exactly
/// one of `t` [s] or `frame` (a non-negative integer; needs frame_interval). Optional: `x`, `y` [m]
/// (checked, unused); other columns are ignored and listed. Rows of one particle may be
/// interleaved with others but must be in increasing time; times must be uniformly sampled: each
/// step between consecutive rows of a particle within grid_tolerance of a whole number of dt (a
/// step of k dt, k > 1, is a gap of k - 1 missing samples). dt = frame_interval, or fitted: the
/// median step, refined by least squares over all rows (each particle with its own time offset).
///
/// Every error is an InputError naming the source, the line and the column:
/// "FILE:LINE: column 'z': 'abc' is not a number", "... NaN is not allowed", "... time 3 of particle
/// 'a' is not after 4 (line 9)", "FILE: missing column 'z' ...", "particle 'a' (lines 2-9) has 4
/// samples; at least 16 are needed", "FILE: 1 particle found; at least 2 are needed".
TracerCsvData parse_tracer_csv(std::istream& in, const std::string& source,
                               const TracerCsvOptions& options = {});

/// parse_tracer_csv on a file (InputError if it cannot be opened).
TracerCsvData read_tracer_csv(const std::filesystem::path& path, const TracerCsvOptions& options = {});

}  // namespace edwards
