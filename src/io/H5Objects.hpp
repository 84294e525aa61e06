// Internal to the H5*.cpp files: an owning HDF5 handle, checked calls, group paths, attributes and datasets.
#pragma once
#include <hdf5.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace edwards::h5_io {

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

/// The reduced units of a file: d_L [m], t0 [s], G [Pa]; zero until set.
struct ReducedScale {
    double d_L = 0, t0 = 0, G = 0;
    bool set() const { return d_L > 0; }
};

/// A unit as written: the SI unit string in the H5MD grammar ("" for
/// dimensionless: no attribute) and the factor from the given unit to it.
struct SiUnit {
    std::string unit;
    double factor = 1.0;
    std::string reduced;  ///< non-empty: kept as given, named in a `reduced_unit` attribute
};

/// The SI form of `unit` (see H5Output::write_series for the accepted names);
/// std::invalid_argument from `who` for another, std::logic_error if `unit` is
/// reduced and `scale` is not set.
SiUnit to_si(const std::string& unit, const ReducedScale& scale, const std::string& who);

/// Write `unit` and `reduced_unit` attributes of `si` on `object` (none if dimensionless).
void write_unit_attribute(hid_t object, const SiUnit& si);

/// Once per process, before any other HDF5 call: no printed error stack, no exit-time clean-up.
void init_library();
/// The innermost message of HDF5's error stack (for I/O failures, the system's text such as
/// "No space left on device"), then clears the stack; empty if there is none.
std::string library_error();

/// Runs `f`; a std::runtime_error from it (a failed HDF5 call) is rethrown naming `file`.
template <class F>
decltype(auto) naming_file(const std::filesystem::path& file, F&& f) {
    try {
        return f();
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(std::string(e.what()) + " (file '" + file.string() + "')");
    }
}

/// A Handle owning `id`; std::runtime_error naming `what` if the call that returned it failed.
Handle checked(hid_t id, Closer closer, const std::string& what);

/// std::runtime_error naming `what` if `status` is negative.
void check(herr_t status, const std::string& what);

/// "a//b/" -> {"a", "b"}; "" and "/" -> {} (the root).
std::vector<std::string> split_path(const std::string& path);

/// {"a", "b"}, "c" -> "/a/b/c"; no parts and no leaf -> "/".
std::string join_path(const std::vector<std::string>& parts, const std::string& leaf = "");

/// std::invalid_argument, from `who`, unless `name` (the `what`) is one
/// non-empty path component other than "." and "..".
void require_name(const std::string& name, const char* who, const char* what);

/// Open the object at `parts` (from the root), creating missing groups.
/// Existing intermediate objects must be groups; the last one may be a
/// dataset if `leaf_may_be_dataset`.
Handle open_path(hid_t file, const std::vector<std::string>& parts, bool leaf_may_be_dataset);

/// The group at the '/'-separated `path`, created if missing.
Handle open_path(hid_t file, const std::string& path);

/// Create attribute `name` on `object` (replacing an existing one) and write `data`.
void write_attribute_raw(hid_t object, const std::string& name, hid_t file_type, hid_t mem_type,
                         const std::vector<hsize_t>& dims, const void* data);

/// A scalar variable-length UTF-8 string attribute.
void write_string_attribute(hid_t object, const std::string& name, const std::string& value);

/// A 1-D attribute of variable-length UTF-8 strings.
void write_strings_attribute(hid_t object, const std::string& name,
                             const std::vector<std::string>& values);

/// A 1-D attribute of doubles.
void write_doubles_attribute(hid_t object, const std::string& name,
                             const std::vector<double>& values);

/// Scalar (dims empty) or 1-D 32-bit integer attribute.
void write_int_attribute(hid_t object, const std::string& name, const std::vector<int>& values,
                         bool scalar);

/// A dataset `name` under `parent`; extendible along its first dimension
/// (starting empty, dims[0] ignored) if `chunk` is given, else fixed.
Handle create_dataset(hid_t parent, const std::string& name, const std::string& where,
                      hid_t file_type, std::vector<hsize_t> dims,
                      const std::vector<hsize_t>* chunk);

/// Grow an extendible dataset of shape (T, inner...) to T + 1 and write the
/// new row from `data` (inner elements of `mem_type`).
void append_row(hid_t dataset, hsize_t row, hid_t mem_type, const std::vector<hsize_t>& inner,
                const void* data, const char* what);

}  // namespace edwards::h5_io
