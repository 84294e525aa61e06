// LAMMPS data files, atom_style sphere (units si): reader and writer.
#include <algorithm>
#include <array>
#include <climits>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "ConfigurationText.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards {

using namespace config_io;

namespace {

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

/// The header of a data file: the counts, the box bounds and tilt, and the lines they are on.
struct DataHeader {
    std::optional<long long> n_atoms, n_types;
    std::size_t atoms_header_line = 0, types_header_line = 0;
    std::array<std::optional<std::array<double, 2>>, 3> bounds;
    std::array<std::size_t, 3> bounds_line{};
    std::array<double, 3> tilt{0.0, 0.0, 0.0};
    std::size_t tilt_line = 0;
    bool in_section = false;  ///< the header ended at a section keyword (the reader is on it), not at the end
};

/// One header line (`tokens` of its `content`) into `h`; an error if it is repeated, malformed or unknown.
void read_header_line(const LineReader& in, const std::vector<std::string_view>& tokens, std::string_view content,
                      DataHeader& h) {
    static constexpr std::array<std::string_view, 3> lo_names{"xlo", "ylo", "zlo"};
    static constexpr std::array<std::string_view, 3> hi_names{"xhi", "yhi", "zhi"};
    const Header kind = header_kind(tokens);
    auto once = [&](bool seen) {
        if (seen) in.fail(fmt::format("header line '{}' appears twice", join(tokens)));
    };
    switch (kind) {
        case Header::atoms:
            once(h.n_atoms.has_value());
            h.n_atoms = in.integer(tokens[0], "the number of atoms");
            if (*h.n_atoms < 0) in.fail(fmt::format("expected 'N atoms' with N >= 0, got {}", *h.n_atoms));
            h.atoms_header_line = in.number();
            break;
        case Header::atom_types:
            once(h.n_types.has_value());
            h.n_types = in.integer(tokens[0], "the number of atom types");
            if (*h.n_types < 1 || *h.n_types > INT_MAX)
                in.fail(fmt::format("expected 'K atom types' with K >= 1, got {}", *h.n_types));
            h.types_header_line = in.number();
            break;
        case Header::x:
        case Header::y:
        case Header::z: {
            const auto d = static_cast<std::size_t>(kind) - static_cast<std::size_t>(Header::x);
            once(h.bounds[d].has_value());
            const double lo = in.real(tokens[0], lo_names[d]), hi = in.real(tokens[1], hi_names[d]);
            if (!(lo < hi))
                in.fail(fmt::format("degenerate box: expected {} < {}, got {} = {}, {} = {}", lo_names[d],
                                    hi_names[d], lo_names[d], tokens[0], hi_names[d], tokens[1]));
            h.bounds[d] = std::array<double, 2>{lo, hi};
            h.bounds_line[d] = in.number();
            break;
        }
        case Header::tilt:
            once(h.tilt_line != 0);
            h.tilt = {in.real(tokens[0], "xy"), in.real(tokens[1], "xz"), in.real(tokens[2], "yz")};
            h.tilt_line = in.number();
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

/// Header: numbers followed by keywords, until the first section keyword; the required lines are there.
DataHeader read_header(LineReader& in, std::vector<std::string_view>& tokens) {
    DataHeader h;
    while (in.next()) {
        const std::string_view content = strip_comment(in.line());
        if (content.empty()) continue;
        if (!starts_numeric(content)) {
            h.in_section = true;
            break;
        }
        split(content, tokens);
        read_header_line(in, tokens, content, h);
    }
    auto require = [&](bool present, std::string_view what) {
        if (present) return;
        if (h.in_section) in.fail(fmt::format("expected header line '{}' before the first section", what));
        in.fail_file(fmt::format("expected header line '{}', file ends", what));
    };
    require(h.n_atoms.has_value(), "N atoms");
    require(h.n_types.has_value(), "K atom types");
    require(h.bounds[0].has_value(), "xlo xhi");
    require(h.bounds[1].has_value(), "ylo yhi");
    require(h.bounds[2].has_value(), "zlo zhi");
    return h;
}

/// The lower corner of the box (xlo, ylo, zlo).
Vec3 box_origin(const DataHeader& h) { return Vec3((*h.bounds[0])[0], (*h.bounds[1])[0], (*h.bounds[2])[0]); }

/// The box vectors (columns) from the bounds and the tilt; an error if the box is not usable.
Mat3 header_box(const LineReader& in, const DataHeader& h, const Vec3& origin) {
    Mat3 box;
    box.col(0) = Vec3((*h.bounds[0])[1] - origin.x(), 0.0, 0.0);
    box.col(1) = Vec3(h.tilt[0], (*h.bounds[1])[1] - origin.y(), 0.0);
    box.col(2) = Vec3(h.tilt[1], h.tilt[2], (*h.bounds[2])[1] - origin.z());
    if (const std::string problem = box_problem(box); !problem.empty())
        in.fail_at(h.tilt_line != 0 ? h.tilt_line : h.bounds_line[2], problem);
    return box;
}

enum class Section { atoms, velocities, other };

/// The Atoms and Velocities lines and the lines their keywords are on (0: no such section).
struct DataSections {
    std::vector<AtomLine> atoms;
    std::vector<VelocityLine> velocities;
    std::size_t atoms_line = 0, velocities_line = 0;
};

/// The section whose keyword is on the current line; Atoms and Velocities may appear once.
Section open_section(const LineReader& in, std::vector<std::string_view>& tokens, DataSections& s) {
    std::string_view comment;
    const std::string name(strip_comment(in.line(), &comment));
    if (name == "Atoms") {
        if (s.atoms_line != 0) in.fail(fmt::format("second 'Atoms' section (the first is on line {})", s.atoms_line));
        split(comment, tokens);
        if (!tokens.empty() && tokens[0] != "sphere")
            in.fail(fmt::format("expected 'Atoms # sphere' (atom_style sphere), got atom style '{}'", tokens[0]));
        s.atoms_line = in.number();
        return Section::atoms;
    }
    if (name == "Velocities") {
        if (s.velocities_line != 0)
            in.fail(fmt::format("second 'Velocities' section (the first is on line {})", s.velocities_line));
        s.velocities_line = in.number();
        return Section::velocities;
    }
    return Section::other;
}

/// One line of the Atoms section (atom_style sphere), the position relative to `origin`.
AtomLine read_atom_line(const LineReader& in, const std::vector<std::string_view>& tokens, const DataHeader& h,
                        const Vec3& origin) {
    static constexpr std::array<std::string_view, 3> x_names{"x", "y", "z"};
    static constexpr std::array<std::string_view, 3> image_names{"ix", "iy", "iz"};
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
    if (a.type < 1 || a.type > *h.n_types)
        in.fail(fmt::format("atom-type must be in [1, {}] ('{} atom types' on line {}), got {}", *h.n_types,
                            *h.n_types, h.types_header_line, a.type));
    a.radius = 0.5 * in.positive(tokens[2], "diameter");
    a.density = in.positive(tokens[3], "density");
    for (int d = 0; d < 3; ++d) a.x[d] = in.real(tokens[4 + d], x_names[d]) - origin[d];
    if (tokens.size() == 10)
        for (int d = 0; d < 3; ++d) in.integer(tokens[7 + d], image_names[d]);
    return a;
}

/// One line of the Velocities section (the angular velocities are checked, not kept).
VelocityLine read_velocity_line(const LineReader& in, const std::vector<std::string_view>& tokens) {
    static constexpr std::array<std::string_view, 6> v_names{"vx", "vy", "vz", "wx", "wy", "wz"};
    if (tokens.size() != 7)
        in.fail(fmt::format("expected 7 columns (atom-ID vx vy vz wx wy wz), got {}", tokens.size()));
    VelocityLine v;
    v.line = in.number();
    v.id = in.integer(tokens[0], "atom-ID");
    for (int d = 0; d < 6; ++d) {
        const double value = in.real(tokens[1 + d], v_names[d]);
        if (d < 3) v.v[d] = value;
    }
    return v;
}

/// Sections: a keyword line, then data lines (starting with a number) until the next keyword.
DataSections read_sections(LineReader& in, std::vector<std::string_view>& tokens, const DataHeader& h,
                           const Vec3& origin) {
    DataSections s;
    // The header's count is the file's word: a bounded reservation (see read_extxyz).
    s.atoms.reserve(std::min<std::size_t>(static_cast<std::size_t>(*h.n_atoms), std::size_t(1) << 16));
    bool in_section = h.in_section;
    while (in_section) {
        const Section section = open_section(in, tokens, s);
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
            if (section == Section::atoms)
                s.atoms.push_back(read_atom_line(in, tokens, h, origin));
            else
                s.velocities.push_back(read_velocity_line(in, tokens));
        }
    }
    return s;
}

/// As many atom (and velocity) lines as the header says, sorted by atom-ID, the same IDs in both sections.
void check_sections(const LineReader& in, DataSections& s, const DataHeader& h) {
    const auto n = static_cast<std::size_t>(*h.n_atoms);
    if (n > 0 && s.atoms_line == 0)
        in.fail_file(
            fmt::format("missing 'Atoms # sphere' section ('{} atoms' on line {})", n, h.atoms_header_line));
    if (s.atoms.size() != n)
        in.fail_at(s.atoms_line, fmt::format("expected {} atom lines ('{} atoms' on line {}), the section has {}", n,
                                             n, h.atoms_header_line, s.atoms.size()));
    sort_by_id(in, s.atoms, "Atoms");
    if (s.velocities_line == 0) return;
    if (s.velocities.size() != n)
        in.fail_at(s.velocities_line, fmt::format("expected {} velocity lines ('{} atoms' on line {}), the "
                                                  "section has {}",
                                                  n, n, h.atoms_header_line, s.velocities.size()));
    sort_by_id(in, s.velocities, "Velocities");
    for (std::size_t k = 0; k < n; ++k) {
        if (s.velocities[k].id < s.atoms[k].id)
            in.fail_at(s.velocities[k].line,
                       fmt::format("atom-ID {} is not in the Atoms section", s.velocities[k].id));
        if (s.velocities[k].id > s.atoms[k].id)
            in.fail_at(s.velocities_line, fmt::format("atom-ID {} (line {}) has no line in Velocities",
                                                      s.atoms[k].id, s.atoms[k].line));
    }
}

/// The configuration of the checked sections, atoms in order of atom-ID.
Configuration to_configuration(const Mat3& box, const DataSections& s) {
    const std::size_t n = s.atoms.size();
    Configuration config;
    config.box = box;
    config.positions.reserve(n);
    config.radii.reserve(n);
    config.types.reserve(n);
    config.densities.reserve(n);
    for (const AtomLine& a : s.atoms) {
        config.positions.push_back(a.x);
        config.radii.push_back(a.radius);
        config.types.push_back(a.type);
        config.densities.push_back(a.density);
    }
    for (const VelocityLine& v : s.velocities) config.velocities.push_back(v.v);
    return config;
}

}  // namespace

bool config_io::looks_like_lammps_data(const std::filesystem::path& path) {
    LineReader in(path);
    in.next();  // the title line
    std::vector<std::string_view> tokens;
    while (in.next()) {
        const std::string_view content = strip_comment(in.line());
        if (content.empty()) continue;
        split(content, tokens);
        return starts_numeric(content) && header_kind(tokens) != Header::unknown;
    }
    return false;
}

Configuration read_lammps_data(const std::filesystem::path& path) {
    LineReader in(path);
    std::vector<std::string_view> tokens;
    if (!in.next()) in.fail_file("empty file, expected a LAMMPS data file (title line, then header)");
    const DataHeader header = read_header(in, tokens);
    const Vec3 origin = box_origin(header);
    const Mat3 box = header_box(in, header, origin);
    DataSections sections = read_sections(in, tokens, header, origin);
    check_sections(in, sections, header);
    return to_configuration(box, sections);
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
