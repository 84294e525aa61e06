// Sampler checkpoints: save mid-path, load into a fresh sampler, continue: bitwise the uninterrupted run.
#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"
#include "support/Packings.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;

namespace {

const ReducedElastic elastic(0.2);
const HertzNormal hertz{elastic.E_star};

const PreparedPacking& packing24() { return test::jammed_packing(24, 11); }

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

EdwardsSampler<PeriodicBox> make_sampler(std::uint64_t seed) {
    const double c = 0.01 * jammed_energy_constant(10e6 / Material{}.shear_modulus, elastic.E_star);
    SamplerParams prm;
    prm.friction = 0.05;
    prm.sample_interval = 37;
    prm.dt_interval = 50;  // several dt re-estimates (warm-started power iteration) on either side of the cut
    return EdwardsSampler<PeriodicBox>(packing24().particles, packing24().box, hertz, c, 0.2, prm, seed);
}

}  // namespace

TEST_CASE("EdwardsSampler: a run saved at a stop and resumed is bitwise the uninterrupted run") {
    // A hot start (the particles rearrange, so the neighbour list is rebuilt) cooled logarithmically.
    const Schedule path({1e-3, 1e-6}, {{"cool", 3000, {1e-5, 1e-9}}});
    test::ScratchDir dir("sampler_ckpt");

    auto reference = make_sampler(42);
    reference.thermalize(1e-6);
    std::vector<SamplerSample> ref_series;
    reference.run(path, ref_series);

    auto first = make_sampler(42);
    first.thermalize(1e-6);
    first.start_path();
    std::vector<SamplerSample> series;
    std::atomic<bool> stop{false};
    RunControl ctl;
    ctl.stop = &stop;
    // The checkpoint hook fires at steps that are multiples of 64; the cut then falls between samples
    // (every 37 steps), where the previous-sample positions differ from the current ones.
    ctl.checkpoint_seconds = 1e-9;
    ctl.checkpoint = [&] {
        if (first.cursor().step >= 1200) stop = true;  // the run returns after this step
    };
    auto progress = [](long) {};
    REQUIRE_FALSE(first.advance(path, series, progress, ctl));
    const long stopped_at = first.cursor().step;
    REQUIRE(stopped_at % 64 == 1);  // one step after the hook's step (the stop is checked before the hook)
    REQUIRE(stopped_at % 37 != 0);  // not a sample step
    REQUIRE(first.energy().list().builds() > 1);
    ArchiveWriter w("test");
    first.save(w);
    w.save(dir.path / "s.ckpt");

    auto second = make_sampler(999);  // another seed: the archive must restore the noise stream
    ArchiveReader r(dir.path / "s.ckpt", "test");
    second.load(r);
    CHECK(r.at_end());
    CHECK(second.cursor().step == stopped_at);
    REQUIRE(second.advance(path, series));

    CHECK(same_bits(second.particles().x, reference.particles().x));
    CHECK(same_bits(second.particles().v, reference.particles().v));
    CHECK(second.time() == reference.time());
    CHECK(second.time_step() == reference.time_step());
    REQUIRE(series.size() == ref_series.size());
    for (std::size_t k = 0; k < series.size(); ++k) {
        INFO("sample " << k);
        CHECK(series[k].step == ref_series[k].step);
        CHECK(series[k].E == ref_series[k].E);
        CHECK(series[k].E_jammed == ref_series[k].E_jammed);
        CHECK(series[k].moving_fraction == ref_series[k].moving_fraction);
        CHECK(series[k].dt == ref_series[k].dt);
    }
}

TEST_CASE("EdwardsSampler: a state without contacts moves freely with dt = dt_max (and stops without one)") {
    Particles p;
    p.add(Vec3(0.5, 0.5, 0.5), 0.5, 1.0, 0);
    p.add(Vec3(2.5, 2.5, 2.5), 0.5, 1.0, 0);  // far apart in a box of 5: U = 0, omega_max = 0
    SamplerParams prm;
    prm.friction = 0.1;
    prm.sample_interval = 10;
    prm.dt_max = 0.05;
    EdwardsSampler<PeriodicBox> s(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3);
    s.thermalize(1e-6);
    const Schedule path({1e-3, 1e-6}, {{"free", 100, {1e-3, 1e-6}}});
    std::vector<SamplerSample> out;
    REQUIRE_NOTHROW(s.run(path, out));
    CHECK(s.time_step() == 0.05);
    CHECK(out.back().Z == 0);
    CHECK((s.particles().x[0] - Vec3(0.5, 0.5, 0.5)).norm() > 0);
    const HessianReport h = s.hessian();  // balanced (F = 0) but not jammed: no backbone at all
    CHECK(h.dof == 0);
    CHECK(h.rattlers == 2);
    CHECK_FALSE(h.rigid());
    prm.dt_max = std::numeric_limits<double>::infinity();
    EdwardsSampler<PeriodicBox> t(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3);
    CHECK_THROWS_WITH(t.run(path, out), Catch::Contains("no contacts"));
}

TEST_CASE("EdwardsSampler: SamplerParams::overlap_limit holds from the first force pass") {
    // Two unit spheres (R = 0.5) 0.7 apart: delta = 0.3 = 0.6 R, beyond the default limit 0.5 R. The
    // exchange sampler's balanced starts can be like this at phi = 0.80, and its limit is infinite.
    Particles p;
    p.add(Vec3(1.0, 1.0, 1.0), 0.5, 1.0, 0);
    p.add(Vec3(1.7, 1.0, 1.0), 0.5, 1.0, 0);
    SamplerParams prm;
    CHECK_THROWS_AS(EdwardsSampler<PeriodicBox>(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3), PhysicsError);
    prm.overlap_limit = 0.61;
    CHECK_NOTHROW(EdwardsSampler<PeriodicBox>(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3));
    prm.overlap_limit = std::numeric_limits<double>::infinity();
    EdwardsSampler<PeriodicBox> s(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3);
    s.thermalize(1e-6);
    std::vector<SamplerSample> out;
    CHECK_NOTHROW(s.run(Schedule({1e-3, 1e-6}, {{"hold", 50, {1e-3, 1e-6}}}), out));
    prm.overlap_limit = 0;
    CHECK_THROWS_WITH(EdwardsSampler<PeriodicBox>(p, PeriodicBox(5.0), hertz, 1.0, 0.2, prm, 3),
                      Catch::Contains("overlap_limit"));
}
