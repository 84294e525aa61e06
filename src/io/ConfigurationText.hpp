// Internal to the configuration readers and writers (ExtendedXyz.cpp, LammpsData.cpp, ConfigurationIO.cpp):
// tokens and numbers, a line reader with located errors, a buffered writer, the checks both formats share.
#pragma once
#include <charconv>
#include <climits>
#include <cmath>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards::config_io {

// ------------------------------------------------------------------ text

bool is_space(char c);

std::string_view trim(std::string_view s);

/// Whitespace-separated tokens of s (views into s).
void split(std::string_view s, std::vector<std::string_view>& out);

/// s with ASCII letters in lower case.
std::string lower(std::string_view s);

/// The tokens joined by single blanks.
std::string join(const std::vector<std::string_view>& tokens);

enum class Parse { ok, bad, out_of_range };

/// std::from_chars accepts neither a leading '+' nor surrounding blanks; we accept the '+'.
std::string_view drop_plus(std::string_view s);

template <class T>
Parse parse_number(std::string_view s, T& value) {
    s = drop_plus(s);
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, value);
    if (ptr != end || s.empty()) return Parse::bad;
    if (ec == std::errc::result_out_of_range) return Parse::out_of_range;
    return ec == std::errc() ? Parse::ok : Parse::bad;
}

bool is_integer(std::string_view s);

/// "(x y z)", for error messages.
std::string format_vec(const Vec3& v);

// ------------------------------------------------------------------ file reading

/// Reads a file line by line and formats errors as "config '<file>' line <n>: <what>".
class LineReader {
public:
    explicit LineReader(const std::filesystem::path& path) : m_name(path.string()) {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec)) fail_file("is a directory, expected a file");
        m_in.open(path);
        if (!m_in) fail_file("cannot open for reading");
    }

    /// Read the next line (a trailing '\r' removed); false at end of file.
    bool next() {
        if (!std::getline(m_in, m_line)) {
            if (m_in.bad()) fail_file(fmt::format("read error after line {}", m_number));
            return false;
        }
        if (!m_line.empty() && m_line.back() == '\r') m_line.pop_back();
        ++m_number;
        return true;
    }

    const std::string& line() const { return m_line; }
    std::size_t number() const { return m_number; }

    [[noreturn]] void fail(std::string_view what) const { fail_at(m_number, what); }
    [[noreturn]] void fail_at(std::size_t line, std::string_view what) const {
        throw InputError(fmt::format("config '{}' line {}: {}", m_name, line, what));
    }
    [[noreturn]] void fail_file(std::string_view what) const {
        throw InputError(fmt::format("config '{}': {}", m_name, what));
    }

    /// A finite double in token `s`; `what` names the field in the error.
    double real(std::string_view s, std::string_view what) const {
        double v = 0;
        switch (parse_number(s, v)) {
            case Parse::bad:
                fail(fmt::format("expected a number for {}, got '{}'", what, s));
            case Parse::out_of_range:
                fail(fmt::format("{} is out of the range of a double, got '{}'", what, s));
            case Parse::ok:
                break;
        }
        if (!std::isfinite(v)) fail(fmt::format("{} must be finite, got '{}'", what, s));
        return v;
    }

    /// A finite double > 0.
    double positive(std::string_view s, std::string_view what) const {
        const double v = real(s, what);
        if (!(v > 0)) fail(fmt::format("{} must be > 0, got '{}'", what, s));
        return v;
    }

    long long integer(std::string_view s, std::string_view what) const {
        long long v = 0;
        if (parse_number(s, v) != Parse::ok) fail(fmt::format("expected an integer for {}, got '{}'", what, s));
        return v;
    }

    int small_integer(std::string_view s, std::string_view what) const {
        const long long v = integer(s, what);
        if (v < INT_MIN || v > INT_MAX) fail(fmt::format("{} does not fit in an int, got '{}'", what, s));
        return static_cast<int>(v);
    }

private:
    std::string m_name;
    std::ifstream m_in;
    std::string m_line;
    std::size_t m_number = 0;
};

// ------------------------------------------------------------------ validation

/// Why `box` is not a usable restricted-triclinic box, or an empty string.
std::string box_problem(const Mat3& box);

/// Throws InputError if `config` cannot be written as a valid file.
void check_writable(const std::string& name, const Configuration& config, bool lammps, double default_density);

// ------------------------------------------------------------------ file writing

/// Buffered text output. A file that cannot be opened is an InputError naming it; a failed
/// write (a full disk) is a std::system_error naming the file and the system's reason.
class FileWriter {
public:
    explicit FileWriter(const std::filesystem::path& path) : m_name(path.string()) {
        m_out.open(path, std::ios::out | std::ios::trunc);
        if (!m_out) throw InputError(fmt::format("config '{}': cannot open for writing", m_name));
    }

    template <class... Args>
    void print(fmt::format_string<Args...> format, Args&&... args) {
        fmt::format_to(fmt::appender(m_buffer), format, std::forward<Args>(args)...);
        if (m_buffer.size() > (1u << 20)) flush();
    }

    void close() {
        flush();
        errno = 0;
        m_out.close();
        if (!m_out) write_failed();
    }

private:
    void flush() {
        errno = 0;
        m_out.write(m_buffer.data(), static_cast<std::streamsize>(m_buffer.size()));
        m_buffer.clear();
        if (!m_out) write_failed();
    }
    [[noreturn]] void write_failed() const {
        const int error = errno != 0 ? errno : EIO;
        throw std::system_error(error, std::generic_category(), fmt::format("config '{}': write failed", m_name));
    }

    std::string m_name;
    std::ofstream m_out;
    fmt::memory_buffer m_buffer;
};

// ------------------------------------------------------------------ format recognition

/// Line 1 is a single integer and line 2 has Properties= or Lattice= (any case).
bool looks_like_extxyz(const std::filesystem::path& path);

/// The first non-blank line after the title is a LAMMPS header line ("N atoms", "xlo xhi", ...).
bool looks_like_lammps_data(const std::filesystem::path& path);

}  // namespace edwards::config_io
