// Hertz energy, forces and stress of one SI configuration, through the engine's own force loop.
#include "edwards/protocol/Evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/neighbor/ForEachContact.hpp"

namespace edwards {

namespace {

/// Centres closer than this fraction of the smaller radius are refused.
constexpr double k_coincident = 1e-9;
/// Verlet skin as a fraction of the largest radius (any positive value gives the same forces).
constexpr double k_skin = 0.01;

void require_material(bool ok, const char* key, const char* range, double value) {
    if (!ok || !std::isfinite(value))
        throw InputError(fmt::format("Material: {} must be in {}, got {}", key, range, value));
}

void check_configuration(const Configuration& c) {
    const std::size_t n = c.positions.size();
    if (c.radii.size() != n)
        throw InputError(fmt::format("evaluate_configuration: {} positions but {} radii", n, c.radii.size()));
    for (std::size_t i = 0; i < n; ++i) {
        if (!c.positions[i].allFinite())
            throw InputError(fmt::format("evaluate_configuration: particle {} has a non-finite position", i));
        if (!(c.radii[i] > 0) || !std::isfinite(c.radii[i]))
            throw InputError(fmt::format(
                "evaluate_configuration: particle {} radius must be in (0, inf) m, got {}", i, c.radii[i]));
    }
    const Mat3& b = c.box;
    if (!b.allFinite() || !(b(0, 0) > 0) || !(b(1, 1) > 0) || !(b(2, 2) > 0) || b(1, 0) != 0 ||
        b(2, 0) != 0 || b(2, 1) != 0)
        throw InputError(
            "evaluate_configuration: the box must be restricted triclinic, a = (ax, 0, 0), b = (bx, by, 0), "
            "c = (cx, cy, cz) with ax, by, cz > 0");
    if (b(0, 2) != 0 || b(1, 2) != 0)
        throw InputError(fmt::format(
            "evaluate_configuration: only an xy (Lees-Edwards) tilt is supported, got xz = {} m, yz = {} m",
            b(0, 2), b(1, 2)));
}

/// Forces into p.f and the totals, for either box type; refuses coincident centres first.
template <class Box>
ForceTotals contact_forces(Particles& p, const Box& box, double skin, double E_star, double length_unit) {
    ForceField<FrictionlessContact, Box> ff(FrictionlessContact{HertzNormal{E_star}}, skin);
    // eval reports any overlap (max_overlap_ratio tells how far Hertz is stretched); only r -> 0,
    // where the normal is undefined, is refused below.
    ff.set_overlap_limit(std::numeric_limits<double>::infinity());
    ff.update(p, box);

    for_each_pair(ff.list(), p, [&](const ListedPair& pr) {
        const double r_min = std::min(p.radius[pr.i], p.radius[pr.j]);
        if (pr.dr.norm() < k_coincident * r_min) {
            const auto a = std::min(p.id[pr.i], p.id[pr.j]), b = std::max(p.id[pr.i], p.id[pr.j]);
            throw InputError(fmt::format(
                "evaluate_configuration: particles {} and {} (0-based, in the configuration's order; "
                "a LAMMPS data file is in atom-ID order) are coincident: centre distance {} m is below "
                "{} of the smaller radius {} m",
                a, b, pr.dr.norm() * length_unit, k_coincident, r_min * length_unit));
        }
    });
    return ff.compute(p, box, 0.0, /*virial=*/true);
}

/// The Lees-Edwards box of sides L whose image above is shifted by the tilt xy (equivalently by xy
/// modulo Lx). set_strain computes offset = fmod(gamma Ly, Lx); the gamma picked (within a few
/// ulps) makes it exactly that.
LeesEdwardsBox box_with_tilt(const Vec3& L, double xy) {
    double offset = std::fmod(xy, L.x());
    if (offset < 0) offset += L.x();
    if (offset >= L.x()) offset = 0;
    LeesEdwardsBox box(L, 0.0);
    double gamma = offset / L.y();
    double best_gamma = gamma, best_err = std::numeric_limits<double>::infinity();
    for (int step = 0; step < 16 && best_err > 0; ++step) {
        box.set_strain(gamma);
        const double err = std::abs(box.offset() - offset);
        if (err < best_err) {
            best_err = err;
            best_gamma = gamma;
        }
        gamma = std::nextafter(gamma, box.offset() < offset ? std::numeric_limits<double>::infinity() : 0.0);
    }
    box.set_strain(best_gamma);
    return box;
}

}  // namespace

EvaluationResult evaluate_configuration(const Configuration& config, const Material& material) {
    require_material(material.shear_modulus > 0, "shear_modulus", "(0, inf) Pa", material.shear_modulus);
    require_material(material.poisson_ratio > -1 && material.poisson_ratio < 0.5, "poisson_ratio",
                     "(-1, 0.5)", material.poisson_ratio);
    check_configuration(config);

    const std::size_t n = config.positions.size();
    const Mat3& B = config.box;
    EvaluationResult res;
    res.volume = B(0, 0) * B(1, 1) * B(2, 2);
    res.forces.assign(n, Vec3::Zero());
    if (n == 0) return res;

    // Why the length unit is a power of two and not 2 R_max itself: dividing by a
    // power of two is exact, so the reduced positions, radii and box are the
    // file's doubles scaled bit for bit and the overlaps delta = R_i + R_j - r
    // carry no rounding beyond that of an SI computation. With d = 2 R_max, each
    // coordinate x would gain up to half an ulp, a relative error of order eps x / delta
    // in the force (a few 1e-12 for delta / R = 1e-3 at x = 10 d).
    const double r_max = *std::max_element(config.radii.begin(), config.radii.end());
    int e = 0;
    std::frexp(2.0 * r_max, &e);
    const double d = std::ldexp(1.0, e - 1);  // in (R_max, 2 R_max]
    const double G = material.shear_modulus;
    const ReducedElastic el(material.poisson_ratio);

    Particles p;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = config.radii[i] / d;
        p.add(config.positions[i] / d, r, sphere_volume(r), config.types.size() == n ? config.types[i] : 1);
    }
    const Vec3 L(B(0, 0) / d, B(1, 1) / d, B(2, 2) / d);
    const double skin = k_skin * r_max / d;
    const double reach = 0.5 * (2.0 * r_max / d + skin);
    for (int k = 0; k < 3; ++k)
        if (!(L[k] > reach * (1 + 1e-12)))
            throw InputError(
                fmt::format("evaluate_configuration: box length {} m along {} must exceed 1.005 R_max = {} m "
                            "(R_max = {} m)",
                            L[k] * d, "xyz"[k], reach * d, r_max));

    ForceTotals t;
    const double xy = B(0, 1) / d;
    if (xy == 0) {
        t = contact_forces(p, PeriodicBox(L), skin, el.E_star, d);
    } else {
        t = contact_forces(p, box_with_tilt(L, xy), skin, el.E_star, d);
    }

    const double f0 = G * d * d;
    for (std::size_t k = 0; k < n; ++k) res.forces[static_cast<std::size_t>(p.id[k])] = p.f[k] * f0;
    res.energy = t.energy * (G * d * d * d);
    res.stress = t.virial * (G / L.prod());
    res.pressure = res.stress.trace() / 3.0;
    res.contacts = t.contacts;
    res.max_overlap_ratio = t.max_overlap_ratio;
    return res;
}

}  // namespace edwards
