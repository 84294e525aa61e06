// Text helpers and checks shared by the configuration readers and writers.
#include "ConfigurationText.hpp"

namespace edwards::config_io {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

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

std::string_view drop_plus(std::string_view s) {
    if (s.size() >= 2 && s.front() == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
    return s;
}

bool is_integer(std::string_view s) {
    long long v = 0;
    return parse_number(s, v) == Parse::ok;
}

std::string format_vec(const Vec3& v) { return fmt::format("({} {} {})", v.x(), v.y(), v.z()); }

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

}  // namespace edwards::config_io
