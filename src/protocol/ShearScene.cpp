// Shear protocol: the scene's keys ([shear], its tracer sets and volume keys) read into a ShearScene.
#include <fmt/format.h>

#include <cstdint>
#include <string>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/PackingFile.hpp"
#include "edwards/protocol/ShearProtocol.hpp"

namespace edwards {

void read_volume_keys(Scene& s, const std::string& prefix, ShearScene& c) {
    const std::string common_key = prefix + "common_phi", phi_key = prefix + "phi";
    const bool common_given = s.has(common_key);
    c.common_phi = s.get_bool(common_key, c.common_phi);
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

void read_target_keys(Scene& s, ShearScene& c) {
    ShearTarget& t = c.target;
    if (s.has("shear.target_rel_error"))
        t.rel_error_T_eff = s.get_double("shear.target_rel_error", std::nullopt, Range::open(0, 1));
    if (s.has("shear.target_rel_error_E"))
        t.rel_error_E = s.get_double("shear.target_rel_error_E", std::nullopt, Range::open(0, 1));
    if (!t.active()) {
        for (const char* k : {"shear.max_measure_strain", "shear.max_wall_seconds"})
            if (s.has(k))
                throw InputError(fmt::format("scene file '{}': key '{}' is the budget of a target error; it needs "
                                             "'shear.target_rel_error' or 'shear.target_rel_error_E' in (0, 1)",
                                             s.source(), k));
        return;
    }
    // Default budget: ten times the first measurement (the error can fall by about sqrt(10)).
    t.max_measure_strain = s.get_double("shear.max_measure_strain", 10 * c.base.measure_strain,
                                        Range::at_least(c.base.measure_strain));
    if (s.has("shear.max_wall_seconds"))
        t.max_wall_seconds = s.get_double("shear.max_wall_seconds", std::nullopt, Range::positive());
}

ShearScene read_shear_scene(Scene& s) {
    ShearScene c;
    ShearConfig& b = c.base;
    b = read_shear_config(s, "shear.", b);
    c.n = static_cast<std::size_t>(
        s.get_int("shear.n", static_cast<std::int64_t>(c.n), IntRange::between(6, 10'000'000)));
    b.pressure_Pa = 1e6 * s.get_double("shear.pressure_MPa", b.pressure_Pa / 1e6, Range::left_open(0, 1e4));
    if (s.get_bool("shear.frictionless", true)) c.models.push_back("frictionless");
    if (s.get_bool("shear.frictional", false)) c.models.push_back("frictional");
    if (c.models.empty())
        throw InputError(fmt::format("scene file '{}': keys 'shear.frictionless' and 'shear.frictional' are both "
                                     "false; at least one model is needed", s.source()));
    b.mu = s.get_double("shear.mu", b.mu, Range::non_negative());
    c.inertial_numbers = s.get_double_list("shear.inertial_numbers", c.inertial_numbers, Range::left_open(0, 1));
    if (s.has("shear.rate_pressure_MPa"))  // read only when given: scenes without it resolve as before
        c.rate_pressure_Pa = 1e6 * s.get_double("shear.rate_pressure_MPa", std::nullopt, Range::left_open(0, 1e4));
    c.quasi_static_max_I = s.get_double("shear.quasi_static_max_I", c.quasi_static_max_I, Range::left_open(0, 1));
    c.replicas = static_cast<int>(s.get_int("shear.replicas", c.replicas, IntRange::between(1, 1000)));
    if (!b.from.empty()) {
        read_packing_file(b.from, b.material, c.n, "shear.n");  // every problem now, before any work
        if (c.replicas > 1)
            throw InputError(fmt::format("scene file '{}': key 'shear.replicas' must be 1 with prepare.from (one "
                                         "packing: the replicas would be copies of one run), got {}",
                                         s.source(), c.replicas));
    }
    read_volume_keys(s, "shear.", c);
    read_target_keys(s, c);
    c.threads = static_cast<int>(s.get_int("shear.threads", c.threads, IntRange::between(0, 1024)));
    s.mark_execution_only("shear.threads");
    if (s.has("shear.checkpoint_seconds")) {  // read only when given: scenes without it resolve as before
        c.checkpoint_seconds = s.get_double("shear.checkpoint_seconds", std::nullopt, Range::positive());
        s.mark_execution_only("shear.checkpoint_seconds");
    }
    c.energy_bins = static_cast<int>(s.get_int("shear.energy_bins", c.energy_bins, IntRange::between(2, 100000)));
    b.trajectory_every =
        static_cast<int>(s.get_int("output.trajectory_every", b.trajectory_every, IntRange::non_negative()));
    if (s.has("output.xyz_every"))  // read only when given: scenes without it resolve as before
        b.xyz_every = static_cast<int>(s.get_int("output.xyz_every", std::nullopt, IntRange::non_negative()));
    if (s.has("shear.z_series"))  // read only when given: scenes without it resolve as before
        b.z_tracers_only = s.get_string("shear.z_series", std::nullopt, {"all", "tracers"}) == "tracers";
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
