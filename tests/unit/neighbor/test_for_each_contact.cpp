// The pair kernel: every listed image once, self-images included, with the contact geometry of an exact small case.
#include <catch2/catch.hpp>

#include <cmath>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/neighbor/ForEachContact.hpp"

using namespace edwards;

namespace {

/// Box 1.9 along x: A (R = 1) touches its own x image (r = 1.9), and A and B (R = 0.5, 0.95 apart
/// along x, 0.3 along y) touch through two x images, each at r = sqrt(0.95^2 + 0.3^2).
struct SmallCase {
    Particles p;
    PeriodicBox box{Vec3(1.9, 5.0, 5.0)};
    SmallCase() {
        p.add(Vec3(0.1, 1.0, 1.0), 1.0, 1.0, 0);
        p.add(Vec3(1.05, 1.3, 1.0), 0.5, 1.0, 1);
    }
};

}  // namespace

TEST_CASE("for_each_contact yields each touching image once, a particle's own image included") {
    SmallCase s;
    NeighborList list(0.05);
    list.update(s.p, s.box);
    int self = 0, ab = 0;
    std::size_t pairs = 0;
    for_each_pair(list, s.p, [&](const ListedPair&) { ++pairs; });
    CHECK(pairs == list.pair_count());
    const double r_ab = std::sqrt(0.95 * 0.95 + 0.3 * 0.3);
    for_each_contact(list, s.p, [&](const PairContact& c) {
        // Exact inputs up to the rounding of the positions: 1e-12 absolute is many ulps of O(1) lengths.
        CHECK(c.r == Approx(c.dr.norm()).margin(1e-15));
        CHECK(c.n.norm() == Approx(1.0).margin(1e-15));
        CHECK(c.delta == Approx(c.Ri + c.Rj - c.r).margin(1e-15));
        if (c.i == c.j) {
            ++self;
            CHECK(c.r == Approx(1.9).margin(1e-12));
            CHECK(c.delta == Approx(0.1).margin(1e-12));
            CHECK(c.R_eff == Approx(0.5).margin(1e-15));
            CHECK(c.overlap_ratio() == Approx(0.1).margin(1e-12));
        } else {
            ++ab;
            CHECK(c.r == Approx(r_ab).margin(1e-12));
            CHECK(c.delta == Approx(1.5 - r_ab).margin(1e-12));
            CHECK(c.R_eff == Approx(1.0 / 3.0).margin(1e-15));
            CHECK(std::abs(c.n.y()) == Approx(0.3 / r_ab).margin(1e-12));
        }
    });
    CHECK(self == 1);
    CHECK(ab == 2);

    // The force loop sees the same three contacts: its energy is the three Hertz energies.
    const HertzNormal law{1.25};
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{law}, 0.05);
    ff.set_overlap_limit(2.0);  // A-B overlaps by 1.008 of the smaller radius
    ff.update(s.p, s.box);
    const ForceTotals t = ff.compute(s.p, s.box, 0.0);
    const double expected = law.evaluate(0.1, 0.5).energy + 2.0 * law.evaluate(1.5 - r_ab, 1.0 / 3.0).energy;
    CHECK(t.contacts == 3);
    CHECK(t.energy == Approx(expected).epsilon(1e-12));
}

TEST_CASE("for_each_contact_of reports the separated pairs of a half list to their own callback") {
    SmallCase s;
    // B 1.3 above A: r = sqrt(0.95^2 + 1.3^2) = 1.61 in (1.5, 1.5 + skin) through both x images.
    s.p.x[1] = Vec3(1.05, 2.3, 1.0);
    NeighborList list(0.3);
    list.update(s.p, s.box);
    std::size_t touching = 0, separated = 0;
    for (std::size_t i = 0; i < s.p.size(); ++i)
        for_each_contact_of(
            list, s.p, i, [&](const PairContact&) { ++touching; },
            [&](const ListedPair& pr) {
                CHECK(pr.dr.norm() >= s.p.radius[pr.i] + s.p.radius[pr.j]);
                ++separated;
            });
    CHECK(touching == 1);  // A and its own image
    CHECK(touching + separated == list.pair_count());
    CHECK(separated == 2);
}
