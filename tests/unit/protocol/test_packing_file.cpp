// prepare.from: a packing exported (extended XYZ, LAMMPS data) and read back is the same system; bad files
// are refused naming the file and the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "edwards/contact/Contact.hpp"
#include "edwards/contact/ForceField.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/protocol/Evaluate.hpp"
#include "edwards/protocol/PackingExport.hpp"
#include "edwards/protocol/PackingFile.hpp"
#include "support/Packings.hpp"
#include "support/TempDir.hpp"

using namespace edwards;

namespace {

struct State {
    ForceTotals totals;
    std::vector<Vec3> f;  ///< by index
};

/// Frictionless Hertz energy and forces of a packing in reduced units, the engine's own force loop.
State hertz_state(Particles p, const PeriodicBox& box, const Material& m) {
    ForceField<FrictionlessContact, PeriodicBox> ff(FrictionlessContact{HertzNormal{ReducedElastic(m.poisson_ratio).E_star}},
                                                    0.1);
    ff.update(p, box);
    State s;
    s.totals = ff.compute(p, box, 0.0);
    s.f.assign(p.size(), Vec3::Zero());
    for (std::size_t i = 0; i < p.size(); ++i) s.f[p.id[i]] = p.f[i];  // ids: the order before any reordering
    return s;
}

/// The packing's SI configuration, particles in index order, positions wrapped.
Configuration exported(const PreparedPacking& pk, const Units& u) {
    std::vector<Vec3> xs;
    for (Vec3 x : pk.particles.x) {
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        pk.box.wrap(x, img);
        xs.push_back(x);
    }
    const std::vector<int> species(pk.particles.species.begin(), pk.particles.species.end());
    return si_configuration(xs, pk.particles.radius, species, nullptr, pk.box.matrix(), u);
}

}  // namespace

TEST_CASE("prepare.from: a packing exported to LAMMPS data and extended XYZ reads back with the same energy and forces") {
    const PreparedPacking& pk = test::jammed_packing(64, 3);
    const Material m;  // the defaults run_prepare used
    const Units u(m);
    const State before = hertz_state(pk.particles, pk.box, m);
    REQUIRE(before.totals.contacts > 64);
    const double mean_contact_force = before.totals.normal_force_sum / double(before.totals.contacts);

    test::TempDir dir("packing_file");
    const Configuration conf = exported(pk, u);
    write_packing_files(dir.path(), "pk", conf);
    for (const char* ext : {".data", ".xyz"}) {
        INFO(ext);
        // The files hold 17 digits: read back, the configuration is the one written, bit for bit.
        const Configuration back = read_configuration(dir / (std::string("pk") + ext));
        const EvaluationResult e0 = evaluate_configuration(conf, m), e1 = evaluate_configuration(back, m);
        CHECK(e1.energy == e0.energy);
        for (std::size_t i = 0; i < e0.forces.size(); ++i) CHECK(e1.forces[i] == e0.forces[i]);

        // As a protocol reads it (reduced units): the positions went through x d_L / d_L, a relative
        // change of ~1e-16, i.e. ~5e-16 d_L, 5e-14 of an overlap of ~0.01 d_L; a contact force
        // (delta^1.5) moves by ~1e-13 of itself. 1e-11 (energy) and 1e-10 of the mean contact force
        // (net forces, sums of ~7 contacts that cancel to 1e-9) leave room and catch any unit error.
        const PackingFile file = read_packing_file(dir / (std::string("pk") + ext), m, 64, "prepare.n");
        REQUIRE(file.particles.size() == 64);
        CHECK(file.box.lengths().x() == Approx(pk.box.lengths().x()).epsilon(1e-15));
        const State after = hertz_state(file.particles, file.box, m);
        CHECK(after.totals.contacts == before.totals.contacts);
        CHECK(std::abs(after.totals.energy - before.totals.energy) <= 1e-11 * before.totals.energy);
        double worst = 0;
        for (std::size_t i = 0; i < 64; ++i) worst = std::max(worst, (after.f[i] - before.f[i]).norm());
        CHECK(worst <= 1e-10 * mean_contact_force);
        for (std::size_t i = 0; i < 64; ++i) {
            CHECK(file.particles.species[i] == pk.particles.species[i]);
            CHECK(file.particles.mass[i] == Approx(pk.particles.mass[i]).epsilon(1e-14));
        }
        // And in SI, through eval's path: the energy of the original packing, in J.
        CHECK(e1.energy == Approx(before.totals.energy * u.energy()).epsilon(1e-11));
    }
}

TEST_CASE("prepare.from: a missing file, a wrong N, a tilted or too small box, a foreign type or radius are refused") {
    const PreparedPacking& pk = test::jammed_packing(64, 3);
    const Material m;
    const Units u(m);
    test::TempDir dir("packing_file_bad");
    auto refused = [&](const Configuration& c, std::size_t n, const std::string& what) {
        write_lammps_data(dir / "bad.data", c);
        INFO(what);
        CHECK_THROWS_WITH(read_packing_file(dir / "bad.data", m, n, "shear.n"),
                          Catch::StartsWith("prepare.from = '" + (dir / "bad.data").string() + "': ") &&
                              Catch::Contains(what));
    };
    CHECK_THROWS_WITH(read_packing_file(dir / "none.data", m, 64, "shear.n"),
                      Catch::Contains("prepare.from = '") && Catch::Contains("none.data") &&
                          Catch::Contains("cannot open"));
    const Configuration good = exported(pk, u);
    refused(good, 200, "the file has 64 particles, the scene's shear.n is 200");
    Configuration tilted = good;
    tilted.box(0, 1) = 0.1 * tilted.box(0, 0);
    refused(tilted, 64, "the box is tilted");
    Configuration foreign = good;
    foreign.types[5] = 3;
    refused(foreign, 64, "particle 5 (0-based, file order) has type 3");
    Configuration other_radius = good;
    other_radius.radii[7] *= 1.01;
    refused(other_radius, 64, "particle 7 (type " + std::to_string(good.types[7]) + ") has radius");
    Configuration heavy = good;
    heavy.densities[2] *= 2;
    refused(heavy, 64, "particle 2 has density 5200");
    Configuration small = good;
    small.box = Mat3::Identity() * 2.0 * m.radius_large;
    refused(small, 64, "below 2.1 times the largest radius");
    Configuration full = good;
    full.box = Mat3::Identity() * 0.5 * good.box(0, 0);
    refused(full, 64, "(phi >= 1)");
}
