// HDF5 output through the C API: datasets, attributes, H5MD trajectories, atomic close.
#include "edwards/io/H5Output.hpp"

#include <hdf5.h>
#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <fmt/format.h>

#include "edwards/core/Version.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace edwards {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

using Closer = herr_t (*)(hid_t);

/// Owns one HDF5 identifier and closes it with the matching H5?close.
class Handle {
public:
    Handle() = default;
    Handle(hid_t id, Closer closer) : m_id(id), m_closer(closer) {}
    ~Handle() { reset(); }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    Handle(Handle&& other) noexcept
        : m_id(std::exchange(other.m_id, H5I_INVALID_HID)), m_closer(other.m_closer) {}
    Handle& operator=(Handle&& other) noexcept {
        if (this != &other) {
            reset();
            m_id = std::exchange(other.m_id, H5I_INVALID_HID);
            m_closer = other.m_closer;
        }
        return *this;
    }

    hid_t get() const { return m_id; }
    bool valid() const { return m_id >= 0; }
    void reset() noexcept { static_cast<void>(close()); }
    /// Close now and return the library's status (negative on failure).
    herr_t close() noexcept {
        const herr_t status = m_id >= 0 ? m_closer(m_id) : 0;
        m_id = H5I_INVALID_HID;
        return status;
    }

private:
    hid_t m_id = H5I_INVALID_HID;
    Closer m_closer = nullptr;
};

Handle checked(hid_t id, Closer closer, const std::string& what) {
    if (id < 0) throw std::runtime_error(fmt::format("H5Output: {} failed", what));
    return Handle(id, closer);
}

void check(herr_t status, const std::string& what) {
    if (status < 0) throw std::runtime_error(fmt::format("H5Output: {} failed", what));
}

/// "a//b/" -> {"a", "b"}; "" and "/" -> {} (the root).
std::vector<std::string> split_path(const std::string& path) {
    std::vector<std::string> parts;
    std::size_t begin = 0;
    while (begin <= path.size()) {
        const std::size_t end = std::min(path.find('/', begin), path.size());
        if (end > begin) parts.push_back(path.substr(begin, end - begin));
        begin = end + 1;
    }
    return parts;
}

std::string join_path(const std::vector<std::string>& parts, const std::string& leaf = "") {
    std::string out;
    for (const auto& part : parts) out += "/" + part;
    if (!leaf.empty()) out += "/" + leaf;
    return out.empty() ? "/" : out;
}

void require_name(const std::string& name, const char* who, const char* what) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
        throw std::invalid_argument(
            fmt::format("{}: {} must be a non-empty name without '/', got '{}'", who, what, name));
}

/// Open the object at `parts` (from the root), creating missing groups.
/// Existing intermediate objects must be groups; the last one may be a
/// dataset if `leaf_may_be_dataset`.
Handle open_path(hid_t file, const std::vector<std::string>& parts, bool leaf_may_be_dataset) {
    Handle current = checked(H5Gopen2(file, "/", H5P_DEFAULT), H5Gclose, "opening the root group");
    std::vector<std::string> so_far;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        so_far.push_back(part);
        const std::string where = join_path(so_far);
        const htri_t exists = H5Lexists(current.get(), part.c_str(), H5P_DEFAULT);
        check(exists, fmt::format("looking up '{}'", where));
        Handle next;
        if (exists > 0) {
            next = checked(H5Oopen(current.get(), part.c_str(), H5P_DEFAULT), H5Oclose,
                           fmt::format("opening '{}'", where));
            const bool is_group = H5Iget_type(next.get()) == H5I_GROUP;
            const bool last = i + 1 == parts.size();
            if (!is_group && !(last && leaf_may_be_dataset))
                throw std::invalid_argument(
                    fmt::format("H5Output: '{}' exists and is not a group", where));
        } else {
            next = checked(
                H5Gcreate2(current.get(), part.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                H5Gclose, fmt::format("creating group '{}'", where));
        }
        current = std::move(next);
    }
    return current;
}

Handle open_path(hid_t file, const std::string& path) {
    return open_path(file, split_path(path), false);
}

Handle utf8_string_type() {
    Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copying the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE), "making a variable-length string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "setting the UTF-8 character set");
    return type;
}

/// Create attribute `name` on `object` (replacing an existing one) and write `data`.
void write_attribute_raw(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                         const std::vector<hsize_t>& dims, const void* data) {
    const htri_t exists = H5Aexists(object, name.c_str());
    check(exists, fmt::format("looking up attribute '{}'", name));
    if (exists > 0)
        check(H5Adelete(object, name.c_str()), fmt::format("deleting attribute '{}'", name));
    Handle space =
        dims.empty()
            ? checked(H5Screate(H5S_SCALAR), H5Sclose, "creating a scalar dataspace")
            : checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                      H5Sclose, "creating a dataspace");
    Handle attribute =
        checked(H5Acreate2(object, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, fmt::format("creating attribute '{}'", name));
    check(H5Awrite(attribute.get(), mem_type, data), fmt::format("writing attribute '{}'", name));
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value) {
    const Handle type = utf8_string_type();
    const char* text = value.c_str();
    write_attribute_raw(object, name, type.get(), type.get(), {}, &text);
}

void write_strings_attribute(hid_t object, const std::string& name,
                             const std::vector<std::string>& values) {
    const Handle type = utf8_string_type();
    std::vector<const char*> texts;
    for (const auto& value : values) texts.push_back(value.c_str());
    write_attribute_raw(object, name, type.get(), type.get(), {values.size()}, texts.data());
}

/// Scalar (dims empty) or 1-D 32-bit integer attribute.
void write_int_attribute(hid_t object, const std::string& name, const std::vector<int>& values,
                         bool scalar) {
    const std::vector<hsize_t> dims =
        scalar ? std::vector<hsize_t>{} : std::vector<hsize_t>{values.size()};
    write_attribute_raw(object, name, H5T_STD_I32LE, H5T_NATIVE_INT, dims, values.data());
}

/// A dataset `name` under `parent`; extendible along its first dimension
/// (starting empty, dims[0] ignored) if `chunk` is given, else fixed.
Handle create_dataset(hid_t parent, const std::string& name, const std::string& where,
                      hid_t file_type, std::vector<hsize_t> dims,
                      const std::vector<hsize_t>* chunk) {
    const htri_t exists = H5Lexists(parent, name.c_str(), H5P_DEFAULT);
    check(exists, fmt::format("looking up '{}'", where));
    if (exists > 0)
        throw std::invalid_argument(fmt::format("H5Output: '{}' already exists", where));
    Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "creating a property list");
    std::vector<hsize_t> max_dims = dims;
    if (chunk != nullptr) {
        dims[0] = 0;
        max_dims[0] = H5S_UNLIMITED;
        check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk->size()), chunk->data()),
              fmt::format("setting the chunk shape of '{}'", where));
    }
    Handle space =
        checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
                H5Sclose, fmt::format("creating the dataspace of '{}'", where));
    return checked(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                              H5P_DEFAULT),
                   H5Dclose, fmt::format("creating dataset '{}'", where));
}

/// Grow an extendible dataset of shape (T, inner...) to T + 1 and write the
/// new row from `data` (inner elements of `mem_type`).
void append_row(hid_t dataset, hsize_t row, hid_t mem_type, const std::vector<hsize_t>& inner,
                const void* data, const char* what) {
    std::vector<hsize_t> extent{row + 1};
    extent.insert(extent.end(), inner.begin(), inner.end());
    check(H5Dset_extent(dataset, extent.data()), fmt::format("extending '{}'", what));
    Handle file_space =
        checked(H5Dget_space(dataset), H5Sclose, fmt::format("dataspace of '{}'", what));
    std::vector<hsize_t> start(extent.size(), 0);
    start[0] = row;
    std::vector<hsize_t> count = extent;
    count[0] = 1;
    check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                              nullptr),
          fmt::format("selecting frame {} of '{}'", row, what));
    Handle mem_space =
        checked(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), H5Sclose,
                "creating a memory dataspace");
    check(H5Dwrite(dataset, mem_type, mem_space.get(), file_space.get(), H5P_DEFAULT, data),
          fmt::format("writing frame {} of '{}'", row, what));
}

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

std::string default_author() {
    for (const char* key : {"USER", "LOGNAME"}) {
        const char* value = std::getenv(key);
        if (value != nullptr && *value != '\0') return value;
    }
    passwd entry{};
    passwd* found = nullptr;
    std::vector<char> buffer(16384);
    if (getpwuid_r(::getuid(), &entry, buffer.data(), buffer.size(), &found) == 0 &&
        found != nullptr && found->pw_name != nullptr && *found->pw_name != '\0')
        return found->pw_name;
    return "unknown";
}

}  // namespace

// ---------------------------------------------------------------------------
// H5mdTrajectory

struct H5mdTrajectory::Impl {
    hid_t file = H5I_INVALID_HID;  ///< not owned: the H5Output's file
    std::string group;             ///< "particles/<name>"
    std::string length_unit = "d_L";
    std::string time_unit = "t0";
    std::string velocity_unit = "d_L/t0";
    std::size_t n_particles = 0;
    bool has_velocity = false;
    std::size_t frames = 0;
    std::int64_t last_step = 0;
    bool closed = false;
    Handle step, time, position, velocity, edges;

    void require_open() const {
        if (closed)
            throw std::logic_error(
                fmt::format("H5mdTrajectory: '{}' used after H5Output::close()", group));
    }

    void create(std::size_t n, bool with_velocity) {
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
        }
        n_particles = n;
        has_velocity = with_velocity;
        write_units();
    }

    void write_units() {
        if (!step.valid()) return;  // datasets not created yet: units applied on creation
        write_string_attribute(time.get(), "unit", time_unit);
        write_string_attribute(position.get(), "unit", length_unit);
        write_string_attribute(edges.get(), "unit", length_unit);
        if (velocity.valid()) write_string_attribute(velocity.get(), "unit", velocity_unit);
    }

    void release() noexcept {
        velocity.reset();
        position.reset();
        edges.reset();
        time.reset();
        step.reset();
        closed = true;
    }
};

H5mdTrajectory::H5mdTrajectory(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}
H5mdTrajectory::~H5mdTrajectory() = default;

void H5mdTrajectory::append(std::int64_t step, double time, const std::vector<Vec3>& position,
                            const std::vector<Vec3>* velocity, const Mat3& box_edges) {
    Impl& s = *m_impl;
    s.require_open();
    const char* who = "H5mdTrajectory";
    if (position.empty())
        throw std::invalid_argument(
            fmt::format("{}: '{}' position must not be empty", who, s.group));
    if (velocity != nullptr && velocity->size() != position.size())
        throw std::invalid_argument(fmt::format("{}: '{}' has {} velocities for {} positions", who,
                                                s.group, velocity->size(), position.size()));
    if (s.frames > 0) {
        if (position.size() != s.n_particles)
            throw std::invalid_argument(
                fmt::format("{}: '{}' has N = {}, got {} positions at step {}", who, s.group,
                            s.n_particles, position.size(), step));
        if ((velocity != nullptr) != s.has_velocity)
            throw std::invalid_argument(fmt::format(
                "{}: '{}' velocity must be given on every frame or on none (first frame: {})", who,
                s.group, s.has_velocity ? "given" : "not given"));
        if (step <= s.last_step)
            throw std::invalid_argument(fmt::format("{}: '{}' step must increase, got {} after {}",
                                                    who, s.group, step, s.last_step));
    } else {
        s.create(position.size(), velocity != nullptr);
    }

    double edges[9];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) edges[3 * i + j] = box_edges(i, j);
    const hsize_t row = s.frames;
    const hsize_t n = s.n_particles;
    append_row(s.step.get(), row, H5T_NATIVE_INT64, {}, &step, "position/step");
    append_row(s.time.get(), row, H5T_NATIVE_DOUBLE, {}, &time, "position/time");
    append_row(s.edges.get(), row, H5T_NATIVE_DOUBLE, {3, 3}, edges, "box/edges/value");
    append_row(s.position.get(), row, H5T_NATIVE_DOUBLE, {n, 3}, position.data()->data(),
               "position/value");
    if (velocity != nullptr)
        append_row(s.velocity.get(), row, H5T_NATIVE_DOUBLE, {n, 3}, velocity->data()->data(),
                   "velocity/value");
    ++s.frames;
    s.last_step = step;
}

void H5mdTrajectory::set_units(std::string length_unit, std::string time_unit,
                               std::string velocity_unit) {
    m_impl->require_open();
    m_impl->length_unit = std::move(length_unit);
    m_impl->time_unit = std::move(time_unit);
    m_impl->velocity_unit = std::move(velocity_unit);
    m_impl->write_units();
}

std::size_t H5mdTrajectory::frames() const { return m_impl->frames; }

// ---------------------------------------------------------------------------
// H5Output

struct H5Output::Impl {
    // Declaration order is destruction order reversed: trajectories close
    // their datasets, then the file closes, then the temporary is removed.
    TempPath temp;
    Handle file;
    std::map<std::string, std::unique_ptr<H5mdTrajectory>> trajectories;
    bool closed = false;

    explicit Impl(std::filesystem::path final_path) : temp(std::move(final_path)) {}
};

H5Output::Impl& H5Output::open_impl(const char* what) {
    if (!m_impl) throw std::logic_error(fmt::format("H5Output: {} on a moved-from object", what));
    if (m_impl->closed)
        throw std::logic_error(fmt::format("H5Output: {} after close() of '{}'", what,
                                           m_impl->temp.final_path().string()));
    return *m_impl;
}

H5Output::H5Output(std::filesystem::path final_path)
    : m_impl(std::make_unique<Impl>(std::move(final_path))) {
    const std::filesystem::path dir = m_impl->temp.final_path().parent_path();
    if (!dir.empty()) {
        std::error_code error;
        std::filesystem::create_directories(dir, error);
        if (error)
            throw std::system_error(error,
                                    fmt::format("H5Output: cannot create '{}'", dir.string()));
    }
    // Superblock v2 (H5MD recommends file format 2), readable by HDF5 >= 1.8.
    // CLOSE_SEMI: H5Fclose fails if an object is still open instead of
    // silently keeping the file open, so close() never renames an unflushed file.
    Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "creating a property list");
    check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_V18), "setting the format");
    check(H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_SEMI), "setting the close degree");
    const std::string temp = m_impl->temp.temp().string();
    m_impl->file = checked(H5Fcreate(temp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()),
                           H5Fclose, fmt::format("creating '{}'", temp));

    const hid_t file = m_impl->file.get();
    {
        Handle h5md = open_path(file, "h5md");
        write_int_attribute(h5md.get(), "version", {1, 1}, false);
    }
    {
        Handle author = open_path(file, "h5md/author");
        write_string_attribute(author.get(), "name", default_author());
    }
    {
        Handle creator = open_path(file, "h5md/creator");
        write_string_attribute(creator.get(), "name", "edwards");
        write_string_attribute(creator.get(), "version", fmt::format("{}+{}", version, git_hash));
    }
}

H5Output::~H5Output() = default;
H5Output::H5Output(H5Output&&) noexcept = default;
H5Output& H5Output::operator=(H5Output&&) noexcept = default;

void H5Output::write_series(const std::string& group_path, const std::string& name,
                            const std::vector<double>& values, const std::string& unit) {
    Impl& s = open_impl("write_series");
    require_name(name, "H5Output", "dataset name");
    const auto parts = split_path(group_path);
    const std::string where = join_path(parts, name);
    Handle parent = open_path(s.file.get(), parts, false);
    Handle dataset =
        create_dataset(parent.get(), name, where, H5T_IEEE_F64LE, {values.size()}, nullptr);
    if (!values.empty())
        check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       values.data()),
              fmt::format("writing '{}'", where));
    write_string_attribute(dataset.get(), "unit", unit);
}

void H5Output::write_matrix(const std::string& group_path, const std::string& name,
                            const std::vector<double>& row_major, std::size_t rows,
                            std::size_t cols, const std::string& unit) {
    Impl& s = open_impl("write_matrix");
    require_name(name, "H5Output", "dataset name");
    const auto parts = split_path(group_path);
    const std::string where = join_path(parts, name);
    if (row_major.size() != rows * cols)
        throw std::invalid_argument(
            fmt::format("H5Output: '{}' needs rows * cols = {} * {} = {} values, got {}", where,
                        rows, cols, rows * cols, row_major.size()));
    Handle parent = open_path(s.file.get(), parts, false);
    Handle dataset =
        create_dataset(parent.get(), name, where, H5T_IEEE_F64LE, {rows, cols}, nullptr);
    if (!row_major.empty())
        check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       row_major.data()),
              fmt::format("writing '{}'", where));
    write_string_attribute(dataset.get(), "unit", unit);
}

void H5Output::write_attribute(const std::string& group_path, const std::string& name,
                               const std::string& value) {
    Impl& s = open_impl("write_attribute");
    require_name(name, "H5Output", "attribute name");
    Handle object = open_path(s.file.get(), split_path(group_path), true);
    write_string_attribute(object.get(), name, value);
}

void H5Output::write_attribute(const std::string& group_path, const std::string& name,
                               double value) {
    Impl& s = open_impl("write_attribute");
    require_name(name, "H5Output", "attribute name");
    Handle object = open_path(s.file.get(), split_path(group_path), true);
    write_attribute_raw(object.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
}

void H5Output::set_author(const std::string& name) {
    Impl& s = open_impl("set_author");
    Handle author = open_path(s.file.get(), "h5md/author");
    write_string_attribute(author.get(), "name", name);
}

H5mdTrajectory& H5Output::trajectory(const std::string& group) {
    Impl& s = open_impl("trajectory");
    require_name(group, "H5Output", "trajectory group");
    auto found = s.trajectories.find(group);
    if (found != s.trajectories.end()) return *found->second;
    auto impl = std::make_unique<H5mdTrajectory::Impl>();
    impl->file = s.file.get();
    impl->group = "particles/" + group;
    std::unique_ptr<H5mdTrajectory> trajectory(new H5mdTrajectory(std::move(impl)));
    return *s.trajectories.emplace(group, std::move(trajectory)).first->second;
}

void H5Output::close() {
    if (!m_impl) throw std::logic_error("H5Output: close on a moved-from object");
    Impl& s = *m_impl;
    if (s.closed) return;
    s.closed = true;
    for (auto& [name, trajectory] : s.trajectories) trajectory->m_impl->release();
    if (s.file.close() < 0)
        throw std::runtime_error(
            fmt::format("H5Output: closing '{}' failed", s.temp.temp().string()));
    s.temp.commit();
}

const std::filesystem::path& H5Output::final_path() const { return m_impl->temp.final_path(); }
const std::filesystem::path& H5Output::temp_path() const { return m_impl->temp.temp(); }

}  // namespace edwards
