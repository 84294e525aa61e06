// The shared config readers: a key left out takes the struct's default, and shear and verify read the same keys.
#include <catch2/catch.hpp>

#include <string>

#include "edwards/io/Scene.hpp"
#include "edwards/protocol/AnnealProtocol.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/PrepareProtocol.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/VerifyProtocol.hpp"

using namespace edwards;

namespace {
const char* anneal_tail = R"(
[anneal.trunk]
T_star = 3.4e-2
T_aux = 3e-8
[anneal.trunk.equilibrate]
steps = 1000
[anneal.branches.path1.cool]
steps = 1000
T_star = 3.4e-4
)";

/// Read a scene's config with `read`, then check every key was known.
template <class Read>
auto read_text(const std::string& text, Read read) {
    Scene s = Scene::from_string(text, "readers");
    s.get_string("protocol", std::nullopt);
    auto c = read(s);
    s.finish();
    return c;
}
}  // namespace

TEST_CASE("read_shear_config: every key left out is ShearConfig's default, under any prefix") {
    const ShearConfig d;
    for (const std::string prefix : {"shear.", "verify.shear."}) {
        INFO(prefix);
        const ShearConfig c = read_text("protocol = \"x\"\n", [&](Scene& s) { return read_shear_config(s, prefix); });
        CHECK(c.restitution == d.restitution);
        CHECK(c.dt_fraction == d.dt_fraction);
        CHECK(c.skin == d.skin);
        CHECK(c.preshear_strain == d.preshear_strain);
        CHECK(c.barostat_time == d.barostat_time);
        CHECK(c.equilibration_strain == d.equilibration_strain);
        CHECK(c.measure_strain == d.measure_strain);
        CHECK(c.samples == d.samples);
        CHECK(c.quench_every == d.quench_every);
        CHECK(c.quench_force_tol == d.quench_force_tol);
        CHECK(c.seed == d.seed);
    }
}

TEST_CASE("Shear and verify scenes share the shear keys: verify sets dt_fraction, skin and the barostat time") {
    const std::string keys = "dt_fraction = 0.03\nskin = 0.2\nbarostat_contact_times = 50.0\npreshear_strain = 0.25\n"
                             "quench_force_tol = 1e-7\n";
    const ShearScene sh = read_text("protocol = \"shear\"\n[shear]\nn = 64\n" + keys + "[shear.tracers.half]\n",
                                    read_shear_scene);
    const VerifyScene v = read_text("protocol = \"verify\"\n[verify.shear]\n" + keys, read_verify_scene);
    for (const ShearConfig* c : {&sh.base, &v.shear.base}) {
        CHECK(c->dt_fraction == 0.03);
        CHECK(c->skin == 0.2);
        CHECK(c->barostat_time == 50.0);
        CHECK(c->preshear_strain == 0.25);
        CHECK(c->quench_force_tol == 1e-7);
    }
}

TEST_CASE("The scenes' defaults are their structs': shear's ShearScene, verify's verify_shear_defaults()") {
    const ShearScene sh = read_text("protocol = \"shear\"\n[shear.tracers.half]\n", read_shear_scene);
    const ShearScene sd;
    CHECK(sh.n == sd.n);
    CHECK(sh.inertial_numbers == sd.inertial_numbers);
    CHECK(sh.replicas == sd.replicas);
    CHECK(sh.common_phi == sd.common_phi);
    CHECK(sh.base.preshear_strain == ShearConfig{}.preshear_strain);
    const VerifyScene v = read_text("protocol = \"verify\"\n", read_verify_scene);
    const ShearScene vd = verify_shear_defaults();
    CHECK(v.shear.n == vd.n);
    CHECK(v.shear.inertial_numbers == vd.inertial_numbers);
    CHECK(v.shear.replicas == vd.replicas);
    CHECK(v.shear.common_phi == vd.common_phi);
    CHECK(v.shear.base.measure_strain == vd.base.measure_strain);
    CHECK(v.shear.base.samples == vd.base.samples);
    CHECK(v.shear.base.preshear_strain == ShearConfig{}.preshear_strain);  // one default for both scenes
    CHECK(v.shear.tracer_force_over_Pd2 == vd.tracer_force_over_Pd2);
    CHECK(v.anneal.prepare.n == vd.n);
}

TEST_CASE("prepare.n has one default, PrepareConfig's, in the prepare and the anneal scenes") {
    const PrepareConfig d;
    const PrepareScene p = read_text("protocol = \"prepare\"\n", read_prepare_scene);
    CHECK(p.base.n == d.n);
    CHECK(p.base.small_fraction == d.small_fraction);
    CHECK(p.base.force_tol == d.force_tol);
    CHECK(p.base.pressures_Pa == d.pressures_Pa);
    CHECK(p.base.route == d.route);
    CHECK(p.replicas == PrepareScene{}.replicas);
    const AnnealScene a = read_text(std::string("protocol = \"anneal\"\n") + anneal_tail, read_anneal_scene);
    CHECK(a.config.prepare.n == d.n);
    CHECK(a.config.prepare.phi_start == d.phi_start);
    CHECK(a.config.prepare.pressure_tol == d.pressure_tol);
    CHECK(a.config.prepare.skin == d.skin);
}

TEST_CASE("prepare.n: the anneal's range stops at 1e5 grains (dense Hessians), the prepare's at 1e7") {
    CHECK_NOTHROW(read_text("protocol = \"prepare\"\n[prepare]\nn = 200000\n", read_prepare_scene));
    CHECK_THROWS_WITH(read_text(std::string("protocol = \"anneal\"\n[prepare]\nn = 200000\n") + anneal_tail,
                                read_anneal_scene),
                      Catch::Contains("prepare.n") && Catch::Contains("200000"));
}
