// HDF5 through the C API: checked calls, group paths, attributes, and datasets written whole or by rows.
#include "H5Objects.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

namespace edwards::h5_io {

namespace {

/// A variable-length UTF-8 string type.
Handle utf8_string_type() {
    Handle type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "copying the string type");
    check(H5Tset_size(type.get(), H5T_VARIABLE), "making a variable-length string type");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "setting the UTF-8 character set");
    return type;
}

/// H5Ewalk2 callback: keep the innermost (first visited) frame's description.
herr_t keep_innermost(unsigned n, const H5E_error2_t* frame, void* out) {
    if (n == 0 && frame->desc != nullptr) *static_cast<std::string*>(out) = frame->desc;
    return 0;
}

}  // namespace

void init_library() {
    static std::once_flag once;
    std::call_once(once, [] {
        // No exit-time clean-up: after a failed H5Fclose (a full disk) HDF5 1.10's own atexit
        // handler crashes closing the half-closed file again. Every object is closed by its Handle
        // and a file by H5Output::close, so nothing is left for the handler to flush.
        H5dont_atexit();
        // No printed error stack: failures become exceptions carrying the innermost message.
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    });
}

std::string library_error() {
    std::string desc;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &desc);
    H5Eclear2(H5E_DEFAULT);
    // The POSIX driver's message ends with "..., error message = 'No space left on device', buf = ...".
    const std::string key = "error message = '";
    const std::size_t at = desc.find(key);
    if (at != std::string::npos) {
        const std::size_t end = desc.find('\'', at + key.size());
        return desc.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
    }
    return desc;
}

namespace {
std::string failure(const std::string& what) {
    const std::string why = library_error();
    return why.empty() ? fmt::format("H5Output: {} failed", what) : fmt::format("H5Output: {} failed: {}", what, why);
}
}  // namespace

Handle checked(hid_t id, Closer closer, const std::string& what) {
    if (id < 0) throw std::runtime_error(failure(what));
    return Handle(id, closer);
}

void check(herr_t status, const std::string& what) {
    if (status < 0) throw std::runtime_error(failure(what));
}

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

std::string join_path(const std::vector<std::string>& parts, const std::string& leaf) {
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

void write_doubles_attribute(hid_t object, const std::string& name,
                             const std::vector<double>& values) {
    write_attribute_raw(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()},
                        values.data());
}

SiUnit to_si(const std::string& unit, const ReducedScale& scale, const std::string& who) {
    struct Entry {
        const char* given;
        const char* si;
        int d_L, t0, G;  // exponents of the reduced scale in the factor
    };
    static const Entry table[] = {
        {"1", "", 0, 0, 0},           {"d_L", "m", 1, 0, 0},      {"d_L^2", "m2", 2, 0, 0},
        {"t0", "s", 0, 1, 0},
        {"1/t0", "s-1", 0, -1, 0},    {"d_L/t0", "m s-1", 1, -1, 0}, {"G", "Pa", 0, 0, 1},
        {"G d_L", "N m-1", 1, 0, 1},  {"G d_L^3", "J", 3, 0, 1},  {"1/(G d_L^3)", "J-1", -3, 0, -1},
        {"m", "m", 0, 0, 0},          {"s", "s", 0, 0, 0},        {"Pa", "Pa", 0, 0, 0},
        {"J", "J", 0, 0, 0},          {"kg", "kg", 0, 0, 0},
    };
    if (unit == "ln (G d_L)^n") return {"", 1.0, unit};
    for (const Entry& e : table) {
        if (unit != e.given) continue;
        const bool reduced = e.d_L != 0 || e.t0 != 0 || e.G != 0;
        if (reduced && !scale.set())
            throw std::logic_error(fmt::format(
                "{}: unit '{}' is reduced and H5Output::set_reduced_units() was not called", who,
                unit));
        const double factor = std::pow(scale.d_L, e.d_L) * std::pow(scale.t0, e.t0) *
                              std::pow(scale.G, e.G);
        return {e.si, reduced ? factor : 1.0, ""};
    }
    std::string allowed;
    for (const Entry& e : table) allowed += fmt::format("{}'{}'", allowed.empty() ? "" : ", ", e.given);
    throw std::invalid_argument(fmt::format("{}: unit '{}' is not one of {}, 'ln (G d_L)^n'", who,
                                            unit, allowed));
}

void write_unit_attribute(hid_t object, const SiUnit& si) {
    if (!si.unit.empty()) write_string_attribute(object, "unit", si.unit);
    if (!si.reduced.empty()) write_string_attribute(object, "reduced_unit", si.reduced);
}

void write_int_attribute(hid_t object, const std::string& name, const std::vector<int>& values,
                         bool scalar) {
    const std::vector<hsize_t> dims =
        scalar ? std::vector<hsize_t>{} : std::vector<hsize_t>{values.size()};
    write_attribute_raw(object, name, H5T_STD_I32LE, H5T_NATIVE_INT, dims, values.data());
}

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
        // Why deflate (level 1): a chunk takes its full size on disk however little of it is
        // filled, and a one-frame group (a prepared packing, an end state) fills a few percent of
        // its chunks; compressed, the empty rest costs almost nothing. Every HDF5 reader (h5py,
        // MDAnalysis) decodes deflate. Without the filter the chunks are stored as they are.
        if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0)
            check(H5Pset_deflate(dcpl.get(), 1), fmt::format("setting the compression of '{}'", where));
    }
    Handle space =
        checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), max_dims.data()),
                H5Sclose, fmt::format("creating the dataspace of '{}'", where));
    return checked(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, dcpl.get(),
                              H5P_DEFAULT),
                   H5Dclose, fmt::format("creating dataset '{}'", where));
}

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

}  // namespace edwards::h5_io
