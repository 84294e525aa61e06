// H5mdTrajectory: one H5MD particle group's datasets, created on the first frame and grown frame by frame.
#include <algorithm>
#include <stdexcept>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "H5Objects.hpp"
#include "H5mdTrajectoryImpl.hpp"
#include "edwards/io/H5Output.hpp"

namespace edwards {

using namespace h5_io;

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// Why these chunk shapes: a chunk is the unit HDF5 reads, writes and caches
// (1 MiB cache per dataset by default), and a partly filled chunk still takes
// its full size on disk. About 128 KiB keeps a frame-by-frame append inside
// the cache, keeps a 3-frame test file small, and is large enough that the
// chunk index stays short. Large frames are split along the particle axis.
constexpr hsize_t chunk_bytes = 128 * 1024;
constexpr hsize_t max_frames_per_chunk = 1024;

/// Chunk shape for a (T, N, 3) double dataset.
std::vector<hsize_t> frame_chunk(hsize_t n) {
    const hsize_t frame_bytes = n * 3 * sizeof(double);
    if (frame_bytes >= chunk_bytes)
        return {1, std::max<hsize_t>(1, chunk_bytes / (3 * sizeof(double))), 3};
    return {std::clamp<hsize_t>(chunk_bytes / frame_bytes, 1, max_frames_per_chunk), n, 3};
}

}  // namespace

double H5mdTrajectory::Impl::nm_per_d_L() const {
    if (scale == nullptr || !scale->set())
        throw std::logic_error(fmt::format(
            "H5mdTrajectory: '{}' needs H5Output::set_reduced_units() before its first frame", group));
    return scale->d_L * 1e9;
}

double H5mdTrajectory::Impl::ps_per_t0() const {
    nm_per_d_L();  // the same check
    return scale->t0 * 1e12;
}

void H5mdTrajectory::Impl::create(std::size_t n, bool with_velocity, bool with_image) {
    const hsize_t n_h = n;
    const std::vector<hsize_t> series_chunk{max_frames_per_chunk};
    const std::vector<hsize_t> edges_chunk{max_frames_per_chunk, 3, 3};
    const std::vector<hsize_t> value_chunk = frame_chunk(n_h);

    Handle box = open_path(file, group + "/box");
    write_int_attribute(box.get(), "dimension", {3}, true);
    write_strings_attribute(box.get(), "boundary", {"periodic", "periodic", "periodic"});

    Handle pos_group = open_path(file, group + "/position");
    step = create_dataset(pos_group.get(), "step", group + "/position/step", H5T_STD_I64LE, {0},
                          &series_chunk);
    time = create_dataset(pos_group.get(), "time", group + "/position/time", H5T_IEEE_F64LE,
                          {0}, &series_chunk);
    position = create_dataset(pos_group.get(), "value", group + "/position/value",
                              H5T_IEEE_F64LE, {0, n_h, 3}, &value_chunk);

    // One clock for every element: step and time are hard links to position's.
    const auto link_clock = [&](hid_t element, const std::string& where) {
        for (const char* name : {"step", "time"})
            check(
                H5Lcreate_hard(pos_group.get(), name, element, name, H5P_DEFAULT, H5P_DEFAULT),
                fmt::format("linking '{}/{}'", where, name));
    };
    Handle edges_group = open_path(file, group + "/box/edges");
    edges = create_dataset(edges_group.get(), "value", group + "/box/edges/value",
                           H5T_IEEE_F64LE, {0, 3, 3}, &edges_chunk);
    link_clock(edges_group.get(), group + "/box/edges");
    if (with_velocity) {
        Handle vel_group = open_path(file, group + "/velocity");
        velocity = create_dataset(vel_group.get(), "value", group + "/velocity/value",
                                  H5T_IEEE_F64LE, {0, n_h, 3}, &value_chunk);
        link_clock(vel_group.get(), group + "/velocity");
        write_string_attribute(velocity.get(), "unit", "nm ps-1");
    }
    if (with_image) {
        Handle image_group = open_path(file, group + "/image");
        image = create_dataset(image_group.get(), "value", group + "/image/value", H5T_STD_I32LE,
                               {0, n_h, 3}, &value_chunk);
        link_clock(image_group.get(), group + "/image");
    }
    write_string_attribute(time.get(), "unit", "ps");
    write_string_attribute(position.get(), "unit", "nm");
    write_string_attribute(edges.get(), "unit", "nm");
    n_particles = n;
    has_velocity = with_velocity;
    has_image = with_image;
}

H5mdTrajectory::H5mdTrajectory(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
H5mdTrajectory::~H5mdTrajectory() = default;

void H5mdTrajectory::append(std::int64_t step, double time, const std::vector<Vec3>& position,
                            const std::vector<Vec3>* velocity, const Mat3& box_edges,
                            const std::vector<Eigen::Vector3i>* image) {
    Impl& s = *m_impl;
    s.require_open();
    const char* who = "H5mdTrajectory";
    if (position.empty())
        throw std::invalid_argument(
            fmt::format("{}: '{}' position must not be empty", who, s.group));
    if (velocity != nullptr && velocity->size() != position.size())
        throw std::invalid_argument(fmt::format("{}: '{}' has {} velocities for {} positions", who,
                                                s.group, velocity->size(), position.size()));
    if (image != nullptr && image->size() != position.size())
        throw std::invalid_argument(fmt::format("{}: '{}' has {} images for {} positions", who,
                                                s.group, image->size(), position.size()));
    if (s.has_particles && position.size() != s.n_particles)
        throw std::invalid_argument(fmt::format("{}: '{}' has {} species and radii, got {} positions",
                                                who, s.group, s.n_particles, position.size()));
    const double length = s.nm_per_d_L();
    const double clock = s.ps_per_t0();
    if (s.frames > 0) {
        if (position.size() != s.n_particles)
            throw std::invalid_argument(
                fmt::format("{}: '{}' has N = {}, got {} positions at step {}", who, s.group,
                            s.n_particles, position.size(), step));
        if ((velocity != nullptr) != s.has_velocity)
            throw std::invalid_argument(fmt::format(
                "{}: '{}' velocity must be given on every frame or on none (first frame: {})", who,
                s.group, s.has_velocity ? "given" : "not given"));
        if ((image != nullptr) != s.has_image)
            throw std::invalid_argument(fmt::format(
                "{}: '{}' image must be given on every frame or on none (first frame: {})", who,
                s.group, s.has_image ? "given" : "not given"));
        if (step <= s.last_step)
            throw std::invalid_argument(fmt::format("{}: '{}' step must increase, got {} after {}",
                                                    who, s.group, step, s.last_step));
    }
    naming_file(s.file_name, [&] {
        if (s.frames == 0) s.create(position.size(), velocity != nullptr, image != nullptr);

        double edges[9];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) edges[3 * i + j] = box_edges(i, j) * length;
        const double t_ps = time * clock;
        const hsize_t row = s.frames;
        const hsize_t n = s.n_particles;
        const auto in_nm = [](const std::vector<Vec3>& xs, double factor) {
            std::vector<double> out(3 * xs.size());
            for (std::size_t i = 0; i < xs.size(); ++i)
                for (int d = 0; d < 3; ++d) out[3 * i + static_cast<std::size_t>(d)] = xs[i][d] * factor;
            return out;
        };
        append_row(s.step.get(), row, H5T_NATIVE_INT64, {}, &step, "position/step");
        append_row(s.time.get(), row, H5T_NATIVE_DOUBLE, {}, &t_ps, "position/time");
        append_row(s.edges.get(), row, H5T_NATIVE_DOUBLE, {3, 3}, edges, "box/edges/value");
        append_row(s.position.get(), row, H5T_NATIVE_DOUBLE, {n, 3}, in_nm(position, length).data(),
                   "position/value");
        if (velocity != nullptr)
            append_row(s.velocity.get(), row, H5T_NATIVE_DOUBLE, {n, 3},
                       in_nm(*velocity, length / clock).data(), "velocity/value");
        if (image != nullptr) {
            std::vector<int> counts(3 * n);
            for (std::size_t i = 0; i < n; ++i)
                for (int d = 0; d < 3; ++d) counts[3 * i + static_cast<std::size_t>(d)] = (*image)[i][d];
            append_row(s.image.get(), row, H5T_NATIVE_INT, {n, 3}, counts.data(), "image/value");
        }
    });
    ++s.frames;
    s.last_step = step;
}

void H5mdTrajectory::set_particles(const std::vector<int>& species, const std::vector<double>& radius) {
    Impl& s = *m_impl;
    s.require_open();
    const char* who = "H5mdTrajectory";
    if (s.has_particles)
        throw std::invalid_argument(fmt::format("{}: '{}' species and radius are already written", who, s.group));
    if (species.empty() || species.size() != radius.size())
        throw std::invalid_argument(fmt::format("{}: '{}' needs as many species as radii (> 0), got {} and {}",
                                                who, s.group, species.size(), radius.size()));
    if (s.frames > 0 && species.size() != s.n_particles)
        throw std::invalid_argument(fmt::format("{}: '{}' has N = {}, got {} species and radii", who, s.group,
                                                s.n_particles, species.size()));
    const double length = s.nm_per_d_L();
    naming_file(s.file_name, [&] {
        Handle group = open_path(s.file, s.group);
        const hsize_t n = species.size();
        Handle sp = create_dataset(group.get(), "species", s.group + "/species", H5T_STD_I32LE, {n}, nullptr);
        check(H5Dwrite(sp.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, species.data()),
              fmt::format("writing '{}/species'", s.group));
        std::vector<double> r(radius);
        for (double& x : r) x *= length;
        Handle ra = create_dataset(group.get(), "radius", s.group + "/radius", H5T_IEEE_F64LE, {n}, nullptr);
        check(H5Dwrite(ra.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r.data()),
              fmt::format("writing '{}/radius'", s.group));
        write_string_attribute(ra.get(), "unit", "nm");
    });
    s.n_particles = species.size();
    s.has_particles = true;
}

std::size_t H5mdTrajectory::frames() const { return m_impl->frames; }

}  // namespace edwards
