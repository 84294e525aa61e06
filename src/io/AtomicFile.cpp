// Atomic file replacement through a temporary sibling, fsync and rename (POSIX).
#include "edwards/io/AtomicFile.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include <fmt/format.h>

namespace edwards {

namespace {

[[noreturn]] void throw_errno(int error, const std::string& what) {
    throw std::system_error(error, std::generic_category(), what);
}

/// Open `path` with `flags`, retrying on EINTR; -1 and errno on failure.
int open_retry(const std::filesystem::path& path, int flags, mode_t mode = 0) {
    int fd;
    do {
        fd = ::open(path.c_str(), flags, mode);
    } while (fd < 0 && errno == EINTR);
    return fd;
}

/// fsync the directory holding `path` so the rename itself survives a power
/// cut. Best effort: some file systems refuse fsync on a directory.
void sync_parent_directory(const std::filesystem::path& path) noexcept {
    std::filesystem::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    const int fd = open_retry(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

}  // namespace

TempPath::TempPath(std::filesystem::path final_path)
    : m_final(std::move(final_path)),
      m_temp(m_final.string() + fmt::format(".tmp.{}", ::getpid())) {
    if (m_final.empty() || !m_final.has_filename())
        throw std::invalid_argument(
            fmt::format("TempPath: final path must name a file, got '{}'", m_final.string()));
}

TempPath::~TempPath() { discard(); }

TempPath::TempPath(TempPath&& other) noexcept
    : m_final(std::move(other.m_final)),
      m_temp(std::move(other.m_temp)),
      m_committed(std::exchange(other.m_committed, true)) {}

TempPath& TempPath::operator=(TempPath&& other) noexcept {
    if (this != &other) {
        discard();
        m_final = std::move(other.m_final);
        m_temp = std::move(other.m_temp);
        m_committed = std::exchange(other.m_committed, true);
    }
    return *this;
}

void TempPath::discard() noexcept {
    if (m_committed) return;
    std::error_code ignored;
    std::filesystem::remove(m_temp, ignored);
}

void TempPath::commit() {
    if (m_committed)
        throw std::logic_error(
            fmt::format("TempPath: '{}' is already committed", m_final.string()));
    const int fd = open_retry(m_temp, O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw_errno(errno, fmt::format("TempPath: cannot open '{}'", m_temp.string()));
    if (::fsync(fd) != 0) {
        const int error = errno;
        ::close(fd);
        throw_errno(error, fmt::format("TempPath: fsync of '{}' failed", m_temp.string()));
    }
    ::close(fd);
    if (std::rename(m_temp.c_str(), m_final.c_str()) != 0)
        throw_errno(errno, fmt::format("TempPath: cannot rename '{}' to '{}'", m_temp.string(),
                                       m_final.string()));
    m_committed = true;
    sync_parent_directory(m_final);
}

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
    write_file_atomic(path, {content});
}

void write_file_atomic(const std::filesystem::path& path, std::initializer_list<std::string_view> parts) {
    TempPath temp(path);
    const int fd = open_retry(temp.temp(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        throw_errno(errno,
                    fmt::format("write_file_atomic: cannot create '{}'", temp.temp().string()));
    for (std::string_view content : parts) {
        const char* data = content.data();
        std::size_t left = content.size();
        while (left > 0) {
            const ssize_t n = ::write(fd, data, left);
            if (n < 0) {
                if (errno == EINTR) continue;
                const int error = errno;
                ::close(fd);
                throw_errno(error, fmt::format("write_file_atomic: write to '{}' failed",
                                               temp.temp().string()));
            }
            data += n;
            left -= static_cast<std::size_t>(n);
        }
    }
    // close() can report a deferred write error (NFS, quota): check it.
    if (::close(fd) != 0)
        throw_errno(errno,
                    fmt::format("write_file_atomic: close of '{}' failed", temp.temp().string()));
    temp.commit();  // fsync, rename, fsync the directory
}

void keep_previous_file(const std::filesystem::path& path, const std::filesystem::path& previous) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return;
    TempPath temp(previous);
    std::filesystem::remove(temp.temp(), ec);  // a leftover of this process's failed attempt
    if (::link(path.c_str(), temp.temp().c_str()) != 0) {
        const int error = errno;
        if (error != EPERM && error != EXDEV && error != EMLINK && error != ENOTSUP && error != EOPNOTSUPP)
            throw_errno(error, fmt::format("keep_previous_file: cannot link '{}' to '{}'", path.string(),
                                           temp.temp().string()));
        std::filesystem::copy_file(path, temp.temp(), std::filesystem::copy_options::overwrite_existing, ec);
        if (ec)
            throw std::system_error(ec, fmt::format("keep_previous_file: cannot copy '{}' to '{}'",
                                                    path.string(), temp.temp().string()));
    }
    temp.commit();  // fsync, rename over `previous`, fsync the directory
}

int remove_stale_temporaries(const std::filesystem::path& dir) {
    int removed = 0;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) return 0;
    for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
         !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const std::size_t at = name.rfind(".tmp.");
        if (at == std::string::npos || at + 5 >= name.size() || !it->is_regular_file(ec)) continue;
        const std::string digits = name.substr(at + 5);
        if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
        const pid_t pid = static_cast<pid_t>(std::stol(digits));
        if (pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM)) continue;  // that process still runs
        std::error_code gone;
        if (std::filesystem::remove(it->path(), gone)) ++removed;
    }
    return removed;
}

}  // namespace edwards
