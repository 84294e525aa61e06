// The hard case of a long Lees-Edwards strain: the maintained neighbour list gives the forces of a fresh
// one at a strain of 1e3 reached step by step, and on to 1e4 and beyond (strains set directly, then
// stepped): the offset is kept modulo Lx, so nothing may depend on how large the strain is.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "HardCases.hpp"

using namespace edwards;
using namespace edwards::test;

// ---------------------------------------------------------------- (d) long Lees-Edwards strain

TEST_CASE("Lees-Edwards strain to 1e3 and 1e4: forces from the maintained list equal those from a fresh list") {
    const PreparedPacking pk = prepare_one(64, 1e7, false, 7);
    const Vec3 L = pk.box.lengths();
    LeesEdwardsBox box(L, 0.0);
    Particles p = pk.particles;

    // Affine motion only: after a strain of order 1 the packing is a strongly overlapping
    // arrangement; that is fine for bookkeeping, so the overlap limit is lifted.
    const double no_limit = std::numeric_limits<double>::max();
    ForceField<FrictionlessContact, LeesEdwardsBox> kept(frictionless_model(), 0.1);
    kept.set_overlap_limit(no_limit);
    ForceField<FrictionlessContact, LeesEdwardsBox> fresh(frictionless_model(), 0.1);
    fresh.set_overlap_limit(no_limit);

    const double d_gamma = 0.01;
    const long steps = 100000;  // strain 1e3
    const double dt = 1.0;
    box.set_shear_rate(d_gamma / dt);

    double worst_rel = 0, worst_energy_rel = 0;
    long compared = 0, compared_after_wrap = 0, contact_mismatch = 0;
    auto compare = [&](bool after_wrap) {
        const ForceTotals a = kept.compute(p, box, 0.0);
        Particles q = p;
        fresh.list().invalidate();
        fresh.update(q, box);
        const ForceTotals b = fresh.compute(q, box, 0.0);
        const double scale = std::max(max_force_norm(q), std::numeric_limits<double>::min());
        double dev = 0;
        for (std::size_t i = 0; i < p.size(); ++i) dev = std::max(dev, (p.f[i] - q.f[i]).norm());
        worst_rel = std::max(worst_rel, dev / scale);
        worst_energy_rel =
            std::max(worst_energy_rel, std::abs(a.energy - b.energy) / std::max(b.energy, 1e-300));
        if (a.contacts != b.contacts) ++contact_mismatch;
        ++compared;
        if (after_wrap) ++compared_after_wrap;
    };

    kept.update(p, box);
    compare(false);
    int since_wrap = 100;  // steps since the offset last wrapped
    for (long s = 1; s <= steps; ++s) {
        const double old_offset = box.offset();
        if (s <= steps / 2) {
            box.advance(dt);
        } else {
            box.set_strain(static_cast<double>(s) * d_gamma);  // the second half by set_strain
        }
        for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += d_gamma * p.x[i].y();
        kept.update(p, box);
        if (box.offset() < old_offset)
            since_wrap = 0;
        else
            ++since_wrap;
        const bool just_wrapped = since_wrap <= 2;
        if (just_wrapped || s % 500 == 0)
            compare(just_wrapped);
        else
            kept.compute(p, box, 0.0);
    }
    // Also strains set directly just past a wrap (offset a few ulps above 0), up to 1e4 Lx / Ly.
    for (double k : {1.0, 10.0, 999.0, 1000.0, 9999.0, 10000.0}) {
        const double gamma = k * L.x() / L.y();
        for (double eps : {1e-12, 1e-9, 1e-3}) {
            const double before = box.strain();
            box.set_strain(gamma + eps);
            for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += (box.strain() - before) * p.x[i].y();
            kept.update(p, box);
            compare(true);
        }
    }
    // From a strain of 1e4 on, 5000 more steps (strain 1e4 + 50) by advance(), compared every 100
    // steps and just after each wrap: at 1e4 an offset kept unwrapped (1e4 Lx) would carry 1e4 times the
    // rounding, ~1e-12 Lx, and the comparison below would see it in the forces at ~1e-10.
    const double big = 1e4;
    {
        const double before = box.strain();
        box.set_strain(big);
        for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += (box.strain() - before) * p.x[i].y();
        kept.update(p, box);
        compare(false);
        since_wrap = 100;
        for (long s = 1; s <= 5000; ++s) {
            const double old_offset = box.offset();
            box.advance(dt);
            for (std::size_t i = 0; i < p.size(); ++i) p.x[i].x() += d_gamma * p.x[i].y();
            kept.update(p, box);
            since_wrap = box.offset() < old_offset ? 0 : since_wrap + 1;
            if (since_wrap <= 2 || s % 100 == 0)
                compare(since_wrap <= 2);
            else
                kept.compute(p, box, 0.0);
        }
    }
    std::printf(
        "[measured] Lees-Edwards to strain %.6g (offset %.6g of Lx = %.6g): %ld comparisons (%ld just past a "
        "wrap), max |F_kept - F_fresh| / max |F| = %.3e, max energy rel. diff = %.3e, contact-count "
        "mismatches %ld, list builds %zu\n",
        box.strain(), box.offset(), L.x(), compared, compared_after_wrap, worst_rel, worst_energy_rel,
        contact_mismatch, kept.list().builds());
    CHECK(box.strain() > big);
    // The offset is the strain's modulo Lx, as if set directly: to the rounding of the 5000 additions
    // to the unwrapped strain at 1e4 (half an ulp, 9e-13, each) times Ly; a drift of the offset
    // (e.g. a wrap that lost or added Lx) is of order Lx.
    const double wrapped = std::fmod(box.strain() * L.y(), L.x());
    const double gap = std::abs(box.offset() - wrapped);
    CHECK(std::min(gap, L.x() - gap) < 5000 * 1e-12 * L.y());
    CHECK(compared_after_wrap > 100);
    CHECK(contact_mismatch == 0);
    CHECK(worst_rel < 1e-12);
    CHECK(worst_energy_rel < 1e-12);
}
