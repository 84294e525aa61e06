// evaluate_configuration: Hertz by hand, F = -dE/dx, Lees-Edwards images, stress, formats, refused input.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Material.hpp"
#include "edwards/io/Configuration.hpp"
#include "edwards/protocol/Evaluate.hpp"
#include "support/EvalPackings.hpp"
#include "support/TempDir.hpp"

using namespace edwards;
using namespace edwards::test;
namespace fs = std::filesystem;

namespace {

/// Hertz pair force magnitude and energy in long double, from the SI formula.
struct HertzRef {
    long double force, energy;
};
HertzRef hertz_ref(const Material& m, long double Ri, long double Rj, long double delta) {
    const long double E_star = m.shear_modulus / (1.0L - m.poisson_ratio);
    const long double R_eff = Ri * Rj / (Ri + Rj);
    const long double F = 4.0L / 3.0L * E_star * std::sqrt(R_eff) * std::pow(delta, 1.5L);
    return {F, 0.4L * F * delta};
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

double max_force(const EvaluationResult& r) {
    double m = 0;
    for (const auto& f : r.forces) m = std::max(m, f.norm());
    return m;
}

}  // namespace

TEST_CASE("eval: two spheres match the Hertz formula in SI") {
    const Material m = glass();
    const double Ri = 1e-4, Rj = 0.818e-4;
    const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
    for (double frac : {1e-3, 1e-2, 0.1}) {
        for (bool across : {false, true}) {
            INFO("delta / R* = " << frac << (across ? ", across the x and z faces" : ", inside the box"));
            const double L = 1e-3;
            const double R_eff = Ri * Rj / (Ri + Rj);
            const double r = Ri + Rj - frac * R_eff;
            Configuration c = make_box(L, L, L);
            const Vec3 xi = across ? Vec3(0.2 * Ri, 0.5 * L, L - 0.1 * Ri) : Vec3(0.5 * L, 0.5 * L, 0.5 * L);
            add(c, xi, Ri);
            Vec3 xj = xi - r * n;
            for (int k = 0; k < 3; ++k) xj[k] -= L * std::floor(xj[k] / L);
            add(c, xj, Rj);
            // Reference from the stored doubles, in long double.
            long double d2 = 0;
            long double dr[3];
            for (int k = 0; k < 3; ++k) {
                long double d = static_cast<long double>(c.positions[0][k]) - c.positions[1][k];
                d -= static_cast<long double>(L) * std::round(d / L);
                dr[k] = d;
                d2 += d * d;
            }
            const long double rr = std::sqrt(d2);
            const HertzRef h = hertz_ref(m, Ri, Rj, static_cast<long double>(Ri) + Rj - rr);

            const EvaluationResult res = evaluate_configuration(c, m);
            REQUIRE(res.contacts == 1);
            REQUIRE(res.forces.size() == 2);
            CHECK(rel(res.energy, static_cast<double>(h.energy)) < 1e-12);
            for (int k = 0; k < 3; ++k) {
                const double Fk = static_cast<double>(h.force * dr[k] / rr);
                CHECK(rel(res.forces[0][k], Fk) < 1e-12);
                CHECK(res.forces[1][k] == -res.forces[0][k]);
                for (int l = 0; l < 3; ++l) {
                    const double s = static_cast<double>(dr[k] * (h.force * dr[l] / rr) /
                                                         (static_cast<long double>(L) * L * L));
                    CHECK(std::abs(res.stress(k, l) - s) < 1e-12 * std::abs(res.pressure));
                }
            }
            CHECK(res.volume == L * L * L);
            CHECK(res.max_overlap_ratio == Approx((Ri + Rj - static_cast<double>(rr)) / Rj).epsilon(1e-12));
        }
    }

    SECTION("apart, just touching and bad materials") {
        Configuration c = make_box(1e-3, 1e-3, 1e-3);
        add(c, Vec3(4e-4, 5e-4, 5e-4), Ri);
        add(c, Vec3(4e-4 + Ri + Rj + 1e-9, 5e-4, 5e-4), Rj);
        const EvaluationResult res = evaluate_configuration(c, m);
        CHECK(res.contacts == 0);
        CHECK(res.energy == 0);
        CHECK(res.forces[0].norm() == 0);
        Material bad = m;
        bad.poisson_ratio = 0.5;
        CHECK_THROWS_WITH(evaluate_configuration(c, bad),
                          Catch::Contains("poisson_ratio must be in (-1, 0.5)"));
        bad = m;
        bad.shear_modulus = -1;
        CHECK_THROWS_WITH(evaluate_configuration(c, bad),
                          Catch::Contains("shear_modulus must be in (0, inf) Pa"));
        // Density and the radius fields do not enter.
        bad = m;
        bad.density = 1.0;
        bad.radius_large = 7.0;
        CHECK(evaluate_configuration(c, bad).forces == res.forces);
    }
}

TEST_CASE("eval: forces sum to zero and equal -dE/dx on a random dense packing read back from extxyz") {
    TempDir dir;
    const Material m = glass();
    for (double tilt : {0.0, 0.37, -1.6}) {
        INFO("xy tilt / Lx = " << tilt);
        const fs::path file = dir / fmt::format("packing_{}.xyz", tilt);
        write_extxyz(file, random_packing(40, 0.45, tilt, 7));
        Configuration c = read_configuration(file);
        const EvaluationResult res = evaluate_configuration(c, m);
        REQUIRE(res.forces.size() == 40);
        REQUIRE(res.contacts > 40);
        const double fmax = max_force(res);

        Vec3 sum = Vec3::Zero();
        double norm_sum = 0;
        for (const auto& f : res.forces) {
            sum += f;
            norm_sum += f.norm();
        }
        CHECK(sum.norm() < 1e-13 * norm_sum);

        const double h = 1e-10;  // m, 1e-6 of a radius
        double worst = 0;
        for (std::size_t i = 0; i < c.positions.size(); i += 3)
            for (int k = 0; k < 3; ++k) {
                Configuration cp = c, cm = c;
                cp.positions[i][k] += h;
                cm.positions[i][k] -= h;
                const double dE =
                    (evaluate_configuration(cp, m).energy - evaluate_configuration(cm, m).energy) / (2 * h);
                worst = std::max(worst, std::abs(-dE - res.forces[i][k]));
            }
        INFO("max |(-dE/dx) - F| / max |F| = " << worst / fmax);
        CHECK(worst < 1e-7 * fmax);

        // Moving a particle by a box vector (a, b = (xy, Ly, 0), c) changes nothing.
        Configuration moved = c;
        moved.positions[0] += c.box.col(1);
        moved.positions[1] -= c.box.col(0) + 2 * c.box.col(1);
        moved.positions[2] += 3 * c.box.col(2) - c.box.col(1);
        const EvaluationResult res2 = evaluate_configuration(moved, m);
        CHECK(res2.contacts == res.contacts);
        CHECK(rel(res2.energy, res.energy) < 1e-12);
        for (std::size_t i = 0; i < c.positions.size(); ++i)
            CHECK((res2.forces[i] - res.forces[i]).norm() < 1e-11 * fmax);
    }
}

TEST_CASE("eval: a pair across a Lees-Edwards tilted boundary feels the same force as in the bulk") {
    const Material m = glass();
    const double Ri = 1e-4, Rj = 0.818e-4;
    const double Lx = 1.0e-3, Ly = 0.9e-3, Lz = 1.1e-3;
    const Vec3 s = Vec3(0.4, -0.7, -0.2).normalized() * (Ri + Rj - 3e-6);  // x_i - x_j
    // Reference: the pair in the middle of an untilted box.
    Configuration bulk = make_box(Lx, Ly, Lz);
    const Vec3 centre(0.5 * Lx, 0.5 * Ly, 0.5 * Lz);
    add(bulk, centre, Ri);
    add(bulk, centre - s, Rj);
    const EvaluationResult ref = evaluate_configuration(bulk, m);
    REQUIRE(ref.contacts == 1);

    for (double xy : {0.13 * Lx, 0.5 * Lx, -0.31 * Lx, 2.77 * Lx, -5.4321 * Lx, 1e-7 * Lx}) {
        INFO("xy = " << xy);
        Configuration c = make_box(Lx, Ly, Lz, xy);
        const Vec3 b = c.box.col(1);
        // i just below the top face; j interacts with i through its image above, j + b.
        const Vec3 xi(0.3 * Lx, Ly - 0.2 * Ri, 0.5 * Lz);
        Vec3 xj = xi - s - b;
        xj.x() -= Lx * std::floor(xj.x() / Lx);
        REQUIRE(xj.y() >= 0);
        REQUIRE(xj.y() < Ly);
        add(c, xi, Ri);
        add(c, xj, Rj);
        const EvaluationResult res = evaluate_configuration(c, m);
        REQUIRE(res.contacts == 1);
        CHECK(rel(res.energy, ref.energy) < 1e-11);
        CHECK((res.forces[0] - ref.forces[0]).norm() < 1e-11 * ref.forces[0].norm());
        CHECK((res.forces[1] + res.forces[0]).norm() == 0);
        CHECK((res.stress - ref.stress).norm() < 1e-11 * ref.stress.norm());
    }
}

TEST_CASE("eval: stress trace / 3 is the pressure, symmetric, positive in compression") {
    const Material m = glass();
    const EvaluationResult res = evaluate_configuration(random_packing(60, 0.45, 0.21, 11), m);
    CHECK(res.pressure == Approx(res.stress.trace() / 3.0).epsilon(1e-15));
    CHECK((res.stress - res.stress.transpose()).norm() < 1e-13 * res.stress.norm());
    CHECK(res.pressure > 0);
    for (int k = 0; k < 3; ++k) CHECK(res.stress(k, k) > 0);
}

TEST_CASE("eval: a LAMMPS data file and an extended XYZ file of the same configuration agree exactly") {
    TempDir dir;
    const Material m = glass();
    const Configuration c = random_packing(40, 0.45, 0.29, 3);
    write_extxyz(dir / "p.xyz", c);
    write_lammps_data(dir / "p.data", c);
    const EvaluationResult a = evaluate_configuration(read_configuration(dir / "p.xyz"), m);
    const EvaluationResult b = evaluate_configuration(read_configuration(dir / "p.data"), m);
    // Bitwise on purpose: both readers return the written doubles exactly.
    CHECK(a.energy == b.energy);
    CHECK(a.forces == b.forces);
    CHECK(a.stress == b.stress);
    CHECK(a.contacts == b.contacts);

    // Atom lines in shuffled order: results come back in atom-ID order.
    std::ifstream in(dir / "p.data");
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    std::size_t first = 0;
    while (first < lines.size() && lines[first].rfind("Atoms", 0) != 0) ++first;
    REQUIRE(first < lines.size());
    first += 2;  // title and blank line
    std::mt19937_64 rng(5);
    std::shuffle(lines.begin() + static_cast<long>(first),
                 lines.begin() + static_cast<long>(first + c.positions.size()), rng);
    {
        std::ofstream out(dir / "shuffled.data");
        for (const auto& l : lines) out << l << '\n';
    }
    const EvaluationResult s = evaluate_configuration(read_configuration(dir / "shuffled.data"), m);
    CHECK(s.forces == a.forces);
    CHECK(s.energy == a.energy);
}

TEST_CASE("eval: coincident particles are refused with the pair named") {
    const Material m = glass();
    Configuration c = make_box(1e-3, 1e-3, 1e-3);
    add(c, Vec3(1e-4, 1e-4, 1e-4), 1e-4);
    add(c, Vec3(5e-4, 5e-4, 5e-4), 1e-4);
    add(c, Vec3(8e-4, 2e-4, 5e-4), 1e-4);
    add(c, Vec3(5e-4, 5e-4, 5e-4), 0.8e-4);
    CHECK_THROWS_AS(evaluate_configuration(c, m), InputError);
    CHECK_THROWS_WITH(evaluate_configuration(c, m),
                      Catch::Contains("particles 1 and 3") && Catch::Contains("coincident"));

    // Coincident through a periodic image: x = 0 and x = Lx - tiny.
    Configuration p = make_box(1e-3, 1e-3, 1e-3);
    add(p, Vec3(0.0, 5e-4, 5e-4), 1e-4);
    add(p, Vec3(3e-4, 3e-4, 3e-4), 1e-4);
    add(p, Vec3(1e-3 * (1 - 1e-16), 5e-4, 5e-4), 1e-4);
    CHECK_THROWS_WITH(evaluate_configuration(p, m), Catch::Contains("particles 0 and 2"));

    // Near but not coincident (1e-6 of a radius): evaluated, however large the overlap.
    c.positions[3].x() += 1e-10;
    const EvaluationResult r = evaluate_configuration(c, m);
    CHECK(r.max_overlap_ratio > 2.0);
    CHECK(std::isfinite(r.energy));
}

TEST_CASE("eval: unsupported boxes are refused") {
    const Material m = glass();
    Configuration c = make_box(1e-3, 1e-3, 1e-3);
    add(c, Vec3(1e-4, 1e-4, 1e-4), 1e-4);
    c.box(0, 2) = 1e-5;
    CHECK_THROWS_WITH(evaluate_configuration(c, m), Catch::Contains("only an xy (Lees-Edwards) tilt"));
    Configuration s = make_box(1e-3, 1e-4, 1e-3);
    add(s, Vec3(1e-4, 0.5e-4, 1e-4), 1e-4);
    CHECK_THROWS_WITH(evaluate_configuration(s, m), Catch::Contains("along y must exceed"));
}

TEST_CASE("eval: file order is kept when the neighbour list reorders particles (N >= 20000)") {
    const Material m = glass();
    const int k = 28;  // 21952 particles on a jittered simple cubic lattice, spacing below 2 R
    const double R = 1e-4, a = 1.9 * R, L = k * a;
    Configuration c = make_box(L, L, L);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-0.03 * R, 0.03 * R);
    std::vector<Vec3> sites;
    for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
            for (int l = 0; l < k; ++l) sites.emplace_back((i + 0.5) * a, (j + 0.5) * a, (l + 0.5) * a);
    std::shuffle(sites.begin(), sites.end(), rng);  // file order unrelated to cell order
    for (const auto& x : sites) add(c, x + Vec3(u(rng), u(rng), u(rng)), R * (1.0 + u(rng) / R));
    const EvaluationResult res = evaluate_configuration(c, m);
    REQUIRE(res.forces.size() == sites.size());
    // Brute-force forces on a few particles (minimum image; L >> R).
    for (std::size_t i = 0; i < c.positions.size(); i += 997) {
        long double F[3] = {0, 0, 0};
        for (std::size_t j = 0; j < c.positions.size(); ++j) {
            if (j == i) continue;
            Vec3 dr = c.positions[i] - c.positions[j];
            for (int d = 0; d < 3; ++d) dr[d] -= L * std::round(dr[d] / L);
            const double r = dr.norm();
            const double delta = c.radii[i] + c.radii[j] - r;
            if (delta <= 0) continue;
            const HertzRef h = hertz_ref(m, c.radii[i], c.radii[j], delta);
            for (int d = 0; d < 3; ++d) F[d] += h.force * dr[d] / r;
        }
        const Vec3 Fb(static_cast<double>(F[0]), static_cast<double>(F[1]), static_cast<double>(F[2]));
        INFO("particle " << i);
        CHECK((res.forces[i] - Fb).norm() < 1e-10 * max_force(res));
    }
}
