// Crash-safe output: write under a temporary sibling name, then rename over the final name.
#pragma once
#include <filesystem>
#include <initializer_list>
#include <string_view>

namespace edwards {

/// Write `content` to `path` so that `path` only ever holds a complete file:
/// the bytes go to `path + ".tmp.<pid>"`, are fsync'ed, and the temporary is
/// renamed over `path` (then the directory is fsync'ed, best effort). An
/// existing `path` is replaced. The parent directory must exist.
/// Throws std::system_error if a step fails; the temporary is removed then.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);
/// The same with the content given as consecutive parts (written in order, not joined in memory first).
void write_file_atomic(const std::filesystem::path& path, std::initializer_list<std::string_view> parts);

/// Keep the file at `path` as `previous` before `path` is replaced: `previous` becomes a hard link
/// to it (a copy where the file system refuses links), through a temporary and a rename, so
/// `previous` is whole or as it was and `path` is never absent. Nothing happens when `path` does
/// not exist. Throws std::system_error naming the files.
///
/// Why a link: it costs no data blocks (a full disk stays a full disk), and since every write goes
/// through a temporary and a rename, `path` gets a new inode on replacement and `previous` keeps
/// the old one.
void keep_previous_file(const std::filesystem::path& path, const std::filesystem::path& previous);

/// A temporary sibling `final_path + ".tmp.<pid>"` that becomes `final_path`
/// on commit(). If the object is destroyed before commit() (an exception, an
/// early return), the temporary is removed and `final_path` is left as it was.
///
/// Why the pid and no counter: a stale temporary left by a killed run is
/// recognisable and cannot collide with a live run. The flip side is that two
/// live TempPaths for the same final path in one process share a name; that
/// is not supported.
class TempPath {
public:
    /// `final_path`: where the file ends up on commit(). Nothing is created yet.
    explicit TempPath(std::filesystem::path final_path);
    ~TempPath();

    TempPath(const TempPath&) = delete;
    TempPath& operator=(const TempPath&) = delete;
    TempPath(TempPath&& other) noexcept;
    TempPath& operator=(TempPath&& other) noexcept;

    /// The name to write to.
    const std::filesystem::path& temp() const { return m_temp; }
    /// The name the file gets on commit().
    const std::filesystem::path& final_path() const { return m_final; }
    bool committed() const { return m_committed; }

    /// fsync the temporary, rename it over final_path(), fsync the directory
    /// (best effort). The writer must have closed the file. Throws
    /// std::system_error (the temporary is still removed on destruction);
    /// std::logic_error if already committed.
    void commit();

private:
    void discard() noexcept;

    std::filesystem::path m_final;
    std::filesystem::path m_temp;
    bool m_committed = false;
};

/// Removes, anywhere below `dir`, the temporaries "<name>.tmp.<pid>" whose process is gone (a run
/// killed by SIGKILL or a power cut leaves them); a live process's temporaries stay. Returns how
/// many were removed.
int remove_stale_temporaries(const std::filesystem::path& dir);

}  // namespace edwards
