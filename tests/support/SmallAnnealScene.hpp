// The anneal scene the tests run small: 32 spheres at 10 MPa, two replicas, the trunk and branch path1.
#pragma once
#include <string>

namespace edwards::test {

/// An anneal scene of 32 spheres prepared at 10 MPa (prepare and sampler seed `seed`), two replicas,
/// energies in the seed unit. The trunk equilibrates at T* = 3.4e-2, T_aux = 3e-8 and anneals to
/// T* = 3.4e-4, T_aux = 3e-10; branch path1 cools to T* = T_eff at T_aux = 3e-14; each segment is
/// 4e7 steps before anneal.steps_scale. `anneal_keys`: lines of the [anneal] table (steps_scale,
/// threads, checkpoint_seconds, ...), each ending in a newline; `branches`: further branch tables,
/// after path1. The text ends in a newline, so that more tables may be appended.
inline std::string small_anneal_scene(int seed, const std::string& anneal_keys, const std::string& branches = "") {
    return "\nprotocol = \"anneal\"\nseed = " + std::to_string(seed) + R"(
[prepare]
n = 32
pressure_MPa = 10
[anneal]
energy_unit = "seed"
replicas = 2
)" + anneal_keys + R"([anneal.trunk]
T_star = 3.4e-2
T_aux = 3e-8
[anneal.trunk.equilibrate]
steps = 40_000_000
[anneal.trunk.anneal]
steps = 40_000_000
T_star = 3.4e-4
T_aux = 3e-10
[anneal.branches.path1.cool]
steps = 40_000_000
T_star_over_T_eff = 1.0
T_aux = 3e-14
)" + branches;
}

}  // namespace edwards::test
