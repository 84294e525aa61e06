// Scene readers of the shared config structs (Material, PrepareConfig, ShearConfig), defaults from the structs.
#include "edwards/protocol/ConfigReaders.hpp"

#include "edwards/analysis/Response.hpp"

#include <cstdint>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/PackingFile.hpp"

namespace edwards {

namespace {
std::uint64_t read_seed(Scene& s, std::uint64_t def) {
    return static_cast<std::uint64_t>(s.get_int("seed", static_cast<std::int64_t>(def), IntRange::non_negative()));
}
}  // namespace

EnumerationConfig read_small_system(Scene& s, const Material& material) {
    EnumerationConfig e;
    e.radius_ratio = material.radius_ratio;
    e.poisson_ratio = material.poisson_ratio;
    e.seed = static_cast<std::uint64_t>(s.get_int("seed", 1, IntRange::non_negative()));
    return e;
}

std::size_t read_dense_n(Scene& s, const std::string& key, std::int64_t fallback, const std::string& why) {
    const auto n = s.get_int(key, fallback, IntRange::at_least(2));
    if (n > static_cast<std::int64_t>(enumeration_dense_limit))
        throw InputError(fmt::format("scene file '{}': key '{}' must be in [2, {}] ({}), got {}", s.source(), key,
                                     enumeration_dense_limit, why, n));
    return static_cast<std::size_t>(n);
}

std::vector<double> read_ascending_list(Scene& s, const std::string& key, std::size_t min_size) {
    const auto v = s.get_double_list(key, std::nullopt, Range::positive(), min_size);
    for (std::size_t m = 1; m < v.size(); ++m)
        if (!(v[m] > v[m - 1]))
            throw InputError(fmt::format("scene file '{}': key '{}' must be strictly ascending, got {} after {}",
                                         s.source(), key, v[m], v[m - 1]));
    return v;
}

Material read_material(Scene& s) {
    Material m;
    m.shear_modulus = s.get_double("material.shear_modulus", m.shear_modulus, Range::positive());
    m.poisson_ratio = s.get_double("material.poisson_ratio", m.poisson_ratio, Range::open(-1, 0.5));
    m.density = s.get_double("material.density", m.density, Range::positive());
    m.radius_large = s.get_double("material.radius_large", m.radius_large, Range::positive());
    m.radius_ratio = s.get_double("material.radius_ratio", m.radius_ratio, Range::left_open(0, 1));
    return m;
}

PrepareConfig read_prepare_config(Scene& s, std::size_t n_max, PrepareConfig c) {
    c.material = read_material(s);
    c.seed = read_seed(s, c.seed);
    c.n = static_cast<std::size_t>(s.get_int("prepare.n", static_cast<std::int64_t>(c.n),
                                             IntRange::between(2, static_cast<std::int64_t>(n_max))));
    c.small_fraction = s.get_double("prepare.small_fraction", c.small_fraction, Range::closed(0, 1));
    c.phi_start = s.get_double("prepare.phi_start", c.phi_start, Range::open(0, 0.45));
    c.pressure_tol = s.get_double("prepare.pressure_tol", c.pressure_tol, Range::left_open(0, 1e-3));
    c.force_tol = s.get_double("prepare.force_tol", c.force_tol, Range::left_open(0, 1e-2));
    c.skin = s.get_double("prepare.skin", c.skin, Range::left_open(0, 1));
    if (s.has("prepare.from")) {
        c.from = s.get_string("prepare.from", std::nullopt);
        read_packing_file(c.from, c.material, c.n, "prepare.n");  // every problem now, before any work
    }
    return c;
}

ShearConfig read_shear_config(Scene& s, const std::string& prefix, ShearConfig c) {
    c.material = read_material(s);
    c.seed = read_seed(s, c.seed);
    c.restitution = s.get_double(prefix + "restitution", c.restitution, Range::left_open(0, 1));
    c.dt_fraction = s.get_double(prefix + "dt_fraction", c.dt_fraction, Range::left_open(0, 0.2));
    // dt is a fraction of the large spheres' Hertz contact time at the pressure; two small spheres'
    // is radius_ratio times it (t_c ~ sqrt(m / k_n) ~ R at a given pressure), so the bound 0.2 holds
    // for them too only if dt_fraction <= 0.2 radius_ratio (at a size ratio of 10 the default 0.04
    // is 0.4 of their contact time, and a packing of small spheres blows up).
    if (c.dt_fraction > 0.2 * c.material.radius_ratio)
        throw InputError(fmt::format(
            "scene file '{}': key '{}dt_fraction' = {} is {:.3g} of the contact time of two small spheres (which is "
            "material.radius_ratio = {} times the large spheres'); allowed (0, 0.2] of it: {}dt_fraction <= {:.6g}",
            s.source(), prefix, c.dt_fraction, c.dt_fraction / c.material.radius_ratio, c.material.radius_ratio,
            prefix, 0.2 * c.material.radius_ratio));
    c.skin = s.get_double(prefix + "skin", c.skin, Range::left_open(0, 1));
    c.preshear_strain = s.get_double(prefix + "preshear_strain", c.preshear_strain, Range::non_negative());
    c.barostat_time = s.get_double(prefix + "barostat_contact_times", c.barostat_time, Range::left_open(0, 1e6));
    c.equilibration_strain = s.get_double(prefix + "equilibration_strain", c.equilibration_strain, Range::non_negative());
    c.measure_strain = s.get_double(prefix + "measure_strain", c.measure_strain, Range::left_open(0, 1e6));
    // The response estimator's automatic lag choice (the shear uses its default lag fraction)
    // needs this many samples per tracer; fewer would fail only after the whole shear.
    const auto min_samples = static_cast<std::int64_t>(ResponseOptions{}.min_samples());
    c.samples = static_cast<int>(s.get_int(prefix + "samples", c.samples, IntRange::between(min_samples, 10'000'000)));
    c.quench_every = static_cast<int>(s.get_int(prefix + "quench_every", c.quench_every, IntRange::non_negative()));
    c.quench_unstrained = s.get_string(prefix + "quench_box", c.quench_unstrained ? "cubic" : "sheared",
                                       {"sheared", "cubic"}) == "cubic";
    c.quench_force_tol = s.get_double(prefix + "quench_force_tol", c.quench_force_tol, Range::left_open(0, 1e-2));
    if (s.has("prepare.from")) {
        // verify anneals a packing of its own (VerifyScene builds its AnnealConfig): a file would start
        // only the shear stage, so it is refused there until verify passes it on to the anneal too.
        if (prefix != "shear.")
            throw InputError(fmt::format("scene file '{}': key 'prepare.from' is read by the prepare, shear and "
                                         "anneal protocols, not yet by {}", s.source(), prefix.substr(0, prefix.find('.'))));
        c.from = s.get_string("prepare.from", std::nullopt);  // checked by read_shear_scene, which knows N
    }
    return c;
}

}  // namespace edwards
