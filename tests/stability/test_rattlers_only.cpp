// The hard case of a box of rattlers only: a dilute configuration in which no particle touches another.
// Every stage that divides by a contact count or a mean contact force (FIRE's residual, contact
// statistics, E_jammed's residual, the quench, the state analysis, the sampler and its descent,
// rescale_to_phi) must give finite values that say "no contacts", not NaN.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "HardCases.hpp"
#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/core/Packing.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/integrate/Fire.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"

using namespace edwards;
using namespace edwards::test;

namespace {

/// 40 spheres at phi = 0.1, centres at least 1.05 (R_i + R_j) apart: no contact anywhere.
Particles dilute(PeriodicBox& box) {
    RandomPackingSpec spec;
    spec.n = 40;
    spec.phi = 0.1;
    spec.min_gap = 1.05;
    spec.seed = 8;
    Particles p;
    box = make_random_packing(spec, p);
    return p;
}

}  // namespace

TEST_CASE("Rattlers only: forces, FIRE, contact statistics and E_jammed are zero and finite") {
    PeriodicBox box(1.0);
    Particles p = dilute(box);
    ForceField<FrictionlessContact, PeriodicBox> ff(frictionless_model(), 0.1);
    ff.update(p, box);
    const ForceTotals t = ff.compute(p, box, 0.0);
    CHECK(t.contacts == 0);
    CHECK(t.energy == 0.0);
    CHECK(t.virial.isZero(0.0));
    CHECK(max_force_norm(p) == 0.0);
    // A mean contact force of 0 / 0 must not reach the residual.
    CHECK(relative_residual(p, t) == 0.0);
    // FIRE: converged at once (nothing to relax), positions untouched.
    const Particles before = p;
    FireParams fp;
    const FireResult fr = fire_minimize(p, box, ff, fp);
    CHECK(fr.converged);
    CHECK(fr.iterations == 0);
    CHECK(fr.residual == 0.0);
    CHECK(p.x == before.x);
    // Contact statistics: every particle a rattler, Z' = 0 (no backbone), not 0 / 0.
    const ContactStatistics cs = contact_statistics(p, ff.list(), 4);
    CHECK(cs.Z == 0.0);
    CHECK(cs.Z_without_rattlers == 0.0);
    CHECK(cs.rattler_fraction == 1.0);
    // E_jammed and its gradient.
    JammedEnergy<PeriodicBox> je(HertzNormal{k_glass.E_star}, 10.0, 0.1);
    je.update(p, box);
    const JammedTotals jt = je.compute(p, 1e-6);
    CHECK(jt.contacts == 0);
    CHECK(jt.jammed_energy == 0.0);
    CHECK(jt.mean_contact_force() == 0.0);
    CHECK(max_force_norm(p) == 0.0);
    const JammedLaplacian lap = je.laplacian(p);
    CHECK(lap.energy == 0.0);
    CHECK(lap.jammed_energy == 0.0);
}

TEST_CASE("Rattlers only: the quench, the state analysis and the sampler say 'no contacts', finitely") {
    PeriodicBox box(1.0);
    const Particles p0 = dilute(box);
    const HertzNormal law{k_glass.E_star};
    Particles p = p0;
    const QuenchResult q = quench_to_balance(p, box, law, QuenchParams{});
    CHECK(q.no_contacts);
    CHECK(q.converged);
    CHECK(q.residual == 0.0);
    const StateAnalysis a = analyse_state(p, box, law, 1e-9);
    std::printf("[measured] rattlers only: quench no_contacts %d, analysis kind %s, rattlers %zu, backbone %zu, "
                "Z' %.3g, P %.3g, residual %.3g\n",
                int(q.no_contacts), to_string(a.kind).c_str(), a.rattlers, a.backbone, a.Z_backbone, a.P, a.residual);
    CHECK(a.kind == StateKind::unjammed);
    CHECK(a.contacts == 0);
    CHECK(a.rattlers == p.size());
    CHECK(a.backbone == 0);
    CHECK(std::isfinite(a.Z_backbone));
    CHECK(std::isfinite(a.residual));
    CHECK(std::isfinite(a.ln_det_H));
    CHECK(a.P == 0.0);
    CHECK(a.E == 0.0);

    // The sampler: U = 0 everywhere, so the particles move freely; every sample is finite (T_conf of
    // 0 / 0 is reported as 0), the time step is bounded by dt_max, and the T_aux = 0 descent ends at
    // once with E_jammed = 0.
    SamplerParams prm;
    prm.dt_max = 0.05;
    prm.sample_interval = 100;
    EdwardsSampler<PeriodicBox> s(p0, box, law, 10.0, 0.1, prm, 3);
    s.thermalize(1e-12);
    const Schedule fixed({1e-6, 1e-12}, {{"sample", 1000, {1e-6, 1e-12}}});
    std::vector<SamplerSample> obs;
    s.run(fixed, obs);
    REQUIRE_FALSE(obs.empty());
    for (const SamplerSample& o : obs) {
        CHECK(std::isfinite(o.T_conf));
        CHECK(std::isfinite(o.T_kin));
        CHECK(std::isfinite(o.residual));
        CHECK(o.E_jammed == 0.0);
        CHECK(o.Z == 0.0);
        CHECK(o.dt > 0);
        CHECK(o.dt <= prm.dt_max);
    }
    const DescentResult d = s.descend(DescentParams{});
    CHECK(d.E_jammed == 0.0);
    CHECK(std::isfinite(d.residual));
    const HessianReport h = s.hessian();
    CHECK(h.dof == 0);
    CHECK_FALSE(h.rigid());
    CHECK(std::isfinite(h.mean_log_lambda));
}

TEST_CASE("Rattlers only: rescale_to_phi far below jamming reports zero pressure and no backbone") {
    const PreparedPacking pk = prepare_one(64, 1e7, false, 2);
    PrepareConfig cfg;
    const PreparedPacking lo = rescale_to_phi(pk, 0.3, cfg);
    const PackingReport& r = lo.report;
    std::printf("[measured] rescaled to phi 0.3: P %.3g, Z %.3g, Z' %.3g, rattlers %.3f, residual %.3g, converged %d\n",
                r.pressure, r.Z, r.Z_without_rattlers, r.rattler_fraction, r.residual, int(r.converged));
    CHECK(r.phi == Approx(0.3).epsilon(1e-12));
    CHECK(r.pressure == 0.0);
    CHECK(r.Z == 0.0);
    CHECK(r.Z_without_rattlers == 0.0);
    CHECK(r.rattler_fraction == 1.0);
    CHECK(std::isfinite(r.residual));
    CHECK(r.energy_per_particle == 0.0);
}
