// H5Output: the run's HDF5 file with its H5MD header, series, matrices, attributes, and atomic close.
#include "edwards/io/H5Output.hpp"

#include <hdf5.h>
#include <pwd.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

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

/// `values` times `factor` (a copy; the caller's data stay as given).
std::vector<double> scaled(const std::vector<double>& values, double factor) {
    std::vector<double> out(values);
    if (factor != 1.0)
        for (double& v : out) v *= factor;
    return out;
}

/// A JSON object as the group at `path`: objects as subgroups, scalars and
/// homogeneous arrays as attributes, anything else as its JSON text.
void write_json(hid_t file, const std::string& path, const nlohmann::json& value) {
    Handle group = open_path(file, path);
    const hid_t object = group.get();
    for (const auto& [key, item] : value.items()) {
        require_name(key, "H5Output", "parameter name");
        if (item.is_object()) {
            write_json(file, path + "/" + key, item);
        } else if (item.is_boolean()) {
            write_int_attribute(object, key, {item.get<bool>() ? 1 : 0}, true);
        } else if (item.is_number_integer()) {
            const std::int64_t x = item.get<std::int64_t>();
            write_attribute_raw(object, key, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, &x);
        } else if (item.is_number()) {
            const double x = item.get<double>();
            write_attribute_raw(object, key, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &x);
        } else if (item.is_string()) {
            write_string_attribute(object, key, item.get<std::string>());
        } else if (item.is_array() && !item.empty() &&
                   std::all_of(item.begin(), item.end(), [](const auto& e) { return e.is_number(); })) {
            write_doubles_attribute(object, key, item.get<std::vector<double>>());
        } else if (item.is_array() && !item.empty() &&
                   std::all_of(item.begin(), item.end(), [](const auto& e) { return e.is_string(); })) {
            write_strings_attribute(object, key, item.get<std::vector<std::string>>());
        } else {
            write_string_attribute(object, key, item.dump());
        }
    }
}

}  // namespace

struct H5Output::Impl {
    // Declaration order is destruction order reversed: trajectories close
    // their datasets, then the file closes, then the temporary is removed.
    TempPath temp;
    Handle file;
    std::map<std::string, std::unique_ptr<H5mdTrajectory>> trajectories;
    ReducedScale scale;  ///< read by the trajectories (its address is stable)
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
        const SiUnit si = to_si(unit, s.scale, fmt::format("H5Output: '{}'", where));
        const std::vector<double> data = scaled(values, si.factor);
        Handle dataset =
            create_dataset(parent.get(), name, where, H5T_IEEE_F64LE, {data.size()}, nullptr);
        if (!data.empty())
            check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           data.data()),
                  fmt::format("writing '{}'", where));
        write_unit_attribute(dataset.get(), si);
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
        const SiUnit si = to_si(unit, s.scale, fmt::format("H5Output: '{}'", where));
        const std::vector<double> data = scaled(row_major, si.factor);
        Handle parent = open_path(s.file.get(), parts, false);
        Handle dataset =
            create_dataset(parent.get(), name, where, H5T_IEEE_F64LE, {rows, cols}, nullptr);
        if (!data.empty())
            check(H5Dwrite(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                           data.data()),
                  fmt::format("writing '{}'", where));
        write_unit_attribute(dataset.get(), si);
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

void H5Output::set_reduced_units(double d_L_in_m, double t0_in_s, double G_in_Pa) {
    Impl& s = open_impl("set_reduced_units");
    for (const auto& [name, value] : {std::pair{"d_L_in_m", d_L_in_m}, std::pair{"t0_in_s", t0_in_s},
                                      std::pair{"G_in_Pa", G_in_Pa}})
        if (!std::isfinite(value) || value <= 0)
            throw std::invalid_argument(
                fmt::format("H5Output: set_reduced_units {} must be finite and > 0, got {}", name, value));
    if (s.scale.set()) {
        if (s.scale.d_L == d_L_in_m && s.scale.t0 == t0_in_s && s.scale.G == G_in_Pa) return;
        throw std::logic_error(fmt::format(
            "H5Output: '{}' already has reduced units d_L = {} m, t0 = {} s, G = {} Pa (one scale per file)",
            s.temp.final_path().string(), s.scale.d_L, s.scale.t0, s.scale.G));
    }
    naming_file(s.temp.final_path(), [&] {
        Handle units = open_path(s.file.get(), "parameters/units");
        write_string_attribute(units.get(), "policy",
                               "SI values with H5MD unit attributes (dimensionless: no attribute); "
                               "particles/ in nm and ps; reduced inputs converted with d_L, t0, G");
        write_attribute_raw(units.get(), "d_L", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &d_L_in_m);
        write_attribute_raw(units.get(), "t0", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &t0_in_s);
        write_attribute_raw(units.get(), "G", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {}, &G_in_Pa);
        write_strings_attribute(units.get(), "unit", {"m", "s", "Pa"});
    });
    s.scale = {d_L_in_m, t0_in_s, G_in_Pa};
}

void H5Output::write_observable(const std::string& name, const std::vector<std::int64_t>& step,
                                const std::vector<double>& time, const std::vector<double>& value,
                                const std::string& unit) {
    Impl& s = open_impl("write_observable");
    require_name(name, "H5Output", "observable name");
    const std::string where = "observables/" + name;
    if ((!time.empty() && step.size() != time.size()) || step.size() != value.size())
        throw std::invalid_argument(
            fmt::format("H5Output: observable '{}' has {} steps, {} times and {} values", where,
                        step.size(), time.size(), value.size()));
    for (std::size_t k = 1; k < step.size(); ++k)
        if (step[k] <= step[k - 1])
            throw std::invalid_argument(fmt::format(
                "H5Output: observable '{}' steps must increase, got {} after {}", where, step[k],
                step[k - 1]));
    if (step.empty()) return;
    const std::string who = fmt::format("H5Output: '{}'", where);
    const SiUnit si = to_si(unit, s.scale, who);
    const SiUnit seconds = time.empty() ? SiUnit{} : to_si("t0", s.scale, who);
    naming_file(s.temp.final_path(), [&] {
        Handle group = open_path(s.file.get(), where);
        const hsize_t n = step.size();
        Handle st = create_dataset(group.get(), "step", where + "/step", H5T_STD_I64LE, {n}, nullptr);
        check(H5Dwrite(st.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, step.data()),
              fmt::format("writing '{}/step'", where));
        if (!time.empty()) {
            const std::vector<double> t = scaled(time, seconds.factor);
            Handle ti = create_dataset(group.get(), "time", where + "/time", H5T_IEEE_F64LE, {n}, nullptr);
            check(H5Dwrite(ti.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data()),
                  fmt::format("writing '{}/time'", where));
            write_unit_attribute(ti.get(), seconds);
        }
        const std::vector<double> v = scaled(value, si.factor);
        Handle va = create_dataset(group.get(), "value", where + "/value", H5T_IEEE_F64LE, {n}, nullptr);
        check(H5Dwrite(va.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
              fmt::format("writing '{}/value'", where));
        write_unit_attribute(va.get(), si);
    });
}

void H5Output::write_parameters(const std::string& json_text) {
    Impl& s = open_impl("write_parameters");
    const nlohmann::json scene = nlohmann::json::parse(json_text, nullptr, false);
    if (scene.is_discarded() || !scene.is_object())
        throw std::invalid_argument("H5Output: write_parameters needs a JSON object");
    naming_file(s.temp.final_path(), [&] {
        write_json(s.file.get(), "parameters/scene", scene);
        Handle group = open_path(s.file.get(), "parameters/scene");
        write_string_attribute(group.get(), "json", json_text);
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
    impl->scale = &s.scale;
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
