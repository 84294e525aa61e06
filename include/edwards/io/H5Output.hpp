// DIR/run.h5: an H5MD 1.1 file (trajectories, observables, parameters) in SI, plus series and matrices, renamed on close().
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
/// version 1.1), filled frame by frame. Values are given in reduced units and
/// written in SI with the prefixes MDAnalysis knows (see H5Output's unit policy):
///
///     particles/<group>/box           +dimension = 3, +boundary = periodic x3
///     particles/<group>/box/edges     {step, time, value (T,3,3) +unit = "nm"}
///     particles/<group>/position      {step (T,) int64, time (T,) +unit = "ps",
///                                      value (T,N,3) +unit = "nm"}
///     particles/<group>/image         {step, time, value (T,N,3) int32}
///     particles/<group>/velocity      {step, time, value (T,N,3) +unit = "nm ps-1"}
///     particles/<group>/species       (N,) int32, time-independent
///     particles/<group>/radius        (N,) +unit = "nm", time-independent
///
/// `box/edges/value[t]` holds the box vectors as rows; for a Lees-Edwards box
/// (flow x, gradient y) row 1 is (offset, L_y, 0), so the triclinic tilt xy is
/// the Lees-Edwards offset at that frame. The unwrapped position of particle i
/// is `position[t,i] + image[t,i] . edges[t]` (image as a row vector).
///
/// The datasets are created by the first append() (which fixes N and whether
/// velocities and images are stored) and grow along their first, unlimited
/// dimension. `step` and `time` are stored once, under position, and
/// hard-linked into box/edges, image and velocity: every element is sampled at
/// the same frames.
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
    /// - `time`: simulation time [t0];
    /// - `position`: N positions [d_L], N > 0 and the same every frame;
    /// - `velocity`: N velocities [d_L/t0], or nullptr; given on every frame or
    ///   on none (decided by the first frame);
    /// - `box_edges`: the box vectors as rows, `box_edges.row(i)` = edge i
    ///   [d_L]; a Lees-Edwards box sheared along x with gradient along y has
    ///   row 1 = (offset_x, L_y, 0). Stored row-major, as H5MD reads it;
    /// - `image`: N periodic image counts, or nullptr; every frame or none.
    /// Throws std::invalid_argument for inconsistent input (nothing is written),
    /// std::logic_error after H5Output::close() or before
    /// H5Output::set_reduced_units(), std::runtime_error if HDF5 fails.
    void append(std::int64_t step, double time, const std::vector<Vec3>& position,
                const std::vector<Vec3>* velocity, const Mat3& box_edges,
                const std::vector<Eigen::Vector3i>* image = nullptr);

    /// The time-independent `species` (0-based labels) and `radius` [d_L] of the
    /// N particles. Once per group; N must match the frames' (before or after
    /// the first append()). Throws std::invalid_argument otherwise.
    void set_particles(const std::vector<int>& species, const std::vector<double>& radius);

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
/// Unit policy (one per file): every value is written in SI, with a `unit`
/// attribute in the H5MD units grammar (space-separated factors with integer
/// exponents: "J", "Pa", "s", "m s-1", "J-1"); dimensionless values carry no
/// `unit` attribute. Callers give reduced units (d_L, t0, G, see Units) and
/// the writer converts with the scale of set_reduced_units(), which it also
/// records under `parameters/units`. Trajectories (`particles/`) use the SI
/// prefixes nm and ps (and "nm ps-1"), the ones MDAnalysis's H5MDReader
/// recognises ("m" is not among its length units).
///
/// Observables follow H5MD: `observables/<name>/{step (T,) int64, time (T,)
/// +unit = "s", value (T,...)}`, with a flat `<name>` (MDAnalysis 2.4 reads
/// `observables/<key>/value[frame]` for every key, so nested groups break it).
///
/// Several particle groups may share a file (one per replica or per end
/// state). MDAnalysis 2.4 opens the first group in name order only; to read
/// another, open it with h5py (`f['particles/<group>']`), or make a file whose
/// only particle group is an h5py.ExternalLink to it (see README, Outputs).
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

    /// The scale of the reduced units: d_L [m], t0 [s], G [Pa] (all finite, > 0),
    /// written to `parameters/units`. Needed before any reduced unit is written;
    /// setting it again with other values is a std::logic_error (one scale per file).
    void set_reduced_units(double d_L_in_m, double t0_in_s, double G_in_Pa);

    /// A 1-D dataset `group_path/name` of `values.size()` doubles, given in `unit`
    /// and written in SI: `unit` is a reduced unit ("1", "d_L", "t0", "1/t0",
    /// "d_L/t0", "G", "G d_L", "G d_L^3", "1/(G d_L^3)") or an SI one ("m", "s",
    /// "Pa", "J", "kg"); "ln (G d_L)^n" (a log-determinant) is written as given,
    /// dimensionless, with an attribute `reduced_unit`. Example:
    /// ("shear/frictionless_I0.01", "energy_histogram_edges", e, "G d_L^3").
    /// Throws std::invalid_argument for another unit.
    void write_series(const std::string& group_path, const std::string& name,
                      const std::vector<double>& values, const std::string& unit);

    /// A 2-D dataset (rows, cols) of doubles [unit] from row-major data
    /// (`row_major[r * cols + c]`), converted as write_series() does.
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

    /// The H5MD observable `observables/<name>/{step, time, value}`: value[k] [unit,
    /// converted as write_series() does] sampled at integration step[k]
    /// (strictly increasing) and time[k] [t0]; `time` may be empty (a series
    /// of protocol cycles, not of time: no `time` dataset). `name` is one path component.
    /// An observable with no sample is not written (MDAnalysis would fail on it).
    /// Throws std::invalid_argument unless they have the same length.
    void write_observable(const std::string& name, const std::vector<std::int64_t>& step,
                          const std::vector<double>& time, const std::vector<double>& value,
                          const std::string& unit);

    /// The resolved scene (a JSON text) under `parameters/scene`: JSON objects
    /// become groups, numbers, strings and booleans attributes (integers as
    /// int64, other numbers as doubles, booleans as int32 0/1), arrays of numbers or of strings 1-D attributes, anything else
    /// its JSON text; the whole text also goes to `parameters/scene` +json.
    /// Throws std::invalid_argument if `json_text` is not a JSON object.
    void write_parameters(const std::string& json_text);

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
