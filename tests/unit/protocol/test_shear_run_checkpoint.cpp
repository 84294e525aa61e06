// ShearRun's checkpoint: a run stopped at a sample, saved, loaded into a fresh ShearRun and continued is
// bitwise the run continued without interruption (frictionless and frictional, with frames and quenches).
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>

#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Shear.hpp"
#include "support/Packings.hpp"

using namespace edwards;

namespace {

/// 64 grains at I = 1e-2, short pre-shear and transient, several steps per sample (stops fall between
/// list builds and between the steps of a sample), frames and quenches across the stop.
ShearConfig small_shear(bool frictional) {
    ShearConfig c;
    const double P = 10e6 / c.material.shear_modulus;
    c.frictional = frictional;
    c.shear_rate = 1e-2 * std::sqrt(P);
    c.preshear_strain = 0.05;
    c.equilibration_strain = 0.05;
    c.measure_strain = 0.4;
    c.samples = 120;
    c.trajectory_every = 25;
    c.xyz_every = 40;
    c.quench_every = 35;
    TracerSet t;
    t.name = "half";
    t.fraction = 0.5;
    t.force = 0.05 * P;
    c.tracers = {t};
    return c;
}

void check_same(const ShearRecord& a, const ShearRecord& b) {
    REQUIRE(a.t.size() == b.t.size());
    CHECK(a.steps == b.steps);
    CHECK(a.t == b.t);
    CHECK(a.energy == b.energy);
    CHECK(a.pressure == b.pressure);
    CHECK(a.pressure_static == b.pressure_static);
    CHECK(a.shear_stress == b.shear_stress);
    CHECK(a.Z == b.Z);
    CHECK(a.strain == b.strain);
    CHECK(a.stress == b.stress);
    CHECK(a.z == b.z);
    CHECK(a.T_k == b.T_k);
    CHECK(a.frame_step == b.frame_step);
    CHECK(a.frame_x == b.frame_x);
    CHECK(a.frame_v == b.frame_v);
    CHECK(a.frame_box == b.frame_box);
    CHECK(a.frame_image == b.frame_image);
    CHECK(a.xyz_x == b.xyz_x);
    CHECK(a.xyz_step == b.xyz_step);
    CHECK(a.quenched_energy == b.quenched_energy);
    CHECK(a.quenched_sample == b.quenched_sample);
    CHECK(a.quench_iterations == b.quench_iterations);
    CHECK(a.end_x == b.end_x);
    CHECK(a.end_v == b.end_v);
    CHECK(a.end_box == b.end_box);
}

}  // namespace

TEST_CASE("ShearRun saved after k samples and loaded into a fresh ShearRun, then extended, is bitwise the "
          "uninterrupted run") {
    const bool frictional = GENERATE(false, true);
    INFO((frictional ? "frictional (Hertz-Mindlin, contact history)" : "frictionless (damped Hertz)"));
    const PreparedPacking& pk = test::jammed_packing(64, 5);
    const ShearConfig c = small_shear(frictional);

    ShearRun whole(c, pk.particles, pk.box);
    whole.extend(80);

    // Stopped by a request the checkpoint hook (called at every sample boundary but the last) makes at
    // sample 47: the run sees it at the next boundary, sample 48; then saved.
    std::atomic<bool> stop{false};
    RunControl ctl;
    ctl.stop = &stop;
    ShearRun* running = nullptr;
    int checkpoints = 0;
    ctl.checkpoint = [&] {
        ++checkpoints;
        if (running->record().t.size() == 47) stop = true;
    };
    ctl.checkpoint_seconds = 1e-300;
    ShearRun first(c, pk.particles, pk.box, ctl);
    running = &first;
    CHECK(first.samples_due() == 120);
    REQUIRE_FALSE(first.finish(ctl));
    CHECK(first.record().t.size() == 48);
    CHECK(first.samples_due() == 72);
    CHECK(checkpoints == 47);  // at samples 1 ... 47
    ArchiveWriter w("shear-run test");
    first.save(w);

    ArchiveReader r = ArchiveReader::from_bytes(w.sealed(), "shear-run test", "the saved run");
    ShearRun resumed(c, r);
    CHECK(r.at_end());
    CHECK(resumed.samples_due() == 72);
    const RunControl none;
    REQUIRE(resumed.finish(none));
    CHECK(resumed.samples_due() == 0);
    CHECK(resumed.record().t.size() == 120);
    resumed.extend(80);
    check_same(resumed.record(), whole.record());
    // The comparison covers frames, XYZ frames and quenches on both sides of the stop.
    CHECK(whole.record().frame_x.size() == 8);         // samples 0, 25, ..., 175
    CHECK(whole.record().xyz_x.size() == 5);           // samples 0, 40, ..., 160
    CHECK(whole.record().quenched_energy.size() == 6);  // samples 0, 35, ..., 175

    {  // a run saved at the end of a block resumes its extensions bitwise
        ShearRun block(c, pk.particles, pk.box);
        ArchiveWriter w2("shear-run test");
        block.save(w2);
        ArchiveReader r2 = ArchiveReader::from_bytes(w2.sealed(), "shear-run test", "the saved run");
        ShearRun loaded(c, r2);
        CHECK(loaded.samples_due() == 0);
        loaded.extend(30);
        REQUIRE_FALSE(loaded.extend(50, [&] {
            RunControl stopping;
            stopping.stop = &stop;  // still set: stops at the first sample boundary
            return stopping;
        }()));
        CHECK(loaded.record().t.size() == 151);
        CHECK_THROWS_AS(loaded.extend(1, none), std::logic_error);  // the stopped block is finished first
        REQUIRE(loaded.finish(none));
        check_same(loaded.record(), whole.record());
    }
    {  // a state of the other contact model is refused, naming the record
        ShearConfig other = c;
        other.frictional = !frictional;
        ArchiveReader r3 = ArchiveReader::from_bytes(w.sealed(), "shear-run test", "the saved run");
        CHECK_THROWS_WITH(ShearRun(other, r3), Catch::Contains("contact model"));
    }
    {  // a stop request in the pre-shear throws Interrupted
        std::atomic<bool> now{true};
        RunControl early;
        early.stop = &now;
        CHECK_THROWS_AS(ShearRun(c, pk.particles, pk.box, early), Interrupted);
    }
}

TEST_CASE("ShearRun with quenches in the cubic box resumes their schedule (the last offset) bitwise") {
    // quench_unstrained: a copy is quenched at the first sample after each wrap of the Lees-Edwards
    // offset, found by comparing the offset with the last sample's. A run stopped at the sample just
    // before a wrap must resume with that sample's offset, or it misses the wrap's quench.
    const PreparedPacking& pk = test::jammed_packing(64, 5);
    ShearConfig c = small_shear(false);
    c.measure_strain = 2.5;
    c.samples = 100;
    c.quench_unstrained = true;
    c.quench_every = 1;
    ShearRun whole(c, pk.particles, pk.box);
    const std::vector<long>& wraps = whole.record().quenched_sample;  // the first sample after each wrap
    REQUIRE(wraps.size() >= 2);
    for (long q : wraps) {
        if (q < 2) continue;
        // The hook's request when the record holds q - 1 samples is seen at the next boundary: the run
        // stops holding samples 0 .. q - 1, and the resumed run's first sample is q, the wrap's.
        const auto stop_at = static_cast<std::size_t>(q);
        INFO("wrap before sample " << q);
        std::atomic<bool> stop{false};
        RunControl ctl;
        ctl.stop = &stop;
        ShearRun* running = nullptr;
        ctl.checkpoint = [&] {
            if (running->record().t.size() + 1 == stop_at) stop = true;
        };
        ctl.checkpoint_seconds = 1e-300;
        ShearRun first(c, pk.particles, pk.box, ctl);
        running = &first;
        REQUIRE_FALSE(first.finish(ctl));
        REQUIRE(first.record().t.size() == stop_at);
        ArchiveWriter w("shear-run test");
        first.save(w);
        ArchiveReader r = ArchiveReader::from_bytes(w.sealed(), "shear-run test", "the saved run");
        ShearRun resumed(c, r);
        const RunControl none;
        REQUIRE(resumed.finish(none));
        CHECK(resumed.record().quenched_sample == whole.record().quenched_sample);
        check_same(resumed.record(), whole.record());
    }
}
