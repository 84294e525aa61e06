// |Aut s| on states whose symmetries can be counted by hand.
#include <catch2/catch.hpp>

#include <set>

#include "edwards/core/Random.hpp"
#include "edwards/enumerate/CubeSymmetry.hpp"

using namespace edwards;

namespace {
/// Sites of an m x m x m simple cubic lattice of spacing a, offset by o.
std::vector<Vec3> cubic(int m, double a, const Vec3& o) {
    std::vector<Vec3> x;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
            for (int k = 0; k < m; ++k) x.push_back(o + a * Vec3(i, j, k));
    return x;
}
}  // namespace

TEST_CASE("The 48 cube symmetries are distinct signed permutations") {
    const auto& g = cube_symmetries();
    CHECK(g[0] == Mat3::Identity());
    std::set<std::vector<double>> seen;
    for (const Mat3& m : g) {
        CHECK(std::abs(std::abs(m.determinant()) - 1) < 1e-15);
        CHECK((m * m.transpose() - Mat3::Identity()).norm() == 0);
        seen.insert(std::vector<double>(m.data(), m.data() + 9));
    }
    CHECK(seen.size() == 48);
}

TEST_CASE("|Aut| of simple cubic, CsCl, a marked simple cubic and a random state") {
    const double L = 2.0;
    const std::vector<Vec3> sc = cubic(2, 1.0, Vec3(0.3, 0.3, 0.3));  // off the origin on purpose
    const std::vector<std::uint8_t> none8(8, 0);
    // Simple cubic 2x2x2, one species: all 48 point operations (about a site) times the 8
    // lattice translations that map a site onto a site.
    CHECK(automorphism_count(sc, std::vector<int>(8, 0), none8, L, 1e-6) == 48 * 8);
    // CsCl: large on the simple cubic sites, small at the cube centres. O_h about a large site,
    // and 8 translations (large onto large).
    std::vector<Vec3> cscl = sc;
    for (const Vec3& v : cubic(2, 1.0, Vec3(0.8, 0.8, 0.8))) cscl.push_back(v);
    std::vector<int> sp(16, 0);
    for (int i = 8; i < 16; ++i) sp[i] = 1;
    CHECK(automorphism_count(cscl, sp, std::vector<std::uint8_t>(16, 0), L, 1e-6) == 48 * 8);
    // Mark one site (another species): only the 48 operations about it, no translation.
    std::vector<int> marked(8, 0);
    marked[5] = 1;
    CHECK(automorphism_count(sc, marked, none8, L, 1e-6) == 48);
    // A general position: only the identity.
    Random rng(5);
    std::vector<Vec3> x;
    for (int i = 0; i < 8; ++i) x.emplace_back(L * rng.uniform(), L * rng.uniform(), L * rng.uniform());
    CHECK(automorphism_count(x, std::vector<int>(8, 0), none8, L, 1e-6) == 1);
    // Rattlers do not count: a random extra sphere marked as a rattler leaves simple cubic's 384.
    std::vector<Vec3> with = sc;
    with.push_back(Vec3(0.123, 1.7, 0.9));
    std::vector<std::uint8_t> skip(9, 0);
    skip[8] = 1;
    CHECK(automorphism_count(with, std::vector<int>(9, 0), skip, L, 1e-6) == 384);
    // Moving one site by more than the tolerance breaks every symmetry but the identity... and
    // those fixing that site along its displacement: a shift along (1,1,1) keeps the 6 operations
    // of C_3v about the body diagonal (3 rotations, 3 mirrors).
    std::vector<Vec3> moved = sc;
    moved[0] += Vec3(0.01, 0.01, 0.01);
    CHECK(automorphism_count(moved, std::vector<int>(8, 0), none8, L, 1e-6) == 6);
}
