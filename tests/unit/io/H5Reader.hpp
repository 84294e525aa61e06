// Test support for the HDF5 writers: a read-only HDF5 file read back with the C API (shapes, values,
// attributes).
#pragma once
#include <hdf5.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace edwards::test {

namespace fs = std::filesystem;

/// A read-only HDF5 file and small typed readers; every id is closed.
class H5Reader {
public:
    explicit H5Reader(const fs::path& path)
        : m_file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {
        if (m_file < 0) throw std::runtime_error("H5Reader: cannot open " + path.string());
    }
    ~H5Reader() { H5Fclose(m_file); }
    H5Reader(const H5Reader&) = delete;
    H5Reader& operator=(const H5Reader&) = delete;

    bool exists(const std::string& path) const {
        // Walk component by component: H5Lexists needs existing parents.
        std::string so_far;
        std::size_t begin = 0;
        while (begin < path.size()) {
            const std::size_t end = std::min(path.find('/', begin), path.size());
            if (!so_far.empty()) so_far += '/';
            so_far.append(path, begin, end - begin);
            if (H5Lexists(m_file, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
            begin = end + 1;
        }
        return true;
    }

    std::vector<hsize_t> shape(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
        H5Sget_simple_extent_dims(space, dims.data(), nullptr);
        H5Sclose(space);
        H5Dclose(dataset);
        return dims;
    }

    /// Maximum dims (H5S_UNLIMITED where extendible).
    std::vector<hsize_t> max_shape(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
        std::vector<hsize_t> max_dims(dims.size());
        H5Sget_simple_extent_dims(space, dims.data(), max_dims.data());
        H5Sclose(space);
        H5Dclose(dataset);
        return max_dims;
    }

    std::vector<double> doubles(const std::string& path) const {
        return read<double>(path, H5T_NATIVE_DOUBLE);
    }
    std::vector<std::int64_t> int64s(const std::string& path) const {
        return read<std::int64_t>(path, H5T_NATIVE_INT64);
    }

    /// File datatype class and size of a dataset (e.g. H5T_INTEGER, 8).
    std::pair<H5T_class_t, std::size_t> dataset_type(const std::string& path) const {
        const hid_t dataset = open_dataset(path);
        const hid_t type = H5Dget_type(dataset);
        const auto out = std::make_pair(H5Tget_class(type), H5Tget_size(type));
        H5Tclose(type);
        H5Dclose(dataset);
        return out;
    }

    /// String attribute (scalar) or string array attribute, variable or fixed length.
    std::vector<std::string> string_attribute(const std::string& object,
                                              const std::string& name) const {
        const hid_t attribute = open_attribute(object, name);
        const hid_t file_type = H5Aget_type(attribute);
        REQUIRE(H5Tget_class(file_type) == H5T_STRING);
        const hid_t space = H5Aget_space(attribute);
        const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
        std::vector<std::string> out;
        if (H5Tis_variable_str(file_type) > 0) {
            const hid_t mem_type = H5Tcopy(H5T_C_S1);
            H5Tset_size(mem_type, H5T_VARIABLE);
            H5Tset_cset(mem_type, H5Tget_cset(file_type));
            std::vector<char*> raw(n, nullptr);
            REQUIRE(H5Aread(attribute, mem_type, raw.data()) >= 0);
            for (char* text : raw) {
                out.emplace_back(text);
                H5free_memory(text);
            }
            H5Tclose(mem_type);
        } else {
            const std::size_t size = H5Tget_size(file_type);
            std::vector<char> raw(n * size);
            REQUIRE(H5Aread(attribute, file_type, raw.data()) >= 0);
            for (std::size_t i = 0; i < n; ++i)
                out.emplace_back(raw.data() + i * size, strnlen(raw.data() + i * size, size));
        }
        H5Sclose(space);
        H5Tclose(file_type);
        H5Aclose(attribute);
        return out;
    }

    bool has_attribute(const std::string& object, const std::string& name) const {
        return H5Aexists_by_name(m_file, object.c_str(), name.c_str(), H5P_DEFAULT) > 0;
    }

    std::vector<std::int32_t> int32s(const std::string& path) const {
        return read<std::int32_t>(path, H5T_NATIVE_INT32);
    }

    std::string string_attr(const std::string& object, const std::string& name) const {
        const auto values = string_attribute(object, name);
        REQUIRE(values.size() == 1);
        return values[0];
    }

    /// Numeric attribute as doubles, with the number of dimensions of its dataspace.
    std::vector<double> numeric_attribute(const std::string& object, const std::string& name,
                                          int* rank = nullptr,
                                          H5T_class_t* type_class = nullptr) const {
        const hid_t attribute = open_attribute(object, name);
        const hid_t space = H5Aget_space(attribute);
        if (rank != nullptr) *rank = H5Sget_simple_extent_ndims(space);
        const hid_t file_type = H5Aget_type(attribute);
        if (type_class != nullptr) *type_class = H5Tget_class(file_type);
        std::vector<double> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
        REQUIRE(H5Aread(attribute, H5T_NATIVE_DOUBLE, out.data()) >= 0);
        H5Tclose(file_type);
        H5Sclose(space);
        H5Aclose(attribute);
        return out;
    }

    /// Whether two paths are the same object (hard links).
    bool same_object(const std::string& a, const std::string& b) const {
        const hid_t oa = H5Oopen(m_file, a.c_str(), H5P_DEFAULT);
        const hid_t ob = H5Oopen(m_file, b.c_str(), H5P_DEFAULT);
        H5O_info_t ia{};
        H5O_info_t ib{};
        H5Oget_info(oa, &ia);
        H5Oget_info(ob, &ib);
        H5Oclose(oa);
        H5Oclose(ob);
        return ia.fileno == ib.fileno && ia.addr == ib.addr;
    }

private:
    hid_t open_dataset(const std::string& path) const {
        const hid_t dataset = H5Dopen2(m_file, path.c_str(), H5P_DEFAULT);
        REQUIRE(dataset >= 0);
        return dataset;
    }

    hid_t open_attribute(const std::string& object, const std::string& name) const {
        const hid_t attribute =
            H5Aopen_by_name(m_file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        REQUIRE(attribute >= 0);
        return attribute;
    }

    template <typename T>
    std::vector<T> read(const std::string& path, hid_t mem_type) const {
        const hid_t dataset = open_dataset(path);
        const hid_t space = H5Dget_space(dataset);
        std::vector<T> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
        if (!out.empty())
            REQUIRE(H5Dread(dataset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
        H5Sclose(space);
        H5Dclose(dataset);
        return out;
    }

    hid_t m_file;
};

}  // namespace edwards::test
