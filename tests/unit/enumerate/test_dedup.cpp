// Deduplication both ways: a transformed copy of a state merges; distinct states with close energies stay apart.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "EnumerateSupport.hpp"
#include "edwards/enumerate/CubeSymmetry.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/enumerate/StateCatalogue.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {
/// A rigid state of 8 spheres at phi = 0.7 (the first rigid quench of a fixed stream).
Particles rigid_state(double L, StateAnalysis& a) {
    for (std::uint64_t k = 0;; ++k) {
        Particles p = quenched(8, 0.7, 21, k);
        a = analyse_state(p, PeriodicBox(L), test_law(), 1e-9);
        if (a.kind == StateKind::rigid) return p;
    }
}
}  // namespace

TEST_CASE("A state translated, permuted, re-imaged and rotated by a cube symmetry merges with the original") {
    const double L = enumeration_box_length(8, 0.818, 0.7);
    StateAnalysis a;
    const Particles p = rigid_state(L, a);
    StateCatalogue cat(1e-9, 1e-6);
    cat.add(a);
    std::vector<int> species(p.species.begin(), p.species.end());
    std::vector<Vec3> x = p.x;
    for (Vec3& v : x)
        for (int d = 0; d < 3; ++d) v[d] -= L * std::floor(v[d] / L);
    const int aut = automorphism_count(x, species, a.rattler, L, 1e-6);
    Random rng(99);
    for (int g_index : {0, 7, 29, 47}) {
        const Mat3& g = cube_symmetries()[static_cast<std::size_t>(g_index)];
        const Vec3 t(L * rng.uniform(), L * rng.uniform(), L * rng.uniform());
        // Reverse the order within each species (a permutation of equal spheres), rotate,
        // translate, and move every sphere to another image.
        Particles q = p;
        std::vector<std::uint32_t> order;
        for (int sp : {0, 1})
            for (std::size_t i = p.size(); i-- > 0;)
                if (p.species[i] == sp) order.push_back(static_cast<std::uint32_t>(i));
        q.permute(order);
        for (std::size_t i = 0; i < q.size(); ++i)
            q.x[i] = g * q.x[i] + t + L * Vec3(double(i % 3) - 1, double(i % 2), -double(i % 4));
        const StateAnalysis b = analyse_state(q, PeriodicBox(L), test_law(), 1e-9);
        INFO("symmetry " << g_index);
        CHECK(b.kind == StateKind::rigid);
        double dE = 1, dl = 1;
        CHECK(cat.find(b, &dE, &dl) == 0);
        // The transformed copy agrees to round-off, far inside the tolerances (1e-9, 1e-6).
        CHECK(dE < 1e-12);
        CHECK(dl < 1e-10);
        std::vector<Vec3> y = q.x;
        for (Vec3& v : y)
            for (int d = 0; d < 3; ++d) v[d] -= L * std::floor(v[d] / L);
        CHECK(automorphism_count(y, std::vector<int>(q.species.begin(), q.species.end()), b.rattler, L, 1e-6) ==
              aut);
    }
}

TEST_CASE("Distinct states stay apart: the closest pair of real states, and a perturbed spectrum") {
    // Real states: enumerate 8 spheres; the two distinct states closest in energy are distinct in
    // their spectra by far more than the tolerance.
    EnumerationConfig c;
    c.n = 8;
    c.phi = 0.7;
    c.quenches = 300;
    c.threads = 1;
    c.seed = 4;
    const EnumerationResult r = run_enumeration(c);
    REQUIRE(r.states.size() >= 3);
    std::vector<std::size_t> idx(r.states.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return r.states[a].analysis.E < r.states[b].analysis.E; });
    double best = 1e300;
    std::size_t bi = 0;
    for (std::size_t k = 0; k + 1 < idx.size(); ++k) {
        const double d = (r.states[idx[k + 1]].analysis.E - r.states[idx[k]].analysis.E) / r.states[idx[k]].analysis.E;
        if (d < best) best = d, bi = k;
    }
    const StateAnalysis& a = r.states[idx[bi]].analysis;
    const StateAnalysis& b = r.states[idx[bi + 1]].analysis;
    StateCatalogue cat(1e-9, 1e-6);
    cat.add(a);
    CHECK(cat.find(b) == -1);
    // Put b's energy onto a's: the spectrum alone must keep them apart.
    StateAnalysis b_same_E = b;
    b_same_E.E = a.E;
    CHECK(cat.find(b_same_E) == -1);

    // A spectrum perturbed by 10x the tolerance stays apart; by a tenth of it, it merges.
    StateAnalysis near = a;
    const double tol = 1e-6 * a.lambda_max;
    for (double& l : near.eigenvalues)
        if (std::abs(l) > a.zero_tol * a.lambda_max) {
            l += 10 * tol;
            break;
        }
    CHECK(cat.find(near) == -1);
    near = a;
    for (double& l : near.eigenvalues)
        if (std::abs(l) > a.zero_tol * a.lambda_max) {
            l += 0.1 * tol;
            break;
        }
    CHECK(cat.find(near) == 0);
    // An energy 1e-8 away (10x the tolerance) with the same spectrum stays apart.
    near = a;
    near.E *= 1 + 1e-8;
    CHECK(cat.find(near) == -1);
}

namespace {

/// N = 6 at phi = 0.7, `quenches` quenches in batches of 16 on `threads` threads.
EnumerationConfig small_count(std::size_t quenches, int threads) {
    EnumerationConfig c;
    c.n = 6;
    c.phi = 0.7;
    c.quenches = quenches;
    c.batch = 16;
    c.seed = 8;
    c.threads = threads;
    return c;
}

/// The same quench outcomes and states, to the bit.
void require_same_count(const EnumerationResult& a, const EnumerationResult& b) {
    CHECK(a.outcome == b.outcome);
    REQUIRE(a.states.size() == b.states.size());
    for (std::size_t s = 0; s < a.states.size(); ++s) {
        CHECK(a.states[s].analysis.E == b.states[s].analysis.E);
        CHECK(a.states[s].x == b.states[s].x);
        CHECK(a.states[s].count == b.states[s].count);
    }
}

}  // namespace

TEST_CASE("The enumeration does not depend on the thread count (1 vs 2 threads bitwise)") {
    require_same_count(run_enumeration(small_count(60, 1)), run_enumeration(small_count(60, 2)));
}

TEST_CASE("A count to a coverage target goes on in blocks of quenches / 4, bitwise the longer count, to its budget") {
    EnumerationConfig c = small_count(40, 2);
    const EnumerationResult plain = run_enumeration(c);
    const double coverage = count_coverage(plain);
    REQUIRE(coverage < 1.0);  // singletons at 40 quenches: a target of 1 - 1e-9 is out of reach
    // A target the first 40 quenches meet: nothing more.
    c.target_coverage = coverage;
    c.max_quenches = 400;
    const EnumerationResult met = run_enumeration(c);
    CHECK(met.outcome.size() == 40);
    CHECK(met.extension_blocks == 0);
    // One out of reach: blocks of 10 up to the budget of 70 (40 + 10 + 10 + 10), batches of 16 within.
    c.target_coverage = 1 - 1e-9;
    c.max_quenches = 70;
    const EnumerationResult extended = run_enumeration(c);
    CHECK(extended.outcome.size() == 70);
    CHECK(extended.extension_blocks == 3);
    EnumerationConfig longer = c;
    longer.target_coverage = 0;
    longer.quenches = 70;
    longer.batch = 7;  // another batch: the same count
    const EnumerationResult reference = run_enumeration(longer);
    require_same_count(extended, reference);
    CHECK(extended.mean_fire_iterations == reference.mean_fire_iterations);
}
