// Binary checkpoint archives (see Archive.hpp).
#include "edwards/io/Archive.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "edwards/core/Error.hpp"
#include "edwards/io/AtomicFile.hpp"

namespace edwards {

namespace {
constexpr char magic[8] = {'E', 'D', 'W', 'C', 'K', 'P', 'T', '1'};
}

ArchiveWriter::ArchiveWriter(std::string kind) {
    m_buf.append(magic, sizeof magic);
    put(kind);
}

void ArchiveWriter::put(const std::string& s) { vec('S', s.data(), s.size(), 1); }

void ArchiveWriter::raw(char tag, const void* p, std::size_t n) {
    m_buf.push_back(tag);
    m_buf.append(static_cast<const char*>(p), n);
}

void ArchiveWriter::vec(char tag, const void* p, std::size_t count, std::size_t elem) {
    m_buf.push_back(tag);
    const std::uint64_t c = count;
    m_buf.append(reinterpret_cast<const char*>(&c), sizeof c);
    if (count) m_buf.append(static_cast<const char*>(p), count * elem);
}

void ArchiveWriter::save(const std::filesystem::path& path) const { write_file_atomic(path, m_buf); }

ArchiveReader::ArchiveReader(const std::filesystem::path& path, const std::string& kind) : m_path(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("checkpoint '{}': cannot be opened", path.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    m_buf = ss.str();
    if (m_buf.size() < sizeof magic || m_buf.compare(0, sizeof magic, magic, sizeof magic) != 0)
        fail("not an edwards checkpoint (bad magic)");
    m_pos = sizeof magic;
    const std::string k = get_string();
    if (k != kind) fail(fmt::format("holds a '{}' checkpoint, expected '{}'", k, kind));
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

void save_particles(ArchiveWriter& a, const Particles& p) {
    a.put(static_cast<std::int64_t>(p.size()));
    a.put(p.x);
    a.put(p.v);
    a.put(p.f);
    a.put(p.radius);
    a.put(p.mass);
    a.put(p.species);
    a.put(p.id);
    a.put(p.image);
    a.put(p.omega);
    a.put(p.torque);
    a.put(p.f_ext);
}

void load_particles(ArchiveReader& a, Particles& p) {
    const std::int64_t n = a.get_int();
    a.get(p.x);
    a.get(p.v);
    a.get(p.f);
    a.get(p.radius);
    a.get(p.mass);
    a.get(p.species);
    a.get(p.id);
    a.get(p.image);
    a.get(p.omega);
    a.get(p.torque);
    a.get(p.f_ext);
    const auto N = static_cast<std::size_t>(n);
    const bool ok = p.x.size() == N && p.v.size() == N && p.f.size() == N && p.radius.size() == N &&
                    p.mass.size() == N && p.species.size() == N && p.id.size() == N && p.image.size() == N &&
                    (p.omega.empty() || p.omega.size() == N) && (p.torque.size() == p.omega.size()) &&
                    (p.f_ext.empty() || p.f_ext.size() == N);
    if (!ok)
        throw InputError(fmt::format("checkpoint '{}': particle arrays of inconsistent sizes (N = {})",
                                     a.path().string(), n));
}

}  // namespace edwards
