// One field list for writing and reading a result struct: `fields(r, f)`
// calls f on every member in order; FieldWriter puts each into an archive, FieldReader gets it back,
// bitwise. For results sent between ranks (run_distributed).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/core/Vec3.hpp"
#include "edwards/io/Archive.hpp"

namespace edwards {

struct FieldWriter {
    ArchiveWriter& a;
    void operator()(const double& v) { a.put(v); }
    void operator()(const long& v) { a.put(static_cast<std::int64_t>(v)); }
    void operator()(const int& v) { a.put(static_cast<std::int64_t>(v)); }
    void operator()(const std::size_t& v) { a.put(static_cast<std::uint64_t>(v)); }
    void operator()(const bool& v) { a.put(v); }
    void operator()(const std::string& v) { a.put(v); }
    void operator()(const Mat3& m) { a.put(std::vector<double>(m.data(), m.data() + 9)); }
    void operator()(const std::vector<long>& v) { a.put(std::vector<std::int64_t>(v.begin(), v.end())); }
    void operator()(const std::vector<Mat3>& v) {
        std::vector<double> flat;
        for (const Mat3& m : v) flat.insert(flat.end(), m.data(), m.data() + 9);
        a.put(flat);
    }
    template <class T>
    void operator()(const std::vector<std::vector<T>>& v) {
        a.put(static_cast<std::int64_t>(v.size()));
        for (const auto& x : v) (*this)(x);
    }
    template <class T>
    void operator()(const std::vector<T>& v) { a.put(v); }
};

struct FieldReader {
    ArchiveReader& a;
    void operator()(double& v) { v = a.get_double(); }
    void operator()(long& v) { v = static_cast<long>(a.get_int()); }
    void operator()(int& v) { v = static_cast<int>(a.get_int()); }
    void operator()(std::size_t& v) { v = static_cast<std::size_t>(a.get_uint()); }
    void operator()(bool& v) { v = a.get_bool(); }
    void operator()(std::string& v) { v = a.get_string(); }
    void operator()(Mat3& m) {
        const auto flat = a.get_vector<double>();
        if (flat.size() != 9) throw InputError("a result record: a 3x3 matrix of the wrong size");
        for (int i = 0; i < 9; ++i) m.data()[i] = flat[i];
    }
    void operator()(std::vector<long>& v) {
        const auto w = a.get_vector<std::int64_t>();
        v.assign(w.begin(), w.end());
    }
    void operator()(std::vector<Mat3>& v) {
        const auto flat = a.get_vector<double>();
        if (flat.size() % 9) throw InputError("a result record: matrices of the wrong size");
        v.assign(flat.size() / 9, Mat3::Zero());
        for (std::size_t k = 0; k < v.size(); ++k)
            for (int i = 0; i < 9; ++i) v[k].data()[i] = flat[9 * k + i];
    }
    template <class T>
    void operator()(std::vector<std::vector<T>>& v) {
        const std::int64_t n = a.get_int();
        if (n < 0) throw InputError("a result record: a negative count");
        v.assign(static_cast<std::size_t>(n), {});
        for (auto& x : v) (*this)(x);
    }
    template <class T>
    void operator()(std::vector<T>& v) { v = a.get_vector<T>(); }
};

}  // namespace edwards
