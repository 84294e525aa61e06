// The Verlet list equals an O(N^2) all-image search, in periodic and sheared boxes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <tuple>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/neighbor/NeighborList.hpp"

using namespace edwards;

namespace {
using PairKey = std::tuple<std::int64_t, std::int64_t, int, int, int>;

/// The pair (i, j) seen at separation dr, identified by the ids (ordered) and the separation vector
/// (rounded), independent of bookkeeping.
std::tuple<std::int64_t, std::int64_t, long> pair_key(const Particles& p, std::size_t i, std::size_t j, const Vec3& dr) {
    const long key = std::lround(dr.x() * 1e6) * 1000003L + std::lround(dr.y() * 1e6) * 7919L + std::lround(dr.z() * 1e6);
    std::int64_t a_id = p.id[i], b_id = p.id[j];
    long k = key;
    if (a_id > b_id || (a_id == b_id && key < 0)) { std::swap(a_id, b_id); k = -key; }
    return {a_id, b_id, k};
}

// Every (i, j, image) with |x_i - x_j - shift| < R_i + R_j + skin, ids ordered.
template <class Box>
std::set<std::tuple<std::int64_t, std::int64_t, long>> brute_force(const Particles& p, const Box& box,
                                                                  double skin) {
    std::set<std::tuple<std::int64_t, std::int64_t, long>> out;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i; j < p.size(); ++j)
            for (int a = -3; a <= 3; ++a)
                for (int b = -3; b <= 3; ++b)
                    for (int c = -3; c <= 3; ++c) {
                        if (i == j && (a == 0 && b == 0 && c == 0)) continue;
                        const Vec3 dr = p.x[i] - p.x[j] - box.image_shift(a, b, c);
                        const double cut = p.radius[i] + p.radius[j] + skin;
                        if (dr.squaredNorm() >= cut * cut) continue;
                        out.insert(pair_key(p, i, j, dr));
                    }
    return out;
}

template <class Box>
std::set<std::tuple<std::int64_t, std::int64_t, long>> from_list(const Particles& p, const NeighborList& nl) {
    std::set<std::tuple<std::int64_t, std::int64_t, long>> out;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = nl.start()[i]; q < nl.start()[i + 1]; ++q) {
            const auto j = nl.partner()[q];
            const Vec3 dr = p.x[i] - p.x[j] - nl.images().shift(nl.image_index()[q]);
            out.insert(pair_key(p, i, j, dr));
        }
    return out;
}

Particles dense_packing(std::size_t n, std::uint64_t seed, PeriodicBox& box_out) {
    Particles p;
    RandomPackingSpec spec;
    spec.n = n;
    spec.phi = 0.45;
    spec.min_gap = 0.6;
    spec.seed = seed;
    box_out = make_random_packing(spec, p);
    return p;
}
}  // namespace

TEST_CASE("Neighbour list equals brute force in a periodic box, N from 2 to 300") {
    for (std::size_t n : {2u, 3u, 5u, 20u, 300u}) {
        PeriodicBox box(1.0);
        Particles p = dense_packing(n, 11 + n, box);
        NeighborList nl(0.15);
        nl.build(p, box);
        const auto a = from_list<PeriodicBox>(p, nl);
        const auto b = brute_force(p, box, 0.15);
        INFO("N = " << n);
        CHECK(a.size() == nl.pair_count());  // no duplicates
        CHECK(a == b);
    }
}

TEST_CASE("Neighbour list equals brute force in a Lees-Edwards box at many strains") {
    PeriodicBox pbox(1.0);
    Particles p = dense_packing(400, 7, pbox);
    LeesEdwardsBox box(pbox.lengths(), 0.01);
    Random rng(99);
    for (int k = 0; k < 25; ++k) {
        // Random strains, large ones, and strains just past a wrap of the offset.
        double gamma = (k < 10) ? rng.uniform(-3, 3) : (k < 20 ? rng.uniform(0, 1e4) : double(k) + 1e-12);
        box.set_strain(gamma);
        NeighborList nl(0.12);
        nl.build(p, box);
        INFO("strain " << gamma << " offset " << box.offset());
        CHECK(from_list<LeesEdwardsBox>(p, nl) == brute_force(p, box, 0.12));
    }
}

TEST_CASE("Displacement criterion: a list kept across steps never misses a contact under shear") {
    PeriodicBox pbox(1.0);
    Particles p = dense_packing(300, 3, pbox);
    LeesEdwardsBox box(pbox.lengths(), 0.05);
    box.set_strain(0.9999 * box.lengths().x() / box.lengths().y());  // wrap soon
    NeighborList nl(0.1);
    Random rng(4);
    std::size_t rebuilds = 0;
    for (int step = 0; step < 400; ++step) {
        // Affine shear plus random non-affine motion; positions are not wrapped between builds.
        const double dt = 0.05;
        for (auto& x : p.x) x += Vec3(box.shear_rate() * dt * x.y(), 0, 0) +
                                0.002 * Vec3(rng.normal(), rng.normal(), rng.normal());
        box.advance(dt);
        rebuilds += nl.update(p, box);
        // Every true contact (zero skin) must be in the list.
        const auto listed = from_list<LeesEdwardsBox>(p, nl);
        const auto contacts = brute_force(p, box, 0.0);
        for (const auto& c : contacts) {
            bool found = false;
            for (const auto& l : listed)
                if (std::get<0>(l) == std::get<0>(c) && std::get<1>(l) == std::get<1>(c) &&
                    std::abs(std::get<2>(l) - std::get<2>(c)) < 10) found = true;
            REQUIRE(found);
        }
    }
    CHECK(rebuilds > 1);
    CHECK(rebuilds < 400);
}
