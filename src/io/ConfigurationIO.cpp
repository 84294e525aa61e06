// Configuration readers and writers: extended XYZ, LAMMPS data (atom_style sphere), format detection.
#include "edwards/io/Configuration.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

// ------------------------------------------------------------------ text

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

/// Whitespace-separated tokens of s (views into s).
void split(std::string_view s, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && is_space(s[i])) ++i;
        const std::size_t start = i;
        while (i < s.size() && !is_space(s[i])) ++i;
        if (i > start) out.push_back(s.substr(start, i - start));
    }
}

std::string lower(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return out;
}

std::string join(const std::vector<std::string_view>& tokens) {
    std::string out;
    for (std::size_t k = 0; k < tokens.size(); ++k) {
        if (k > 0) out += ' ';
        out += tokens[k];
    }
    return out;
}

enum class Parse { ok, bad, out_of_range };

/// std::from_chars accepts neither a leading '+' nor surrounding blanks; we accept the '+'.
std::string_view drop_plus(std::string_view s) {
    if (s.size() >= 2 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    return s;
}

template <class T>
Parse parse_number(std::string_view s, T& value) {
    s = drop_plus(s);
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, value);
    if (ptr != end || s.empty()) return Parse::bad;
    if (ec == std::errc::result_out_of_range) return Parse::out_of_range;
    return ec == std::errc() ? Parse::ok : Parse::bad;
}

bool is_integer(std::string_view s) {
    long long v = 0;
    return parse_number(s, v) == Parse::ok;
}

std::string format_vec(const Vec3& v) { return fmt::format("({} {} {})", v.x(), v.y(), v.z()); }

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
std::string box_problem(const Mat3& box) {
    const Vec3 a = box.col(0), b = box.col(1), c = box.col(2);
    if (!box.allFinite())
        return fmt::format("box vectors must be finite, got a = {}, b = {}, c = {}", format_vec(a), format_vec(b),
                           format_vec(c));
    if (a.y() != 0.0 || a.z() != 0.0 || b.z() != 0.0)
        return fmt::format(
            "box is not upper triangular with a along x: need a = (ax 0 0) and b = (bx by 0) "
            "(the LAMMPS restricted triclinic form), got a = {}, b = {}; rotate the configuration first",
            format_vec(a), format_vec(b));
    if (a.x() > 0 && b.y() > 0 && c.z() > 0) return {};
    const double det = a.x() * b.y() * c.z();
    const int negatives = (a.x() < 0) + (b.y() < 0) + (c.z() < 0);
    if (det == 0.0 || negatives % 2 == 1)
        return fmt::format("degenerate box: det = ax by cz = {} <= 0 (a = {}, b = {}, c = {})", det, format_vec(a),
                           format_vec(b), format_vec(c));
    return fmt::format("box diagonal ax, by, cz must be > 0 (the LAMMPS form), got {} {} {}", a.x(), b.y(), c.z());
}

/// Throws InputError if `config` cannot be written as a valid file.
void check_writable(const std::string& name, const Configuration& config, bool lammps, double default_density) {
    auto fail = [&](const std::string& what) {
        throw InputError(fmt::format("config '{}': cannot write: {}", name, what));
    };
    const std::size_t n = config.positions.size();
    auto check_size = [&](std::size_t size, const char* field, bool may_be_empty) {
        if (size != n && !(may_be_empty && size == 0))
            fail(fmt::format("{} has {} entries, positions has {}{}", field, size, n,
                             may_be_empty ? " (it may also be empty)" : ""));
    };
    check_size(config.radii.size(), "radii", false);
    check_size(config.types.size(), "types", false);
    check_size(config.densities.size(), "densities", true);
    check_size(config.velocities.size(), "velocities", true);
    if (const std::string problem = box_problem(config.box); !problem.empty()) fail(problem);
    for (std::size_t i = 0; i < n; ++i) {
        if (!config.positions[i].allFinite())
            fail(fmt::format("positions[{}] must be finite, got {}", i, format_vec(config.positions[i])));
        if (!(config.radii[i] > 0) || !std::isfinite(config.radii[i]))
            fail(fmt::format("radii[{}] must be in (0, inf) m, got {}", i, config.radii[i]));
        if (!config.densities.empty() && (!(config.densities[i] > 0) || !std::isfinite(config.densities[i])))
            fail(fmt::format("densities[{}] must be in (0, inf) kg/m^3, got {}", i, config.densities[i]));
        if (!config.velocities.empty() && !config.velocities[i].allFinite())
            fail(fmt::format("velocities[{}] must be finite, got {}", i, format_vec(config.velocities[i])));
        if (lammps && config.types[i] < 1)
            fail(fmt::format("types[{}] must be >= 1 for LAMMPS, got {}", i, config.types[i]));
    }
    if (lammps && config.densities.empty() && (!(default_density > 0) || !std::isfinite(default_density)))
        fail(fmt::format("default_density must be in (0, inf) kg/m^3, got {}", default_density));
}

// ------------------------------------------------------------------ file writing

/// Buffered text output; every failure is an InputError naming the file.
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
        m_out.close();
        if (!m_out) throw InputError(fmt::format("config '{}': write failed", m_name));
    }

private:
    void flush() {
        m_out.write(m_buffer.data(), static_cast<std::streamsize>(m_buffer.size()));
        m_buffer.clear();
        if (!m_out) throw InputError(fmt::format("config '{}': write failed", m_name));
    }

    std::string m_name;
    std::ofstream m_out;
    fmt::memory_buffer m_buffer;
};

// ------------------------------------------------------------------ extended XYZ

struct KeyValue {
    std::string key;  ///< lower case
    std::string value;
    bool has_value = false;
};

/// The key=value pairs of an extended-XYZ comment line (values may be "quoted" or {braced}).
std::vector<KeyValue> parse_key_values(const LineReader& in, std::string_view s) {
    std::vector<KeyValue> out;
    std::size_t i = 0;
    auto skip_blanks = [&] {
        while (i < s.size() && is_space(s[i])) ++i;
    };
    auto token = [&](bool stop_at_equals) {
        std::string t;
        if (s[i] == '"' || s[i] == '\'') {
            const char quote = s[i++];
            while (i < s.size() && s[i] != quote) {
                if (s[i] == '\\' && i + 1 < s.size()) ++i;
                t += s[i++];
            }
            if (i >= s.size()) in.fail(fmt::format("unterminated {} quote in the key=value line", quote));
            ++i;
        } else if (s[i] == '{') {
            const std::size_t close = s.find('}', i);
            if (close == std::string_view::npos) in.fail("unterminated '{' in the key=value line");
            t = s.substr(i + 1, close - i - 1);
            i = close + 1;
        } else {
            while (i < s.size() && !is_space(s[i]) && !(stop_at_equals && s[i] == '=')) t += s[i++];
        }
        return t;
    };
    for (skip_blanks(); i < s.size(); skip_blanks()) {
        if (s[i] == '=') in.fail("expected key=value, got '=' without a key");
        KeyValue kv;
        kv.key = lower(token(true));
        skip_blanks();
        if (i < s.size() && s[i] == '=') {
            ++i;
            skip_blanks();
            if (i >= s.size()) in.fail(fmt::format("key '{}' has no value after '='", kv.key));
            kv.value = token(false);
            kv.has_value = true;
        }
        for (const KeyValue& other : out)
            if (other.key == kv.key) in.fail(fmt::format("key '{}' appears twice", kv.key));
        out.push_back(std::move(kv));
    }
    return out;
}

/// One entry of Properties=name:type:ncols, with its first column in an atom line.
struct Property {
    std::string name;
    char type = 'R';
    int ncols = 1;
    std::size_t first = 0;
};

enum class Role { pos, radius, velo, density, type, species, other };

Role role_of(const std::string& name) {
    const std::string n = lower(name);
    if (n == "pos") return Role::pos;
    if (n == "radius") return Role::radius;
    if (n == "velo" || n == "vel" || n == "velocities") return Role::velo;
    if (n == "density") return Role::density;
    if (n == "type") return Role::type;
    if (n == "species") return Role::species;
    return Role::other;
}

struct PropertyLayout {
    std::vector<Property> properties;
    std::array<std::optional<std::size_t>, 7> first;  ///< first column of each Role
    std::size_t ncols = 0;
    std::string names;  ///< "species pos radius", for error messages
};

PropertyLayout parse_properties(const LineReader& in, const std::string& spec) {
    PropertyLayout layout;
    std::vector<std::string> fields;
    for (std::size_t start = 0;;) {
        const std::size_t colon = spec.find(':', start);
        fields.push_back(spec.substr(start, colon == std::string::npos ? std::string::npos : colon - start));
        if (colon == std::string::npos) break;
        start = colon + 1;
    }
    if (fields.size() % 3 != 0)
        in.fail(fmt::format("expected Properties=name:type:ncols:..., a multiple of 3 fields, got {} in '{}'",
                            fields.size(), spec));
    struct Requirement {
        Role role;
        char type;
        int ncols;
    };
    const std::array<Requirement, 6> requirements{{{Role::pos, 'R', 3},
                                                   {Role::radius, 'R', 1},
                                                   {Role::velo, 'R', 3},
                                                   {Role::density, 'R', 1},
                                                   {Role::type, 'I', 1},
                                                   {Role::species, 'S', 1}}};
    for (std::size_t k = 0; k < fields.size(); k += 3) {
        Property p;
        p.name = fields[k];
        if (p.name.empty()) in.fail(fmt::format("empty property name in Properties='{}'", spec));
        const std::string type = fields[k + 1];
        if (type.size() != 1 || std::string_view("SRILsril").find(type[0]) == std::string_view::npos)
            in.fail(fmt::format("property '{}': expected type S, R, I or L, got '{}'", p.name, type));
        p.type = static_cast<char>(type[0] >= 'a' ? type[0] - 'a' + 'A' : type[0]);
        long long ncols = 0;
        if (parse_number(std::string_view(fields[k + 2]), ncols) != Parse::ok || ncols < 1 || ncols > 1000000)
            in.fail(fmt::format("property '{}': expected a column count >= 1, got '{}'", p.name, fields[k + 2]));
        p.ncols = static_cast<int>(ncols);
        p.first = layout.ncols;
        layout.ncols += p.ncols;
        for (const Property& other : layout.properties)
            if (lower(other.name) == lower(p.name))
                in.fail(fmt::format("property '{}' appears twice in Properties", p.name));
        const Role role = role_of(p.name);
        for (const Requirement& r : requirements)
            if (r.role == role && (p.type != r.type || p.ncols != r.ncols))
                in.fail(fmt::format("property '{}' must be {}:{}:{}, got {}:{}:{}", p.name, p.name, r.type, r.ncols,
                                    p.name, p.type, p.ncols));
        if (role != Role::other) layout.first[static_cast<std::size_t>(role)] = p.first;
        if (!layout.names.empty()) layout.names += ' ';
        layout.names += p.name;
        layout.properties.push_back(std::move(p));
    }
    if (!layout.first[static_cast<std::size_t>(Role::pos)] || !layout.first[static_cast<std::size_t>(Role::radius)])
        in.fail(fmt::format("Properties must include pos:R:3 and radius:R:1, got '{}'", spec));
    return layout;
}

std::vector<double> reals(const LineReader& in, const std::string& value, std::size_t count, std::string_view key,
                          std::string_view form) {
    std::vector<std::string_view> tokens;
    split(value, tokens);
    if (tokens.size() != count)
        in.fail(fmt::format("expected {}=\"{}\" ({} numbers), got {} in '{}'", key, form, count, tokens.size(), value));
    std::vector<double> out;
    for (std::string_view t : tokens) out.push_back(in.real(t, key));
    return out;
}

bool logical(std::string_view s, bool& value) {
    for (std::string_view t : {"T", "t", "True", "true", "TRUE"})
        if (s == t) return value = true, true;
    for (std::string_view t : {"F", "f", "False", "false", "FALSE"})
        if (s == t) return value = false, true;
    return false;
}

/// Reads the key=value line (line 2): box, origin and column layout.
struct ExtXyzHeader {
    Mat3 box = Mat3::Zero();
    Vec3 origin = Vec3::Zero();
    PropertyLayout layout;
};

ExtXyzHeader parse_extxyz_header(const LineReader& in) {
    ExtXyzHeader header;
    const KeyValue* lattice = nullptr;
    const KeyValue* properties = nullptr;
    const std::vector<KeyValue> pairs = parse_key_values(in, in.line());
    for (const KeyValue& kv : pairs) {
        if (kv.key == "lattice") lattice = &kv;
        if (kv.key == "properties") properties = &kv;
        if (kv.key == "origin") {
            const std::vector<double> o = reals(in, kv.value, 3, "Origin", "x y z");
            header.origin = Vec3(o[0], o[1], o[2]);
        }
        if (kv.key == "pbc") {
            std::vector<std::string_view> tokens;
            split(kv.value, tokens);
            bool all = tokens.size() == 3;
            for (std::string_view t : tokens) {
                bool periodic = false;
                if (!logical(t, periodic)) all = false;
                all = all && periodic;
            }
            if (!all)
                in.fail(fmt::format("expected pbc=\"T T T\" (edwards boxes are periodic in x, y and z), got pbc=\"{}\"",
                                    kv.value));
        }
    }
    if (!lattice || !lattice->has_value)
        in.fail("expected Lattice=\"ax ay az bx by bz cx cy cz\" (the three box vectors) on the key=value line");
    if (!properties || !properties->has_value)
        in.fail(
            "expected Properties=species:S:1:pos:R:3:radius:R:1... on the key=value line "
            "(pos and radius are required)");
    const std::vector<double> l = reals(in, lattice->value, 9, "Lattice", "ax ay az bx by bz cx cy cz");
    for (int k = 0; k < 3; ++k) header.box.col(k) = Vec3(l[3 * k], l[3 * k + 1], l[3 * k + 2]);
    if (const std::string problem = box_problem(header.box); !problem.empty()) in.fail(problem);
    header.layout = parse_properties(in, properties->value);
    return header;
}

// ------------------------------------------------------------------ LAMMPS data

/// Text before '#', trimmed; `comment` receives the trimmed text after it.
std::string_view strip_comment(std::string_view s, std::string_view* comment = nullptr) {
    const std::size_t hash = s.find('#');
    if (comment) *comment = hash == std::string_view::npos ? std::string_view() : trim(s.substr(hash + 1));
    return trim(s.substr(0, hash));
}

/// Header lines start with a number; section keywords ("Atoms", "Velocities", ...) do not.
bool starts_numeric(std::string_view s) {
    const char c = s.empty() ? ' ' : s.front();
    return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.';
}

enum class Header { atoms, atom_types, x, y, z, tilt, ignored, general_triclinic, unknown };

Header header_kind(const std::vector<std::string_view>& t) {
    const std::size_t n = t.size();
    auto tail = [&](std::initializer_list<std::string_view> words) {
        if (n <= words.size()) return false;
        std::size_t k = n - words.size();
        for (std::string_view w : words)
            if (t[k++] != w) return false;
        return true;
    };
    if (n == 2 && tail({"atoms"})) return Header::atoms;
    if (n == 3 && tail({"atom", "types"})) return Header::atom_types;
    if (n == 4 && tail({"xlo", "xhi"})) return Header::x;
    if (n == 4 && tail({"ylo", "yhi"})) return Header::y;
    if (n == 4 && tail({"zlo", "zhi"})) return Header::z;
    if (n == 6 && tail({"xy", "xz", "yz"})) return Header::tilt;
    if ((n == 4 && (tail({"avec"}) || tail({"bvec"}) || tail({"cvec"}))) || (n == 5 && tail({"abc", "origin"})))
        return Header::general_triclinic;
    if (n == 2)
        for (std::string_view w :
             {"bonds", "angles", "dihedrals", "impropers", "ellipsoids", "lines", "triangles", "bodies"})
            if (t[1] == w) return Header::ignored;
    if (n == 3 && t[2] == "types")
        for (std::string_view w : {"bond", "angle", "dihedral", "improper"})
            if (t[1] == w) return Header::ignored;
    if (n == 5 && t[1] == "extra" && t[3] == "per" && t[4] == "atom") return Header::ignored;
    return Header::unknown;
}

struct AtomLine {
    long long id = 0;
    int type = 0;
    double radius = 0;
    double density = 0;
    Vec3 x = Vec3::Zero();
    std::size_t line = 0;
};

struct VelocityLine {
    long long id = 0;
    Vec3 v = Vec3::Zero();
    std::size_t line = 0;
};

template <class T>
void sort_by_id(const LineReader& in, std::vector<T>& lines, std::string_view section) {
    std::stable_sort(lines.begin(), lines.end(), [](const T& p, const T& q) { return p.id < q.id; });
    for (std::size_t k = 1; k < lines.size(); ++k)
        if (lines[k].id == lines[k - 1].id)
            in.fail_at(lines[k].line, fmt::format("atom-ID {} appears twice in {} (lines {} and {})", lines[k].id,
                                                  section, lines[k - 1].line, lines[k].line));
}

enum class Format { extxyz, lammps };

/// Recognise a file by content; nullopt if it looks like neither format.
std::optional<Format> sniff(const std::filesystem::path& path) {
    std::vector<std::string_view> tokens;
    {
        LineReader in(path);
        if (!in.next()) return std::nullopt;
        split(in.line(), tokens);
        if (tokens.size() == 1 && is_integer(tokens[0]) && in.next()) {
            const std::string second = lower(in.line());
            if (second.find("properties=") != std::string::npos || second.find("lattice=") != std::string::npos)
                return Format::extxyz;
        }
    }
    LineReader in(path);
    in.next();  // the title line of a LAMMPS data file
    while (in.next()) {
        const std::string_view content = strip_comment(in.line());
        if (content.empty()) continue;
        split(content, tokens);
        if (starts_numeric(content) && header_kind(tokens) != Header::unknown) return Format::lammps;
        return std::nullopt;
    }
    return std::nullopt;
}

}  // namespace

// ------------------------------------------------------------------ public API

Configuration read_extxyz(const std::filesystem::path& path) {
    LineReader in(path);
    std::vector<std::string_view> tokens;
    if (!in.next()) in.fail_file("empty file, expected the atom count N on line 1");
    split(in.line(), tokens);
    long long n_signed = -1;
    if (tokens.size() != 1 || parse_number(tokens[0], n_signed) != Parse::ok || n_signed < 0)
        in.fail(fmt::format("expected the atom count N (an integer >= 0), got '{}'", in.line()));
    const auto n = static_cast<std::size_t>(n_signed);
    if (!in.next()) in.fail_at(2, "expected the key=value line (Lattice=..., Properties=...), file ends");
    const ExtXyzHeader header = parse_extxyz_header(in);
    const PropertyLayout& layout = header.layout;
    auto column = [&](Role r) { return layout.first[static_cast<std::size_t>(r)]; };
    const auto pos = column(Role::pos), radius = column(Role::radius), velo = column(Role::velo),
               density = column(Role::density), type = column(Role::type), species = column(Role::species);

    Configuration config;
    config.box = header.box;
    config.positions.reserve(n);
    config.radii.reserve(n);
    config.types.reserve(n);
    if (density) config.densities.reserve(n);
    if (velo) config.velocities.reserve(n);
    std::unordered_map<std::string, int> species_types;
    static constexpr std::array<std::string_view, 3> pos_names{"pos x", "pos y", "pos z"};
    static constexpr std::array<std::string_view, 3> velo_names{"velo x", "velo y", "velo z"};
    for (std::size_t i = 0; i < n; ++i) {
        if (!in.next())
            in.fail_at(in.number() + 1, fmt::format("expected atom {} of {} (N on line 1), file ends", i + 1, n));
        split(in.line(), tokens);
        if (tokens.size() != layout.ncols)
            in.fail(fmt::format("expected {} columns ({}), got {}", layout.ncols, layout.names, tokens.size()));
        Vec3 x;
        for (int d = 0; d < 3; ++d) x[d] = in.real(tokens[*pos + d], pos_names[d]);
        config.positions.push_back(x - header.origin);
        config.radii.push_back(in.positive(tokens[*radius], "radius"));
        if (velo) {
            Vec3 v;
            for (int d = 0; d < 3; ++d) v[d] = in.real(tokens[*velo + d], velo_names[d]);
            config.velocities.push_back(v);
        }
        if (density) config.densities.push_back(in.positive(tokens[*density], "density"));
        if (type) {
            config.types.push_back(in.small_integer(tokens[*type], "type"));
        } else if (species) {
            const auto [it, inserted] =
                species_types.try_emplace(std::string(tokens[*species]), static_cast<int>(species_types.size()) + 1);
            config.types.push_back(it->second);
        } else {
            config.types.push_back(1);
        }
    }
    while (in.next())
        if (!trim(in.line()).empty())
            in.fail(
                fmt::format("expected end of file after {} atoms (N on line 1); "
                            "multi-frame files are not supported, extract one frame",
                            n));
    return config;
}

Configuration read_lammps_data(const std::filesystem::path& path) {
    LineReader in(path);
    std::vector<std::string_view> tokens;
    if (!in.next()) in.fail_file("empty file, expected a LAMMPS data file (title line, then header)");

    // Header: numbers followed by keywords, until the first section keyword.
    std::optional<long long> n_atoms, n_types;
    std::size_t atoms_header_line = 0, types_header_line = 0;
    std::array<std::optional<std::array<double, 2>>, 3> bounds;
    std::array<std::size_t, 3> bounds_line{};
    std::array<double, 3> tilt{0.0, 0.0, 0.0};
    std::size_t tilt_line = 0;
    bool in_section = false;
    static constexpr std::array<std::string_view, 3> lo_names{"xlo", "ylo", "zlo"};
    static constexpr std::array<std::string_view, 3> hi_names{"xhi", "yhi", "zhi"};
    while (in.next()) {
        const std::string_view content = strip_comment(in.line());
        if (content.empty()) continue;
        if (!starts_numeric(content)) {
            in_section = true;
            break;
        }
        split(content, tokens);
        const Header kind = header_kind(tokens);
        auto once = [&](bool seen) {
            if (seen) in.fail(fmt::format("header line '{}' appears twice", join(tokens)));
        };
        switch (kind) {
            case Header::atoms:
                once(n_atoms.has_value());
                n_atoms = in.integer(tokens[0], "the number of atoms");
                if (*n_atoms < 0) in.fail(fmt::format("expected 'N atoms' with N >= 0, got {}", *n_atoms));
                atoms_header_line = in.number();
                break;
            case Header::atom_types:
                once(n_types.has_value());
                n_types = in.integer(tokens[0], "the number of atom types");
                if (*n_types < 1 || *n_types > INT_MAX)
                    in.fail(fmt::format("expected 'K atom types' with K >= 1, got {}", *n_types));
                types_header_line = in.number();
                break;
            case Header::x:
            case Header::y:
            case Header::z: {
                const auto d = static_cast<std::size_t>(kind) - static_cast<std::size_t>(Header::x);
                once(bounds[d].has_value());
                const double lo = in.real(tokens[0], lo_names[d]), hi = in.real(tokens[1], hi_names[d]);
                if (!(lo < hi))
                    in.fail(fmt::format("degenerate box: expected {} < {}, got {} = {}, {} = {}", lo_names[d],
                                        hi_names[d], lo_names[d], tokens[0], hi_names[d], tokens[1]));
                bounds[d] = std::array<double, 2>{lo, hi};
                bounds_line[d] = in.number();
                break;
            }
            case Header::tilt:
                once(tilt_line != 0);
                tilt = {in.real(tokens[0], "xy"), in.real(tokens[1], "xz"), in.real(tokens[2], "yz")};
                tilt_line = in.number();
                break;
            case Header::ignored:
                in.integer(tokens[0], join(tokens));
                break;
            case Header::general_triclinic:
                in.fail(
                    "general triclinic boxes (avec bvec cvec, abc origin) are not supported: the box must "
                    "be upper triangular with a along x; write the file with 'xlo xhi', 'ylo yhi', "
                    "'zlo zhi' and 'xy xz yz'");
            case Header::unknown:
                in.fail(
                    fmt::format("unrecognised header line '{}', expected 'N atoms', 'K atom types', "
                                "'xlo xhi', 'ylo yhi', 'zlo zhi' or 'xy xz yz'",
                                content));
        }
    }
    auto require = [&](bool present, std::string_view what) {
        if (present) return;
        if (in_section) in.fail(fmt::format("expected header line '{}' before the first section", what));
        in.fail_file(fmt::format("expected header line '{}', file ends", what));
    };
    require(n_atoms.has_value(), "N atoms");
    require(n_types.has_value(), "K atom types");
    require(bounds[0].has_value(), "xlo xhi");
    require(bounds[1].has_value(), "ylo yhi");
    require(bounds[2].has_value(), "zlo zhi");
    const Vec3 origin((*bounds[0])[0], (*bounds[1])[0], (*bounds[2])[0]);
    Mat3 box;
    box.col(0) = Vec3((*bounds[0])[1] - origin.x(), 0.0, 0.0);
    box.col(1) = Vec3(tilt[0], (*bounds[1])[1] - origin.y(), 0.0);
    box.col(2) = Vec3(tilt[1], tilt[2], (*bounds[2])[1] - origin.z());
    if (const std::string problem = box_problem(box); !problem.empty())
        in.fail_at(tilt_line != 0 ? tilt_line : bounds_line[2], problem);

    // Sections: a keyword line, then data lines (starting with a number) until the next keyword.
    enum class Section { atoms, velocities, other };
    std::vector<AtomLine> atoms;
    std::vector<VelocityLine> velocities;
    std::size_t atoms_line = 0, velocities_line = 0;
    const auto n = static_cast<std::size_t>(*n_atoms);
    atoms.reserve(n);
    static constexpr std::array<std::string_view, 3> x_names{"x", "y", "z"};
    static constexpr std::array<std::string_view, 3> image_names{"ix", "iy", "iz"};
    static constexpr std::array<std::string_view, 6> v_names{"vx", "vy", "vz", "wx", "wy", "wz"};
    while (in_section) {
        std::string_view comment;
        const std::string name(strip_comment(in.line(), &comment));
        Section section = Section::other;
        if (name == "Atoms") {
            if (atoms_line != 0) in.fail(fmt::format("second 'Atoms' section (the first is on line {})", atoms_line));
            split(comment, tokens);
            if (!tokens.empty() && tokens[0] != "sphere")
                in.fail(fmt::format("expected 'Atoms # sphere' (atom_style sphere), got atom style '{}'", tokens[0]));
            atoms_line = in.number();
            section = Section::atoms;
        } else if (name == "Velocities") {
            if (velocities_line != 0)
                in.fail(fmt::format("second 'Velocities' section (the first is on line {})", velocities_line));
            velocities_line = in.number();
            section = Section::velocities;
        }
        in_section = false;
        while (in.next()) {
            const std::string_view content = strip_comment(in.line());
            if (content.empty()) continue;
            if (!starts_numeric(content)) {
                in_section = true;
                break;
            }
            if (section == Section::other) continue;
            split(content, tokens);
            if (section == Section::atoms) {
                if (tokens.size() != 7 && tokens.size() != 10)
                    in.fail(
                        fmt::format("expected 7 columns (atom-ID atom-type diameter density x y z) "
                                    "or 10 (with ix iy iz), got {}",
                                    tokens.size()));
                AtomLine a;
                a.line = in.number();
                a.id = in.integer(tokens[0], "atom-ID");
                if (a.id < 1) in.fail(fmt::format("atom-ID must be >= 1, got {}", a.id));
                a.type = in.small_integer(tokens[1], "atom-type");
                if (a.type < 1 || a.type > *n_types)
                    in.fail(fmt::format("atom-type must be in [1, {}] ('{} atom types' on line {}), got {}", *n_types,
                                        *n_types, types_header_line, a.type));
                a.radius = 0.5 * in.positive(tokens[2], "diameter");
                a.density = in.positive(tokens[3], "density");
                for (int d = 0; d < 3; ++d) a.x[d] = in.real(tokens[4 + d], x_names[d]) - origin[d];
                if (tokens.size() == 10)
                    for (int d = 0; d < 3; ++d) in.integer(tokens[7 + d], image_names[d]);
                atoms.push_back(a);
            } else {
                if (tokens.size() != 7)
                    in.fail(fmt::format("expected 7 columns (atom-ID vx vy vz wx wy wz), got {}", tokens.size()));
                VelocityLine v;
                v.line = in.number();
                v.id = in.integer(tokens[0], "atom-ID");
                for (int d = 0; d < 6; ++d) {
                    const double value = in.real(tokens[1 + d], v_names[d]);
                    if (d < 3) v.v[d] = value;
                }
                velocities.push_back(v);
            }
        }
    }

    if (n > 0 && atoms_line == 0)
        in.fail_file(fmt::format("missing 'Atoms # sphere' section ('{} atoms' on line {})", n, atoms_header_line));
    if (atoms.size() != n)
        in.fail_at(atoms_line, fmt::format("expected {} atom lines ('{} atoms' on line {}), the section has {}", n, n,
                                           atoms_header_line, atoms.size()));
    sort_by_id(in, atoms, "Atoms");
    if (velocities_line != 0) {
        if (velocities.size() != n)
            in.fail_at(velocities_line, fmt::format("expected {} velocity lines ('{} atoms' on line {}), the "
                                                    "section has {}",
                                                    n, n, atoms_header_line, velocities.size()));
        sort_by_id(in, velocities, "Velocities");
        for (std::size_t k = 0; k < n; ++k) {
            if (velocities[k].id < atoms[k].id)
                in.fail_at(velocities[k].line, fmt::format("atom-ID {} is not in the Atoms section", velocities[k].id));
            if (velocities[k].id > atoms[k].id)
                in.fail_at(velocities_line,
                           fmt::format("atom-ID {} (line {}) has no line in Velocities", atoms[k].id, atoms[k].line));
        }
    }

    Configuration config;
    config.box = box;
    config.positions.reserve(n);
    config.radii.reserve(n);
    config.types.reserve(n);
    config.densities.reserve(n);
    for (const AtomLine& a : atoms) {
        config.positions.push_back(a.x);
        config.radii.push_back(a.radius);
        config.types.push_back(a.type);
        config.densities.push_back(a.density);
    }
    for (const VelocityLine& v : velocities) config.velocities.push_back(v.v);
    return config;
}

Configuration read_configuration(const std::filesystem::path& path) {
    const std::string ext = lower(path.extension().string());
    if (ext == ".xyz" || ext == ".extxyz") return read_extxyz(path);
    if (ext == ".data" || ext == ".lmp") return read_lammps_data(path);
    if (const std::optional<Format> format = sniff(path))
        return *format == Format::extxyz ? read_extxyz(path) : read_lammps_data(path);
    throw InputError(
        fmt::format("config '{}': cannot tell the format: expected extension .xyz/.extxyz "
                    "(extended XYZ) or .data/.lmp (LAMMPS data), or content starting like one",
                    path.string()));
}

void write_extxyz(const std::filesystem::path& path, const Configuration& config) {
    check_writable(path.string(), config, false, 0.0);
    const bool has_velocities = !config.velocities.empty(), has_densities = !config.densities.empty();
    const Mat3& b = config.box;
    FileWriter out(path);
    out.print("{}\n", config.positions.size());
    out.print("Lattice=\"{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\" ", b(0, 0), b(1, 0),
              b(2, 0), b(0, 1), b(1, 1), b(2, 1), b(0, 2), b(1, 2), b(2, 2));
    out.print("Properties=species:S:1:pos:R:3:radius:R:1{}:type:I:1{} pbc=\"T T T\"\n",
              has_velocities ? ":velo:R:3" : "", has_densities ? ":density:R:1" : "");
    for (std::size_t i = 0; i < config.positions.size(); ++i) {
        const Vec3& x = config.positions[i];
        out.print("{} {:.17g} {:.17g} {:.17g} {:.17g}", config.types[i], x.x(), x.y(), x.z(), config.radii[i]);
        if (has_velocities) {
            const Vec3& v = config.velocities[i];
            out.print(" {:.17g} {:.17g} {:.17g}", v.x(), v.y(), v.z());
        }
        out.print(" {}", config.types[i]);
        if (has_densities) out.print(" {:.17g}", config.densities[i]);
        out.print("\n");
    }
    out.close();
}

void write_lammps_data(const std::filesystem::path& path, const Configuration& config, double default_density) {
    check_writable(path.string(), config, true, default_density);
    const std::size_t n = config.positions.size();
    const int n_types = n == 0 ? 1 : *std::max_element(config.types.begin(), config.types.end());
    const Mat3& b = config.box;
    FileWriter out(path);
    out.print("LAMMPS data file written by edwards (units si, atom_style sphere)\n\n");
    out.print("{} atoms\n{} atom types\n\n", n, n_types);
    out.print("0 {:.17g} xlo xhi\n0 {:.17g} ylo yhi\n0 {:.17g} zlo zhi\n", b(0, 0), b(1, 1), b(2, 2));
    if (b(0, 1) != 0.0 || b(0, 2) != 0.0 || b(1, 2) != 0.0)
        out.print("{:.17g} {:.17g} {:.17g} xy xz yz\n", b(0, 1), b(0, 2), b(1, 2));
    if (n > 0) {
        out.print("\nAtoms # sphere\n\n");
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& x = config.positions[i];
            const double density = config.densities.empty() ? default_density : config.densities[i];
            out.print("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, config.types[i], 2.0 * config.radii[i],
                      density, x.x(), x.y(), x.z());
        }
    }
    if (n > 0 && !config.velocities.empty()) {
        out.print("\nVelocities\n\n");
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& v = config.velocities[i];
            out.print("{} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, v.x(), v.y(), v.z());
        }
    }
    out.close();
}

}  // namespace edwards
