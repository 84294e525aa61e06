// Extended XYZ (the ASE/OVITO convention): one-frame reader and writer.
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "ConfigurationText.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards {

using namespace config_io;

namespace {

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

}  // namespace

bool config_io::looks_like_extxyz(const std::filesystem::path& path) {
    LineReader in(path);
    if (!in.next()) return false;
    std::vector<std::string_view> tokens;
    split(in.line(), tokens);
    if (tokens.size() != 1 || !is_integer(tokens[0]) || !in.next()) return false;
    const std::string second = lower(in.line());
    return second.find("properties=") != std::string::npos || second.find("lattice=") != std::string::npos;
}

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
    // N comes from the file: reserve no more than a bounded guess (the vectors grow if N is real; a
    // false N ends at the first missing atom line, not in a huge allocation; found by fuzz_configuration).
    const std::size_t guess = std::min<std::size_t>(n, std::size_t(1) << 16);
    config.positions.reserve(guess);
    config.radii.reserve(guess);
    config.types.reserve(guess);
    if (density) config.densities.reserve(guess);
    if (velo) config.velocities.reserve(guess);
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

}  // namespace edwards
