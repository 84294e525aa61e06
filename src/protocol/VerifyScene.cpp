// Verification protocol: the scene's keys ([verify], its shear stage, anneal path and search) read into a VerifyScene.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/VerifyProtocol.hpp"

namespace edwards {

ShearScene verify_shear_defaults() {
    ShearScene sh;
    sh.n = 200;
    sh.models = {"frictionless"};  // only the frictionless system is conservative, so only it can be annealed
    sh.inertial_numbers = {1e-2};
    sh.replicas = 2;
    sh.common_phi = true;  // one volume for the shear and the anneal
    sh.base.measure_strain = 20.0;
    sh.base.samples = 4000;
    for (const char* sp : {"large", "small"}) {
        TracerSet t;
        t.name = sp;
        t.species = std::string(sp) == "large" ? 0 : 1;
        t.fraction = 0.5;
        sh.base.tracers.push_back(t);
        sh.tracer_force_over_Pd2.push_back(0.05);
    }
    return sh;
}

namespace {

void read_verify_shear(Scene& s, VerifyScene& c) {
    ShearScene& sh = c.shear;
    ShearConfig& b = sh.base;
    b = read_shear_config(s, "verify.shear.", b);
    sh.n = static_cast<std::size_t>(
        s.get_int("verify.n", static_cast<std::int64_t>(sh.n), IntRange::between(6, 100000)));
    b.pressure_Pa = 1e6 * s.get_double("verify.pressure_MPa", b.pressure_Pa / 1e6, Range::left_open(0, 1e4));
    sh.inertial_numbers = {
        s.get_double("verify.shear.inertial_number", sh.inertial_numbers.front(), Range::left_open(0, 1))};
    sh.quasi_static_max_I =
        s.get_double("verify.shear.quasi_static_max_I", sh.quasi_static_max_I, Range::left_open(0, 1));
    sh.replicas = static_cast<int>(s.get_int("verify.shear.replicas", sh.replicas, IntRange::between(1, 1000)));
    read_volume_keys(s, "verify.shear.", sh);
    const double F =
        s.get_double("verify.shear.force_over_Pd2", sh.tracer_force_over_Pd2.front(), Range::positive());
    for (double& f : sh.tracer_force_over_Pd2) f = F;
    c.target = s.get_string("verify.target", c.target, {"sheared", "quenched"});
}

void read_search_range(Scene& s, VerifyScene& c) {
    c.search_min_over_T_eff =
        s.get_double("verify.search.min_over_T_eff", c.search_min_over_T_eff, Range::positive());
    c.search_max_over_T_eff =
        s.get_double("verify.search.max_over_T_eff", c.search_max_over_T_eff, Range::positive());
    if (!(c.search_max_over_T_eff > c.search_min_over_T_eff))
        throw InputError(fmt::format("scene file '{}': key 'verify.search.max_over_T_eff' must exceed "
                                     "'verify.search.min_over_T_eff'", s.source()));
}

void read_verify_anneal(Scene& s, VerifyScene& c) {
    const ShearConfig& b = c.shear.base;
    c.anneal_at_shear_phi = s.get_bool("verify.anneal.at_shear_phi", c.anneal_at_shear_phi);
    AnnealConfig& a = c.anneal;
    a.prepare.material = b.material;
    a.prepare.n = c.shear.n;
    a.prepare.pressures_Pa = {b.pressure_Pa};
    a.prepare.seed = b.seed;  // the packing of the first shear replica: one system
    a.energy_unit = EnergyUnit::G_d3;
    a.replicas = static_cast<int>(s.get_int("verify.anneal.replicas", 4, IntRange::between(2, 1000)));
    a.friction_per_contact_time = s.get_double("verify.anneal.friction", 0.5, Range::positive());
    a.c_factor = s.get_double("verify.anneal.c_factor", 1.0, Range::positive());
    c.steps_scale = s.get_double("verify.anneal.steps_scale", c.steps_scale, Range::left_open(0, 100));
    auto steps = [&](const std::string& key) {
        const auto n = s.get_int(key, 40'000'000, IntRange::positive());
        return std::max<long>(1, std::lround(double(n) * c.steps_scale));
    };
    c.equilibrate_steps = steps("verify.anneal.equilibrate_steps");
    c.anneal_steps = steps("verify.anneal.anneal_steps");
    c.cool_steps = steps("verify.anneal.cool_steps");
    c.A_over_T_eff = s.get_double("verify.anneal.A_over_T_eff", c.A_over_T_eff, Range::positive());
    c.B_over_T_eff = s.get_double("verify.anneal.B_over_T_eff", c.B_over_T_eff, Range::positive());
    c.T_aux_over_T_star = s.get_double("verify.anneal.T_aux_over_T_star", c.T_aux_over_T_star, Range::positive());
    c.final_T_aux_factor =
        s.get_double("verify.anneal.final_T_aux_factor", c.final_T_aux_factor, Range::left_open(0, 1));
    const long samples = s.get_int("verify.anneal.samples_per_leg", 100, IntRange::positive());
    a.sampler.sample_interval = std::max<long>(1, std::min({c.equilibrate_steps, c.anneal_steps, c.cool_steps}) / samples);
    read_search_range(s, c);
    c.max_evaluations =
        static_cast<int>(s.get_int("verify.search.max_evaluations", c.max_evaluations, IntRange::between(3, 1000)));
    c.resolution = s.get_double("verify.search.resolution", c.resolution, Range::positive());
}

/// measure = "count" or "exchange": the small system of the shear (n, phi, material, seed) in the
/// cubic box, counted (verify.count) or sampled (verify.exchange, with an optional reference count).
void read_verify_states(Scene& s, VerifyScene& c) {
    const ShearScene& sh = c.shear;
    if (!(sh.base.phi > 0))
        throw InputError(fmt::format("scene file '{}': verify.measure = \"{}\" needs key 'verify.shear.phi' (the "
                                     "states are counted in the cubic box at the shear's volume fraction)",
                                     s.source(), c.measure));
    if (!sh.base.quench_unstrained)
        throw InputError(fmt::format("scene file '{}': key 'verify.shear.quench_box' must be \"cubic\" with "
                                     "verify.measure = \"{}\" (the states are counted in the cubic box)",
                                     s.source(), c.measure));
    const double passages = double(sh.replicas) * std::floor(sh.base.measure_strain);
    if (c.target == "quenched" && passages < 8)
        throw InputError(fmt::format("scene file '{}': verify.shear.replicas x floor(verify.shear.measure_strain) "
                                     "= {:g} must be at least 8: the copies are quenched once per strain unit and "
                                     "the target's blocking error needs 8 of them",
                                     s.source(), passages));
    if (sh.n > enumeration_dense_limit)
        throw InputError(fmt::format("scene file '{}': key 'verify.n' must be in [6, {}] with verify.measure = "
                                     "\"{}\" (the dense-Hessian limit of the state analysis), got {}",
                                     s.source(), enumeration_dense_limit, c.measure, sh.n));
    ExchangeScene& x = c.states;
    x.material = sh.base.material;
    EnumerationConfig& e = x.system;
    e.n = sh.n;
    e.phi = sh.base.phi;
    e.radius_ratio = x.material.radius_ratio;
    e.poisson_ratio = x.material.poisson_ratio;
    e.seed = sh.base.seed;
    if (c.measure == "count") {
        e.quenches = static_cast<std::size_t>(s.get_int("verify.count.quenches", 20000, IntRange::between(1, 100000000)));
        e.threads = static_cast<int>(s.get_int("verify.count.threads", 0, IntRange::between(0, 1024)));
        s.mark_execution_only("verify.count.threads");
        c.count_bootstrap =
            static_cast<std::size_t>(s.get_int("verify.count.bootstrap", 200, IntRange::between(2, 100000)));
        read_search_range(s, c);
        return;
    }
    c.T_star_over_T_eff = read_ascending_list(s, "verify.exchange.T_star_over_T_eff", 2);
    read_exchange_keys(s, "verify.exchange.", x);
}

}  // namespace

VerifyScene read_verify_scene(Scene& s) {
    VerifyScene c;
    c.measure = s.get_string("verify.measure", c.measure, {"anneal", "count", "exchange"});
    // The count and the sampler work in the cubic box: the sheared states are quenched in it too.
    if (c.measure != "anneal") c.shear.base.quench_unstrained = true;
    read_verify_shear(s, c);
    if (c.target == "quenched" && c.shear.base.quench_every == 0)
        throw InputError(fmt::format("scene file '{}': verify.target = \"quenched\" needs verify.shear.quench_every "
                                     "> 0 (samples between quenches of the sheared state)",
                                     s.source()));
    if (c.measure == "anneal")
        read_verify_anneal(s, c);
    else
        read_verify_states(s, c);
    return c;
}

}  // namespace edwards
