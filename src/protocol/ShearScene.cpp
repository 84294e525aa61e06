// Shear protocol: the scene's keys ([shear], its tracer sets and volume keys) read into a ShearScene.
#include <fmt/format.h>

#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/Run.hpp"
#include "edwards/protocol/ShearProtocol.hpp"

namespace edwards {

void read_volume_keys(Scene& s, const std::string& prefix, bool common_default, ShearScene& c) {
    const std::string common_key = prefix + "common_phi", phi_key = prefix + "phi";
    const bool common_given = s.has(common_key);
    c.common_phi = s.get_bool(common_key, common_default);
    if (s.has(phi_key)) {  // the constant-volume stages at this volume fraction, for every replica
        if (common_given && c.common_phi)
            throw InputError(fmt::format("scene file '{}': keys '{}' and '{} = true' both set the volume of the "
                                         "constant-volume stages; give one",
                                         s.source(), phi_key, common_key));
        c.common_phi = false;
        c.base.phi = s.get_double(phi_key, std::nullopt, Range::open(0, 1));
    }
    if ((c.base.phi > 0 || c.common_phi) && !(c.base.equilibration_strain > 0))
        throw InputError(fmt::format("scene file '{}': '{}' or '{}' needs '{}equilibration_strain' > 0 (the "
                                     "volume is ramped in during it)",
                                     s.source(), phi_key, common_key, prefix));
}

ShearScene read_shear_scene(Scene& s) {
    ShearScene c;
    ShearConfig& b = c.base;
    b.material = read_material(s);
    b.seed = static_cast<std::uint64_t>(s.get_int("seed", 1, IntRange::non_negative()));
    c.n = static_cast<std::size_t>(s.get_int("shear.n", 1000, IntRange::between(8, 10'000'000)));
    b.pressure_Pa = 1e6 * s.get_double("shear.pressure_MPa", 10.0, Range::left_open(0, 1e4));
    if (s.get_bool("shear.frictionless", true)) c.models.push_back("frictionless");
    if (s.get_bool("shear.frictional", false)) c.models.push_back("frictional");
    if (c.models.empty())
        throw InputError(fmt::format("scene file '{}': keys 'shear.frictionless' and 'shear.frictional' are both "
                                     "false; at least one model is needed", s.source()));
    b.mu = s.get_double("shear.mu", 0.3, Range::non_negative());
    b.restitution = s.get_double("shear.restitution", 0.5, Range::left_open(0, 1));
    c.inertial_numbers = s.get_double_list("shear.inertial_numbers", std::vector<double>{1e-3}, Range::left_open(0, 1));
    c.quasi_static_max_I = s.get_double("shear.quasi_static_max_I", 1e-2, Range::left_open(0, 1));
    b.dt_fraction = s.get_double("shear.dt_fraction", 0.04, Range::left_open(0, 0.2));
    b.skin = s.get_double("shear.skin", 0.1, Range::left_open(0, 1));
    b.preshear_strain = s.get_double("shear.preshear_strain", 0.5, Range::non_negative());
    b.barostat_time = s.get_double("shear.barostat_contact_times", 200.0, Range::left_open(0, 1e6));
    b.equilibration_strain = s.get_double("shear.equilibration_strain", 0.5, Range::non_negative());
    b.measure_strain = s.get_double("shear.measure_strain", 5.0, Range::left_open(0, 1e6));
    b.samples = static_cast<int>(s.get_int("shear.samples", 2000, IntRange::between(64, 10'000'000)));
    c.replicas = static_cast<int>(s.get_int("shear.replicas", 1, IntRange::between(1, 1000)));
    read_volume_keys(s, "shear.", false, c);
    c.threads = static_cast<int>(s.get_int("shear.threads", 0, IntRange::between(0, 1024)));
    s.mark_execution_only("shear.threads");
    c.energy_bins = static_cast<int>(s.get_int("shear.energy_bins", 50, IntRange::between(2, 100000)));
    b.trajectory_every = static_cast<int>(s.get_int("output.trajectory_every", 0, IntRange::non_negative()));
    b.quench_every = static_cast<int>(s.get_int("shear.quench_every", 0, IntRange::non_negative()));
    b.quench_force_tol = s.get_double("shear.quench_force_tol", 1e-8, Range::left_open(0, 1e-2));
    for (const std::string& name : s.table_keys("shear.tracers")) {
        const std::string k = "shear.tracers." + name;
        TracerSet t;
        t.name = name;
        const std::string sp = s.get_string(k + ".species", "any", {"any", "large", "small"});
        t.species = sp == "large" ? 0 : (sp == "small" ? 1 : -1);
        t.fraction = s.get_double(k + ".fraction", 0.5, Range::left_open(0, 1));
        if (s.has(k + ".ids")) t.ids = s.get_int_list(k + ".ids", std::nullopt, IntRange::non_negative());
        c.tracer_force_over_Pd2.push_back(s.get_double(k + ".force_over_Pd2", 0.05, Range::any()));
        b.tracers.push_back(t);
    }
    if (b.tracers.empty())
        throw InputError(fmt::format("scene file '{}': the shear protocol needs at least one tracer set "
                                     "[shear.tracers.<name>] (species, fraction, force_over_Pd2)", s.source()));
    return c;
}

}  // namespace edwards
