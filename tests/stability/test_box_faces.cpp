// The hard cases of faces: a particle exactly on a box face, within round-off of it, or exactly on a
// cell face of the neighbour list. Wrapping keeps the (unwrapped) position, and the forces are those of
// the same packing moved off the faces.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <vector>

#include "HardCases.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

/// Coordinates on, just inside and just outside the faces of [0, L), and on faces of far images.
std::vector<double> face_values(double L) {
    return {0.0,
            -0.0,
            -1e-300,
            -1e-17,
            -0.25 * eps * L,
            std::nextafter(0.0, -1.0),
            L,
            std::nextafter(L, 0.0),
            std::nextafter(L, 2 * L),
            2 * L,
            -L,
            std::nextafter(-L, 0.0),
            1000 * L,
            std::nextafter(1000 * L, 0.0),
            -1000 * L};
}

/// Unwrapped position of a wrapped one: x + image . box edges (Lees-Edwards: the y image carries the
/// offset in x).
template <class Box>
Vec3 unwrapped(const Box& box, const Vec3& x, const Eigen::Vector3i& img) {
    return x + box.image_shift(img.x(), img.y(), img.z());
}

template <class Box>
void check_wrap(const Box& box, const Vec3& x0) {
    Vec3 x = x0;
    Eigen::Vector3i img = Eigen::Vector3i::Zero();
    box.wrap(x, img);
    const Vec3 L = box.lengths();
    const Vec3 back = unwrapped(box, x, img);
    // The unwrapped position is the original to the rounding of the subtraction of image shifts
    // (a few ulp of the largest of |x0|, L and the offset); a lost or extra crossing is off by a box
    // length (or, across the sheared faces, by the offset).
    const double tol = 8 * eps * (x0.cwiseAbs().maxCoeff() + 2 * L.maxCoeff());
    INFO("x0 = (" << x0.x() << ", " << x0.y() << ", " << x0.z() << ") -> x = (" << x.x() << ", " << x.y() << ", "
                  << x.z() << "), image (" << img.x() << ", " << img.y() << ", " << img.z() << ")");
    for (int d = 0; d < 3; ++d) {
        CHECK(x[d] >= 0.0);
        CHECK(x[d] < L[d]);
    }
    CHECK((back - x0).cwiseAbs().maxCoeff() <= tol);
}

/// Energy, forces and contacts of a frictionless packing with a fresh list.
template <class Box>
ForceTotals forces_of(Particles& p, const Box& box) {
    ForceField<FrictionlessContact, Box> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    return ff.compute(p, box, 0.0);
}

/// Contacts by a direct minimum-image double loop (box sides above two interaction ranges).
template <class Box>
std::size_t brute_force_contacts(const Particles& p, const Box& box) {
    std::size_t c = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            c += box.minimum_image(p.x[i] - p.x[j]).norm() < p.radius[i] + p.radius[j];
    return c;
}

}  // namespace

TEST_CASE("A coordinate on a box face or within round-off of it wraps into the box, keeping its unwrapped position") {
    const double L = 3.3;
    const PeriodicBox box(Vec3(L, 1.1 * L, 0.9 * L));
    LeesEdwardsBox le(Vec3(L, 1.1 * L, 0.9 * L), 0.0);
    le.set_strain(0.37 * L / (1.1 * L));  // offset 0.37 Lx: a crossing of the y faces moves x by it
    REQUIRE(le.offset() > 1.0);
    for (double v : face_values(L)) {
        for (int d = 0; d < 3; ++d) {
            Vec3 x0(1.234, 2.345, 0.567);
            x0[d] = v * box.lengths()[d] / L;
            check_wrap(box, x0);
            check_wrap(le, x0);
        }
        check_wrap(box, Vec3(v, v, v));  // a corner
        check_wrap(le, Vec3(v, v, v));
    }
}

TEST_CASE("Particles exactly on cell faces and box faces: forces equal those of the packing off the faces") {
    const PreparedPacking pk = prepare_one(64, 1e7, false, 13);
    const PeriodicBox box = pk.box;
    const double L = box.lengths().x();
    Particles ref = pk.particles;
    const ForceTotals t_ref = forces_of(ref, box);
    // The cell width of the list: cells of at least the interaction range 2 R_max + skin.
    const double rc = 2 * ref.max_radius() + 0.1;
    const double w = L / std::floor(L / rc);
    REQUIRE(std::floor(L / rc) >= 2);
    // Translate the packing so that particle 0 sits exactly on a cell face in x, particle 1 exactly on
    // the box face y = L (it wraps to 0) and particle 2 on the face z = 0 approached from below (z = -0.0).
    const Vec3 shift(w - ref.x[0].x(), L - ref.x[1].y(), -ref.x[2].z());
    Particles p = ref;
    for (auto& x : p.x) x += shift;
    p.x[0].x() = w;
    p.x[1].y() = L;
    p.x[2].z() = -0.0;
    const ForceTotals t = forces_of(p, box);
    // Forces of a translated packing: equal up to the rounding of the translation, k_n eps L per
    // contact, relative 1.5 eps L / delta ~ 2e-13 at 10 MPa (delta ~ 5e-3 d); a pair lost on a cell face
    // or counted twice changes them at the first digit.
    double fmax = 0, dev = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        fmax = std::max(fmax, ref.f[i].norm());
        dev = std::max(dev, (p.f[i] - ref.f[i]).norm());
    }
    const double mean_f = t_ref.normal_force_sum / double(t_ref.contacts);
    std::printf("[measured] packing on faces: contacts %zu (off the faces %zu, brute force %zu), E rel. diff %.2e, "
                "max |dF| / mean contact force %.2e\n",
                t.contacts, t_ref.contacts, brute_force_contacts(p, box), std::abs(t.energy / t_ref.energy - 1),
                dev / mean_f);
    CHECK(t.contacts == t_ref.contacts);
    CHECK(t.contacts == brute_force_contacts(p, box));
    CHECK(t.energy == Approx(t_ref.energy).epsilon(1e-11));
    CHECK(dev < 1e-10 * mean_f);
    for (int d = 0; d < 3; ++d) CHECK(p.x[1][d] < L);
}

TEST_CASE("Lees-Edwards: a particle within round-off below the sheared face keeps its place and its forces") {
    // A particle at y = -1e-17 is at y = 0 to within 1e-17: after wrapping, its x must stay where it is
    // (mod Lx). Moved across the sheared face it gets x + offset at y = Ly - 1e-17, which rounds to
    // y = Ly, i.e. y = 0 with x shifted back by the offset. An engine that kept the first shift but
    // not the second displaces it by the offset (before this was fixed: by 3.4e-3 d here).
    // The packing sheared affinely by a strain of 1e-3 Lx / Ly (offset 1e-3 Lx = 3.4e-3 d): overlaps
    // change by ~1e-3 d, so it stays a valid packing, and a displacement by the offset is plain to see.
    const PreparedPacking pk = prepare_one(64, 1e7, false, 13);
    const Vec3 L = pk.box.lengths();
    LeesEdwardsBox box(L, 0.0);
    const double gamma = 1e-3 * L.x() / L.y();
    box.set_strain(gamma);
    Particles ref = pk.particles;
    for (auto& x : ref.x) x.x() += gamma * x.y();
    // Put particle 5 exactly on y = 0 by translating the packing in y.
    const double dy = -ref.x[5].y();
    for (auto& x : ref.x) x.y() += dy;
    ref.x[5].y() = 0.0;
    for (auto& im : ref.image) im.setZero();
    Particles p = ref;
    p.x[5].y() = -1e-17;
    const Vec3 given = p.x[5];
    ForceField<FrictionlessContact, LeesEdwardsBox> ff_ref(frictionless_model(), 0.1), ff(frictionless_model(), 0.1);
    ff_ref.update(ref, box);
    const ForceTotals t_ref = ff_ref.compute(ref, box, 0.0);
    ff.update(p, box);
    ForceTotals t;
    REQUIRE_NOTHROW(t = ff.compute(p, box, 0.0));
    const Vec3 d5 = box.minimum_image(p.x[5] - ref.x[5]);
    std::printf("[measured] Lees-Edwards y = -1e-17: particle moved by %.3e after the wrap (offset %.4f), contacts "
                "%zu vs %zu, E rel. diff %.2e\n",
                d5.norm(), box.offset(), t.contacts, t_ref.contacts, std::abs(t.energy / t_ref.energy - 1));
    CHECK(d5.norm() < 1e-15);
    CHECK(p.x[5].y() >= 0.0);
    CHECK(p.x[5].y() < L.y());
    CHECK(t.contacts == t_ref.contacts);
    CHECK(t.energy == Approx(t_ref.energy).epsilon(1e-12));
    // The image count keeps the unwrapped position: x + image . edges = the position given.
    const Vec3 back = p.x[5] + box.image_shift(p.image[5].x(), p.image[5].y(), p.image[5].z());
    CHECK((back - given).cwiseAbs().maxCoeff() < 8 * eps * L.maxCoeff());
}
