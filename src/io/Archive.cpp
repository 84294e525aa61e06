// Binary checkpoint archives (see Archive.hpp).
#include "edwards/io/Archive.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "edwards/core/Error.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace edwards {

namespace {
constexpr char magic[8] = {'E', 'D', 'W', 'C', 'K', 'P', 'T', '2'};
constexpr char magic_v1[8] = {'E', 'D', 'W', 'C', 'K', 'P', 'T', '1'};
/// The trailer after the records: tag 'Z', the payload's length (uint64) and its CRC-32 (uint32).
constexpr std::size_t trailer_size = 1 + sizeof(std::uint64_t) + sizeof(std::uint32_t);
}  // namespace

std::uint32_t archive_crc32(const void* data, std::size_t n) {
    // zlib's crc32 takes a uInt length: feed it in chunks so any size is covered.
    uLong crc = ::crc32(0L, Z_NULL, 0);
    const auto* p = static_cast<const Bytef*>(data);
    while (n > 0) {
        const uInt chunk = n > (1u << 30) ? (1u << 30) : static_cast<uInt>(n);
        crc = ::crc32(crc, p, chunk);
        p += chunk;
        n -= chunk;
    }
    return static_cast<std::uint32_t>(crc);
}

ArchiveWriter::ArchiveWriter(std::string kind) {
    m_buf.append(magic, sizeof magic);
    put(kind);
}

ArchiveWriter ArchiveWriter::sizing(std::string kind) {
    ArchiveWriter a(std::move(kind));
    a.m_counting = true;
    a.m_count = a.m_buf.size();
    a.m_buf.clear();
    a.m_buf.shrink_to_fit();
    return a;
}

void ArchiveWriter::put(const std::string& s) { vec('S', s.data(), s.size(), 1); }

void ArchiveWriter::raw(char tag, const void* p, std::size_t n) {
    if (m_counting) {
        m_count += 1 + n;
        return;
    }
    m_buf.push_back(tag);
    m_buf.append(static_cast<const char*>(p), n);
}

void ArchiveWriter::vec(char tag, const void* p, std::size_t count, std::size_t elem) {
    if (m_counting) {
        m_count += 1 + sizeof(std::uint64_t) + count * elem;
        return;
    }
    m_buf.push_back(tag);
    const std::uint64_t c = count;
    m_buf.append(reinterpret_cast<const char*>(&c), sizeof c);
    if (count) m_buf.append(static_cast<const char*>(p), count * elem);
}

namespace {
/// The trailer of `payload`: 'Z', its length, its CRC-32.
std::string trailer(const std::string& payload) {
    std::string t;
    const std::uint64_t len = payload.size();
    const std::uint32_t crc = archive_crc32(payload.data(), payload.size());
    t.push_back('Z');
    t.append(reinterpret_cast<const char*>(&len), sizeof len);
    t.append(reinterpret_cast<const char*>(&crc), sizeof crc);
    return t;
}
}  // namespace

std::string ArchiveWriter::sealed() const {
    if (m_counting) throw std::logic_error("ArchiveWriter::sealed: a sizing writer holds no bytes");
    return m_buf + trailer(m_buf);
}

void ArchiveWriter::save(const std::filesystem::path& path) const {
    if (m_counting) throw std::logic_error("ArchiveWriter::save: a sizing writer holds no bytes");
    write_file_atomic(path, {m_buf, trailer(m_buf)});  // no joined copy of a large archive
}

ArchiveReader::ArchiveReader(const std::filesystem::path& path, const std::string& kind) : m_path(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("checkpoint '{}': cannot be opened", path.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    m_buf = ss.str();
    open(kind);
}

ArchiveReader ArchiveReader::from_bytes(std::string sealed, const std::string& kind, const std::string& label) {
    ArchiveReader a;
    a.m_path = label;
    a.m_buf = std::move(sealed);
    a.open(kind);
    return a;
}

void ArchiveReader::open(const std::string& kind) {
    verify_seal();
    m_pos = sizeof magic;
    const std::string k = get_string();
    if (k != kind) fail(fmt::format("holds a '{}' checkpoint, expected '{}'", k, kind));
}

void ArchiveReader::verify_seal() {
    if (m_buf.size() >= sizeof magic_v1 && m_buf.compare(0, sizeof magic_v1, magic_v1, sizeof magic_v1) == 0)
        fail("written by an older build (format 1, no checksum); start the run afresh with --overwrite");
    if (m_buf.size() < sizeof magic || m_buf.compare(0, sizeof magic, magic, sizeof magic) != 0)
        fail("not an edwards checkpoint (bad magic)");
    if (m_buf.size() < sizeof magic + trailer_size)
        fail(fmt::format("truncated ({} bytes, no checksum trailer)", m_buf.size()));
    const std::size_t at = m_buf.size() - trailer_size;
    std::uint64_t len = 0;
    std::uint32_t stored = 0;
    std::memcpy(&len, m_buf.data() + at + 1, sizeof len);
    std::memcpy(&stored, m_buf.data() + at + 1 + sizeof len, sizeof stored);
    if (m_buf[at] != 'Z' || len != at)
        fail(fmt::format("truncated or extended ({} bytes; its checksum trailer is missing or names another "
                         "length)", m_buf.size()));
    const std::uint32_t computed = archive_crc32(m_buf.data(), at);
    if (computed != stored)
        fail(fmt::format("damaged: CRC-32 {:08x} of its {} bytes, {:08x} stored", computed, at, stored));
    m_buf.resize(at);
}

std::string ArchiveReader::get_string() {
    const std::size_t n = take_vector('S', 1);
    std::string s = m_buf.substr(m_pos, n);
    m_pos += n;
    return s;
}

Vec3 ArchiveReader::get_vec3() {
    Vec3 v;
    take('v', v.data(), sizeof(double) * 3);
    return v;
}

void ArchiveReader::take(char tag, void* p, std::size_t n) {
    if (m_pos + 1 + n > m_buf.size()) fail(fmt::format("truncated at byte {}", m_pos));
    if (m_buf[m_pos] != tag)
        fail(fmt::format("record at byte {} has kind '{}', expected '{}'", m_pos, m_buf[m_pos], tag));
    std::memcpy(p, m_buf.data() + m_pos + 1, n);
    m_pos += 1 + n;
}

std::size_t ArchiveReader::take_vector(char tag, std::size_t elem) {
    std::uint64_t count = 0;
    take(tag, &count, sizeof count);
    if (count > (m_buf.size() - m_pos) / elem) fail(fmt::format("truncated vector at byte {}", m_pos));
    return static_cast<std::size_t>(count);
}

void ArchiveReader::fail(const std::string& what) const {
    throw InputError(fmt::format("checkpoint '{}': {}", m_path.string(), what));
}

namespace {
/// Every per-particle array of `p`, in the archive's order (one list for writing and reading).
template <class P, class F>
void for_each_array(P& p, F&& f) {
    f(p.x);
    f(p.v);
    f(p.f);
    f(p.radius);
    f(p.mass);
    f(p.species);
    f(p.id);
    f(p.image);
    f(p.omega);
    f(p.torque);
    f(p.f_ext);
}
}  // namespace

void save_particles(ArchiveWriter& a, const Particles& p) {
    a.put(static_cast<std::int64_t>(p.size()));
    for_each_array(p, [&](const auto& v) { a.put(v); });
}

void load_particles(ArchiveReader& a, Particles& p) {
    const std::int64_t n = a.get_int();
    for_each_array(p, [&](auto& v) { a.get(v); });
    const auto N = static_cast<std::size_t>(n);
    const bool ok = p.x.size() == N && p.v.size() == N && p.f.size() == N && p.radius.size() == N &&
                    p.mass.size() == N && p.species.size() == N && p.id.size() == N && p.image.size() == N &&
                    (p.omega.empty() || p.omega.size() == N) && (p.torque.size() == p.omega.size()) &&
                    (p.f_ext.empty() || p.f_ext.size() == N);
    if (!ok)
        throw InputError(fmt::format("checkpoint '{}': particle arrays of inconsistent sizes (N = {})",
                                     a.path().string(), n));
    for (std::size_t i = 0; i < N; ++i)
        if (!(p.x[i].allFinite() && p.v[i].allFinite() && p.f[i].allFinite() && std::isfinite(p.radius[i]) &&
              p.radius[i] > 0 && std::isfinite(p.mass[i]) && p.mass[i] > 0))
            throw InputError(fmt::format("checkpoint '{}': particle {}: a non-finite or non-positive value",
                                         a.path().string(), i));
}

}  // namespace edwards
