// prepare.from: a configuration file read, checked against the scene and converted to reduced units.
#include "edwards/protocol/PackingFile.hpp"

#include <cmath>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/core/Printable.hpp"
#include "edwards/io/Configuration.hpp"

namespace edwards {

namespace {

/// Relative tolerance for radii and densities written by other codes (7 significant digits).
constexpr double k_match = 1e-6;

bool matches(double x, double ref) { return std::abs(x - ref) <= k_match * ref; }

}  // namespace

PackingFile read_packing_file(const std::filesystem::path& path, const Material& material, std::size_t n,
                              const std::string& n_key) {
    const std::string where = fmt::format("prepare.from = '{}'", printable(path.string()));
    Configuration c;
    try {
        c = read_configuration(path);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", where, e.what()));
    }
    if (c.positions.size() != n)
        throw InputError(fmt::format("{}: the file has {} particles, the scene's {} is {}; set {} = {} or give "
                                     "a file of {} particles",
                                     where, c.positions.size(), n_key, n, n_key, c.positions.size(), n));
    const Mat3& b = c.box;
    if (b(0, 1) != 0 || b(0, 2) != 0 || b(1, 2) != 0)
        throw InputError(fmt::format("{}: the box is tilted (xy = {} m, xz = {} m, yz = {} m); a protocol starts "
                                     "from an orthorhombic periodic box (a sheared end state cannot start one)",
                                     where, b(0, 1), b(0, 2), b(1, 2)));
    const double R_large = material.radius_large, R_small = material.radius_large * material.radius_ratio;
    double R_max = 0, solid = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const int t = c.types[i];
        if (t != 1 && t != 2)
            throw InputError(fmt::format("{}: particle {} (0-based, file order) has type {}; types are 1 (large) "
                                         "and 2 (small)", where, i, t));
        const double R = t == 1 ? R_large : R_small;
        if (!matches(c.radii[i], R))
            throw InputError(fmt::format(
                "{}: particle {} (type {}) has radius {} m; the scene's material gives {} m (material.radius_large "
                "= {} m, material.radius_ratio = {}), to a relative {}",
                where, i, t, c.radii[i], R, R_large, material.radius_ratio, k_match));
        if (!c.densities.empty() && !matches(c.densities[i], material.density))
            throw InputError(fmt::format("{}: particle {} has density {} kg/m^3; the scene's material.density is {} "
                                         "kg/m^3", where, i, c.densities[i], material.density));
        R_max = std::max(R_max, c.radii[i]);
        solid += sphere_volume(c.radii[i]);
    }
    const Vec3 L(b(0, 0), b(1, 1), b(2, 2));
    for (int d = 0; d < 3; ++d)
        if (!(L[d] >= 2.1 * R_max))
            throw InputError(fmt::format("{}: box length {} m along {} is below 2.1 times the largest radius {} m; "
                                         "the particles do not fit", where, L[d], "xyz"[d], R_max));
    if (!(solid < L.prod()))
        throw InputError(fmt::format("{}: the spheres' volume {} m^3 fills the box of {} m^3 (phi >= 1)", where,
                                     solid, L.prod()));

    const Units u(material);
    PackingFile out;
    out.box = PeriodicBox(Vec3(L / u.length));
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 x = c.positions[i] / u.length;
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        out.box.wrap(x, img);
        const double R = c.radii[i] / u.length;
        out.particles.add(x, R, sphere_volume(R), c.types[i] - 1);
    }
    return out;
}

}  // namespace edwards
