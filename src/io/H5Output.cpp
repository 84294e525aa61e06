// H5Output: the run's HDF5 file with its H5MD header, series, matrices, attributes, and atomic close.
#include "edwards/io/H5Output.hpp"

#include <hdf5.h>
#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "H5Objects.hpp"
#include "H5mdTrajectoryImpl.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace edwards {

using namespace h5_io;

namespace {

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
    init_library();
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
    naming_file(s.temp.final_path(), [&] {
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
    });
}

void H5Output::write_matrix(const std::string& group_path, const std::string& name,
                            const std::vector<double>& row_major, std::size_t rows,
                            std::size_t cols, const std::string& unit) {
    Impl& s = open_impl("write_matrix");
    naming_file(s.temp.final_path(), [&] {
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
    });
}

void H5Output::write_attribute(const std::string& group_path, const std::string& name,
                               const std::string& value) {
    Impl& s = open_impl("write_attribute");
    naming_file(s.temp.final_path(), [&] {
        require_name(name, "H5Output", "attribute name");
        Handle object = open_path(s.file.get(), split_path(group_path), true);
        write_string_attribute(object.get(), name, value);
    });
}

void H5Output::write_attribute(const std::string& group_path, const std::string& name,
                               double value) {
    Impl& s = open_impl("write_attribute");
    naming_file(s.temp.final_path(), [&] {
        require_name(name, "H5Output", "attribute name");
        Handle object = open_path(s.file.get(), split_path(group_path), true);
        write_attribute_raw(object.get(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &value);
    });
}

void H5Output::set_author(const std::string& name) {
    Impl& s = open_impl("set_author");
    naming_file(s.temp.final_path(), [&] {
        Handle author = open_path(s.file.get(), "h5md/author");
        write_string_attribute(author.get(), "name", name);
    });
}

H5mdTrajectory& H5Output::trajectory(const std::string& group) {
    Impl& s = open_impl("trajectory");
    require_name(group, "H5Output", "trajectory group");
    auto found = s.trajectories.find(group);
    if (found != s.trajectories.end()) return *found->second;
    auto impl = std::make_unique<H5mdTrajectory::Impl>();
    impl->file = s.file.get();
    impl->group = "particles/" + group;
    impl->file_name = s.temp.final_path();
    std::unique_ptr<H5mdTrajectory> trajectory(new H5mdTrajectory(std::move(impl)));
    return *s.trajectories.emplace(group, std::move(trajectory)).first->second;
}

void H5Output::close() {
    if (!m_impl) throw std::logic_error("H5Output: close on a moved-from object");
    Impl& s = *m_impl;
    if (s.closed) return;
    s.closed = true;
    for (auto& [name, trajectory] : s.trajectories) trajectory->m_impl->release();
    if (s.file.close() < 0) {
        const std::string why = library_error();
        throw std::runtime_error(fmt::format("H5Output: writing '{}' failed{}{} (the file is removed)",
                                             s.temp.final_path().string(), why.empty() ? "" : ": ", why));
    }
    s.temp.commit();
}

const std::filesystem::path& H5Output::final_path() const { return m_impl->temp.final_path(); }
const std::filesystem::path& H5Output::temp_path() const { return m_impl->temp.temp(); }

}  // namespace edwards
