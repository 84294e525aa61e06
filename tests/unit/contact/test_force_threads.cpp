// The force pass on several system threads gives the bits of one thread: forces, torques, springs, totals
// and whole trajectories, for every contact model and both boxes, including self-image pairs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/integrate/Sllod.hpp"
#include "edwards/integrate/VelocityVerlet.hpp"

using namespace edwards;

namespace {

/// A jittered simple cubic lattice of spacing a with radii 0.5 and 0.409 alternating (or all 0.5):
/// neighbours of large spheres overlap by about 1 - a, so there are contacts, separated listed pairs
/// and, with the velocities below, contacts that open and close and list rebuilds.
Particles lattice(int nx, int ny, int nz, double a, bool bidisperse, std::uint64_t seed) {
    Particles p;
    Random rng(seed);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (int k = 0; k < nz; ++k) {
                const double r = bidisperse && (i + j + k) % 2 ? 0.409 : 0.5;
                const Vec3 x = a * Vec3(i + 0.5, j + 0.5, k + 0.5) + 0.03 * Vec3(rng.normal(), rng.normal(), rng.normal());
                p.add(x, r, 4.18879 * r * r * r, r < 0.5);
            }
    for (auto& v : p.v) v = 0.05 * Vec3(rng.normal(), rng.normal(), rng.normal());
    return p;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0);
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Outcome {
    Particles p;
    std::vector<Vec3> history;
    std::vector<ForceTotals> totals;
    std::size_t builds = 0;
};

template <class Model, class Box>
Outcome run(const Model& model, Particles p, Box box, int threads, int steps) {
    set_system_threads(threads);
    if constexpr (Model::needs_rotation) {
        p.enable_rotation();
        Random rng(5);
        for (auto& w : p.omega) w = 0.05 * Vec3(rng.normal(), rng.normal(), rng.normal());
    }
    ForceField<Model, Box> ff(model, 0.1);
    ff.set_overlap_limit(0.9);  // an undamped lattice of 17576 has a few hard collisions; overlaps are not this test's question
    ff.update(p, box);
    Outcome o;
    o.totals.push_back(ff.compute(p, box, 0.0));
    for (int s = 0; s < steps; ++s) {
        if constexpr (Box::sheared) o.totals.push_back(sllod_step(p, box, ff, 2e-2, s % 3 == 0));
        else o.totals.push_back(verlet_step(p, box, ff, 2e-2, s % 3 == 0));
    }
    set_system_threads(1);
    o.history = ff.history();
    o.builds = ff.list().builds();
    o.p = std::move(p);
    return o;
}

void require_same(const Outcome& a, const Outcome& b) {
    REQUIRE(a.builds == b.builds);
    CHECK(same_bits(a.p.x, b.p.x));
    CHECK(same_bits(a.p.v, b.p.v));
    CHECK(same_bits(a.p.f, b.p.f));
    CHECK(same_bits(a.p.omega, b.p.omega));
    CHECK(same_bits(a.p.torque, b.p.torque));
    CHECK(same_bits(a.history, b.history));
    REQUIRE(a.totals.size() == b.totals.size());
    for (std::size_t s = 0; s < a.totals.size(); ++s) {
        CAPTURE(s);
        CHECK(same_bits(a.totals[s].energy, b.totals[s].energy));
        CHECK(same_bits(a.totals[s].tangential_energy, b.totals[s].tangential_energy));
        CHECK(same_bits(a.totals[s].normal_force_sum, b.totals[s].normal_force_sum));
        CHECK(a.totals[s].contacts == b.totals[s].contacts);
        CHECK(std::memcmp(a.totals[s].virial.data(), b.totals[s].virial.data(), sizeof(Mat3)) == 0);
    }
}

template <class Model>
void check_model(const Model& model, const Particles& p, const Vec3& L, int steps = 60) {
    SECTION("periodic box") {
        const Outcome one = run(model, p, PeriodicBox(L), 1, steps);
        REQUIRE(one.builds > 1);          // the list was rebuilt during the run
        REQUIRE(one.totals.back().contacts > p.size() / 2);
        for (int t : {2, 3}) {
            CAPTURE(t);
            require_same(one, run(model, p, PeriodicBox(L), t, steps));
        }
    }
    SECTION("Lees-Edwards box") {
        LeesEdwardsBox box(L, 0.01);
        box.set_strain(0.37);
        const Outcome one = run(model, p, box, 1, steps);
        REQUIRE(one.builds > 1);
        for (int t : {2, 3}) {
            CAPTURE(t);
            require_same(one, run(model, p, box, t, steps));
        }
    }
}

const double k_E = 1.25, k_G = 0.52;  // reduced E*, G* of nu = 0.2 (any positive values serve here)

}  // namespace

TEST_CASE("force threads: three chunks of a bidisperse lattice give the bits of one thread", "[threads]") {
    // 26^3 = 17576 spheres: chunks of 8192, 8192 and 1192 rows, so pairs cross chunk boundaries.
    const Particles p = lattice(26, 26, 26, 0.96, true, 3);
    REQUIRE(chunk_count(p.size()) == 3);
    const Vec3 L = Vec3::Constant(26 * 0.96);
    SECTION("frictionless") { check_model(FrictionlessContact{HertzNormal{k_E}}, p, L); }
    SECTION("damped") { check_model(DampedContact{HertzNormal{k_E}, ViscousDamping{0.3, 0.0}}, p, L); }
    SECTION("frictional") {
        check_model(FrictionalContact{HertzNormal{k_E}, ViscousDamping{0.3, 0.3}, MindlinTangential{k_G, 0.3}}, p, L);
    }
}

TEST_CASE("force threads: self-image contacts in a slab thinner than a sphere", "[threads]") {
    // One layer of large spheres in a box of height 0.98 < 2R: every sphere touches its own image
    // above and below (a self pair j == i, listed once), whose force and torque enter twice.
    Particles p = lattice(96, 96, 1, 0.96, false, 4);
    for (auto& x : p.x) x.z() = 0.49;
    for (auto& v : p.v) v *= 0.4;  // gentler than the 3D lattice (in-plane collisions); more steps to rebuild
    const Vec3 L(96 * 0.96, 96 * 0.96, 0.98);
    REQUIRE(chunk_count(p.size()) == 2);
    SECTION("frictionless") { check_model(FrictionlessContact{HertzNormal{k_E}}, p, L, 150); }
    SECTION("frictional") {
        check_model(FrictionalContact{HertzNormal{k_E}, ViscousDamping{0.3, 0.3}, MindlinTangential{k_G, 0.3}}, p, L,
                    150);
    }
}
