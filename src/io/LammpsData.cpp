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
