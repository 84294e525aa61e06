// Binary checkpoint archives: exact (bitwise) round trip of doubles, integers, strings and vectors.
#pragma once
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Appends values to a byte buffer in the machine's native layout (a checkpoint is
/// read back by the same build on the same machine: it is not an exchange format; the
/// science output is run.h5 and summary.json). Every record is tagged with its kind
/// and size, and the saved file ends with a trailer holding the payload's length and
/// CRC-32 (zlib), verified before any record is read: a truncated, extended or
/// bit-flipped file is refused instead of read as junk.
class ArchiveWriter {
public:
    explicit ArchiveWriter(std::string kind);
    /// A writer that only counts: every put adds its record's size to size() and stores nothing.
    /// Write an archive into it first, then reserve(size()) in the real writer, and the buffer
    /// holds exactly the archive (no growth by doubling: a checkpoint of a 10^6-sphere record
    /// would otherwise peak near 3x its bytes).
    static ArchiveWriter sizing(std::string kind);
    /// The bytes written so far (a sizing writer's count).
    std::size_t size() const { return m_counting ? m_count : m_buf.size(); }
    void reserve(std::size_t bytes) { m_buf.reserve(bytes); }

    void put(double v) { raw('d', &v, sizeof v); }
    void put(std::int64_t v) { raw('i', &v, sizeof v); }
    void put(std::uint64_t v) { raw('u', &v, sizeof v); }
    void put(bool v) { put(static_cast<std::int64_t>(v)); }
    void put(const std::string& s);
    void put(const std::vector<double>& v) { vec('D', v.data(), v.size(), sizeof(double)); }
    void put(const std::vector<int>& v) { vec('I', v.data(), v.size(), sizeof(int)); }
    void put(const std::vector<std::int64_t>& v) { vec('L', v.data(), v.size(), sizeof(std::int64_t)); }
    void put(const std::vector<std::uint32_t>& v) { vec('W', v.data(), v.size(), sizeof(std::uint32_t)); }
    void put(const std::vector<std::uint16_t>& v) { vec('H', v.data(), v.size(), sizeof(std::uint16_t)); }
    void put(const std::vector<Vec3>& v) { vec('V', v.data(), v.size(), sizeof(Vec3)); }
    void put(const std::vector<Eigen::Vector3i>& v) { vec('J', v.data(), v.size(), sizeof(Eigen::Vector3i)); }
    void put(const Vec3& v) { raw('v', v.data(), sizeof(double) * 3); }
    template <std::size_t K>
    void put(const std::array<std::uint64_t, K>& a) {
        for (auto x : a) put(x);
    }

    /// The records so far (without the checksum trailer).
    const std::string& bytes() const { return m_buf; }
    /// The records followed by the trailer: 'Z', payload length (uint64), CRC-32 (uint32).
    std::string sealed() const;
    /// Write sealed() atomically (temp file, fsync, rename): `path` holds the old or the new archive, never a mix.
    void save(const std::filesystem::path& path) const;

private:
    void raw(char tag, const void* p, std::size_t n);
    void vec(char tag, const void* p, std::size_t count, std::size_t elem);
    std::string m_buf;
    bool m_counting = false;
    std::size_t m_count = 0;
};

/// Reads an ArchiveWriter's records back in the same order. Errors (InputError) name the file,
/// the record and what was expected.
class ArchiveReader {
public:
    /// Read `path`; its checksum must match and its kind must be `kind`.
    ArchiveReader(const std::filesystem::path& path, const std::string& kind);
    /// Read an ArchiveWriter::sealed() buffer (a result sent between ranks); `label` names it in
    /// messages where a file name would.
    static ArchiveReader from_bytes(std::string sealed, const std::string& kind, const std::string& label);

    double get_double() { return scalar<double>('d'); }
    std::int64_t get_int() { return scalar<std::int64_t>('i'); }
    std::uint64_t get_uint() { return scalar<std::uint64_t>('u'); }
    bool get_bool() { return get_int() != 0; }
    std::string get_string();
    Vec3 get_vec3();
    template <class T>
    std::vector<T> get_vector();
    template <std::size_t K>
    void get(std::array<std::uint64_t, K>& a) {
        for (auto& x : a) x = get_uint();
    }
    template <class T>
    void get(std::vector<T>& v) { v = get_vector<T>(); }
    void get(double& v) { v = get_double(); }
    void get(std::int64_t& v) { v = get_int(); }
    void get(long long& v) { v = get_int(); }
    void get(bool& v) { v = get_bool(); }

    const std::filesystem::path& path() const { return m_path; }
    /// True when every record was read.
    bool at_end() const { return m_pos == m_buf.size(); }

private:
    ArchiveReader() = default;
    void open(const std::string& kind);
    template <class T>
    T scalar(char tag) {
        T v;
        take(tag, &v, sizeof v);
        return v;
    }
    void take(char tag, void* p, std::size_t n);
    std::size_t take_vector(char tag, std::size_t elem);
    [[noreturn]] void fail(const std::string& what) const;
    void verify_seal();

    std::filesystem::path m_path;
    std::string m_buf;
    std::size_t m_pos = 0;
};

namespace archive_detail {
template <class T>
constexpr char vector_tag() {
    if constexpr (std::is_same_v<T, double>) return 'D';
    if constexpr (std::is_same_v<T, int>) return 'I';
    if constexpr (std::is_same_v<T, std::int64_t>) return 'L';
    if constexpr (std::is_same_v<T, std::uint32_t>) return 'W';
    if constexpr (std::is_same_v<T, std::uint16_t>) return 'H';
    if constexpr (std::is_same_v<T, Vec3>) return 'V';
    if constexpr (std::is_same_v<T, Eigen::Vector3i>) return 'J';
    return '?';
}
}  // namespace archive_detail

template <class T>
std::vector<T> ArchiveReader::get_vector() {
    constexpr char tag = archive_detail::vector_tag<T>();
    static_assert(tag != '?', "ArchiveReader: unsupported vector element type");
    const std::size_t count = take_vector(tag, sizeof(T));
    std::vector<T> v(count);
    if (count) std::memcpy(static_cast<void*>(v.data()), m_buf.data() + m_pos, count * sizeof(T));
    m_pos += count * sizeof(T);
    return v;
}

/// write(a) into a fresh archive of `kind`, sealed: bytes for read_sealed (results between ranks).
template <class Write>
std::string sealed_bytes(const std::string& kind, Write&& write) {
    ArchiveWriter a(kind);
    write(a);
    return a.sealed();
}
/// read(a) over sealed_bytes' output; every record must be read.
template <class Read>
void read_sealed(const std::string& bytes, const std::string& kind, Read&& read) {
    ArchiveReader a = ArchiveReader::from_bytes(bytes, kind, kind + " from another rank");
    read(a);
    if (!a.at_end()) throw InputError(kind + " from another rank: unexpected data at the end");
}

/// CRC-32 (zlib's polynomial, as in gzip and PNG) of `n` bytes.
std::uint32_t archive_crc32(const void* data, std::size_t n);

/// Every array of `p` (positions, velocities, forces, radii, masses, species, ids, images, spins,
/// torques, external forces), bitwise.
void save_particles(ArchiveWriter& a, const Particles& p);
/// Restore what save_particles wrote (into any Particles: its arrays are replaced).
void load_particles(ArchiveReader& a, Particles& p);

}  // namespace edwards
