// DIR/run.h5: series, matrices, attributes and H5MD 1.1 trajectories, renamed on close().
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// One H5MD particle group, `particles/<group>` (https://nongnu.org/h5md,
/// version 1.1), filled frame by frame:
///
///     particles/<group>/box           +dimension = 3, +boundary = periodic x3
///     particles/<group>/box/edges     {step, time, value (T,3,3) +unit = length}
///     particles/<group>/position      {step (T,) int64, time (T,) +unit = time,
///                                      value (T,N,3) +unit = length}
///     particles/<group>/velocity      {step, time, value (T,N,3) +unit = velocity}
///
/// The datasets are created by the first append() (which fixes N and whether
/// velocities are stored) and grow along their first, unlimited dimension.
/// `step` and `time` are stored once, under position, and hard-linked into
/// box/edges and velocity: every element is sampled at the same frames.
///
/// Obtained from H5Output::trajectory(); lives as long as the H5Output.
/// Not thread-safe (neither is the HDF5 library as built on Debian).
class H5mdTrajectory {
public:
    ~H5mdTrajectory();
    H5mdTrajectory(const H5mdTrajectory&) = delete;
    H5mdTrajectory& operator=(const H5mdTrajectory&) = delete;

    /// Append one frame.
    /// - `step`: integration step, strictly greater than the previous frame's;
    /// - `time`: simulation time [time unit];
    /// - `position`: N positions [length unit], N > 0 and the same every frame;
    /// - `velocity`: N velocities [velocity unit], or nullptr; given on every
    ///   frame or on none (decided by the first frame);
    /// - `box_edges`: the box vectors as rows, `box_edges.row(i)` = edge i
    ///   [length unit]; a Lees-Edwards box sheared along x with gradient along y
    ///   has row 1 = (offset_x, L_y, 0). Stored row-major, as H5MD reads it.
    /// Throws std::invalid_argument for inconsistent input (nothing is written),
    /// std::logic_error after H5Output::close(), std::runtime_error if HDF5 fails.
    void append(std::int64_t step, double time, const std::vector<Vec3>& position,
                const std::vector<Vec3>* velocity, const Mat3& box_edges);

    /// Set the `unit` attributes (defaults "d_L", "t0", "d_L/t0"). May be called
    /// before or after frames were appended; existing attributes are rewritten.
    void set_units(std::string length_unit, std::string time_unit, std::string velocity_unit);

    /// Frames appended so far.
    std::size_t frames() const;

private:
    friend class H5Output;
    struct Impl;
    explicit H5mdTrajectory(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> m_impl;
};

/// The HDF5 file of a run. Everything is written to `final_path + ".tmp.<pid>"`
/// and renamed to `final_path` by close(); an H5Output destroyed without
/// close() (an exception, an interrupted run) removes its temporary and leaves
/// any existing `final_path` untouched, so `final_path` is always a complete file.
///
/// The file always carries the H5MD 1.1 root group `h5md` (+version = [1,1],
/// `author` +name, `creator` +name = "edwards", +version), so it is a valid
/// H5MD file whether or not it holds trajectories. Other data (series,
/// matrices, attributes) go to any group path; paths are '/'-separated,
/// relative to the file root ("" or "/" is the root), intermediate groups are
/// created. Writing an existing dataset is an error (nothing is overwritten);
/// writing an existing attribute replaces it.
///
/// Strings are variable-length UTF-8; doubles IEEE 64-bit little-endian.
/// Not thread-safe.
class H5Output {
public:
    /// Create the temporary file next to `final_path` (creating its directory
    /// if missing). Throws std::runtime_error if the file cannot be created.
    explicit H5Output(std::filesystem::path final_path);
    ~H5Output();
    H5Output(const H5Output&) = delete;
    H5Output& operator=(const H5Output&) = delete;
    H5Output(H5Output&&) noexcept;
    H5Output& operator=(H5Output&&) noexcept;

    /// A 1-D dataset `group_path/name` of `values.size()` doubles [unit], with a
    /// string attribute `unit`. Example: ("observables/prepare_1MPa", "pressure",
    /// p, "Pa").
    void write_series(const std::string& group_path, const std::string& name,
                      const std::vector<double>& values, const std::string& unit);

    /// A 2-D dataset (rows, cols) of doubles [unit] from row-major data
    /// (`row_major[r * cols + c]`), with attribute `unit`.
    /// Throws std::invalid_argument unless row_major.size() == rows * cols.
    void write_matrix(const std::string& group_path, const std::string& name,
                      const std::vector<double>& row_major, std::size_t rows, std::size_t cols,
                      const std::string& unit);

    /// A string attribute on the group or dataset at `group_path` (groups are
    /// created if the path does not exist).
    void write_attribute(const std::string& group_path, const std::string& name,
                         const std::string& value);
    /// A scalar double attribute; the unit belongs in the name or a sibling
    /// attribute (e.g. "dt" with "dt_unit").
    void write_attribute(const std::string& group_path, const std::string& name, double value);

    /// Replace the H5MD author name (default: $USER, else $LOGNAME, else the
    /// login name of the user id, else "unknown").
    void set_author(const std::string& name);

    /// The H5MD particle group `particles/<group>`, created on first use.
    /// The reference stays valid for the lifetime of this H5Output.
    H5mdTrajectory& trajectory(const std::string& group = "all");

    /// Close the HDF5 file and rename it to final_path (fsync'ed). Further
    /// writes throw std::logic_error; a second close() does nothing.
    void close();

    /// The file name the output gets on close(), and the one written meanwhile.
    const std::filesystem::path& final_path() const;
    const std::filesystem::path& temp_path() const;

private:
    struct Impl;
    /// The state, or std::logic_error naming `what` if moved-from or closed.
    Impl& open_impl(const char* what);
    std::unique_ptr<Impl> m_impl;
};

}  // namespace edwards
