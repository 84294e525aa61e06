// Scene readers of the config structs that several protocols share: each key read once, its default the struct's.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/protocol/Prepare.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards {

class Scene;

/// The [material] block of a scene (SI), defaults as in Material.
Material read_material(Scene& scene);

/// The small system's fields that come from [material] and the top-level `seed` (radius ratio,
/// Poisson ratio, seed), the rest default: the common start of the enumerate, exchange and entropy
/// scenes.
EnumerationConfig read_small_system(Scene& scene, const Material& material);

/// A small system's sphere count under `key` (default `fallback`), in [2, enumeration_dense_limit];
/// InputError naming the file, the key, the range and `why` the limit applies otherwise.
std::size_t read_dense_n(Scene& scene, const std::string& key, std::int64_t fallback, const std::string& why);

/// A required list of positive, strictly ascending numbers (at least `min_size` of them) under `key`
/// (T* columns, say); InputError naming the file, the key and the offending pair otherwise.
std::vector<double> read_ascending_list(Scene& scene, const std::string& key, std::size_t min_size);

/// The packing keys that prepare and anneal share, under [prepare]: n (in [2, n_max]; n_max is the
/// protocol's largest system), small_fraction, phi_start, pressure_tol, force_tol, skin; and the
/// top-level `seed` and [material]. Every default is the value in `c` (by default PrepareConfig's).
/// The pressures, the model and the route are the protocol's own keys.
PrepareConfig read_prepare_config(Scene& scene, std::size_t n_max, PrepareConfig c = {});

/// The shear stage keys under `prefix` ("shear." or "verify.shear."): restitution, dt_fraction, skin,
/// preshear_strain, barostat_contact_times, equilibration_strain, measure_strain, samples,
/// quench_every, quench_box ("sheared" or "cubic"), quench_force_tol; and the top-level `seed` and [material]. Every default is the
/// value in `c` (by default ShearConfig's). The pressure, the rate, friction and the tracers are
/// the protocol's own keys.
ShearConfig read_shear_config(Scene& scene, const std::string& prefix, ShearConfig c = {});

}  // namespace edwards
