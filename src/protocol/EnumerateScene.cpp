// Enumerate protocol: the scene's keys ([enumerate], [material], seed) read into an EnumerateScene.
#include <algorithm>
#include <cstdint>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/EnumerateProtocol.hpp"
#include "edwards/protocol/ConfigReaders.hpp"

namespace edwards {

EnumerateScene read_enumerate_scene(Scene& s) {
    EnumerateScene c;
    c.material = read_material(s);
    c.config = read_small_system(s, c.material);
    EnumerationConfig& e = c.config;
    e.n = read_dense_n(s, "enumerate.n", 8,
                       "the dense-Hessian limit: every state's 3N x 3N Hessian is diagonalised");
    e.phi = s.get_double("enumerate.phi", 0.7, Range::open(0, 1));
    // 1e9 quenches is years of CPU time at N = 8 (4e5 take about 200 s).
    e.quenches = static_cast<std::size_t>(
        s.get_int("enumerate.quenches", 1000, IntRange::between(1, 1'000'000'000)));
    // A coverage target and its budget, read only when given (scenes without them resolve as before).
    if (s.has("enumerate.target_coverage")) {
        e.target_coverage = s.get_double("enumerate.target_coverage", std::nullopt, Range::open(0, 1));
        const std::int64_t def = std::min<std::int64_t>(1'000'000'000, 10 * static_cast<std::int64_t>(e.quenches));
        e.max_quenches = static_cast<std::size_t>(
            s.get_int("enumerate.max_quenches", def, IntRange::between(static_cast<std::int64_t>(e.quenches), 1'000'000'000)));
    } else if (s.has("enumerate.max_quenches")) {
        throw InputError(fmt::format("scene file '{}': key 'enumerate.max_quenches' is the budget of a target; it needs "
                                     "'enumerate.target_coverage' in (0, 1)",
                                     s.source()));
    }
    e.threads = static_cast<int>(s.get_int("enumerate.threads", 0, IntRange::between(0, 1024)));
    s.mark_execution_only("enumerate.threads");
    QuenchParams& q = e.quench;
    q.fire_force_tol = s.get_double("enumerate.fire_force_tol", q.fire_force_tol, Range::open(0, 1));
    q.fire_max_iterations = s.get_int("enumerate.fire_max_iterations", q.fire_max_iterations, IntRange::positive());
    q.force_tol = s.get_double("enumerate.force_tol", q.force_tol, Range::left_open(0, 1e-6));
    q.newton_max_iterations =
        static_cast<int>(s.get_int("enumerate.newton_max_iterations", q.newton_max_iterations, IntRange::between(1, 1000)));
    q.skin = s.get_double("enumerate.skin", q.skin, Range::left_open(0, 1));
    e.zero_tol = s.get_double("enumerate.zero_tol", e.zero_tol, Range::open(0, 1e-3));
    e.energy_tol = s.get_double("enumerate.energy_tol", e.energy_tol, Range::open(0, 1e-3));
    e.spectrum_tol = s.get_double("enumerate.spectrum_tol", e.spectrum_tol, Range::open(0, 1e-1));
    e.symmetry_tol = s.get_double("enumerate.symmetry_tol", e.symmetry_tol, Range::open(0, 1e-2));
    EnsembleParams& m = c.ensemble;
    m.X_points = static_cast<std::size_t>(s.get_int("enumerate.X_points", 25, IntRange::between(2, 10000)));
    m.X_min_over_spread = s.get_double("enumerate.X_min_over_spread", m.X_min_over_spread, Range::positive());
    m.X_max_over_spread = s.get_double("enumerate.X_max_over_spread", m.X_max_over_spread, Range::positive());
    if (!(m.X_max_over_spread > m.X_min_over_spread))
        throw InputError(fmt::format("scene file '{}': key 'enumerate.X_max_over_spread' ({}) must exceed "
                                     "'enumerate.X_min_over_spread' ({})",
                                     s.source(), m.X_max_over_spread, m.X_min_over_spread));
    m.n_bootstrap = static_cast<std::size_t>(s.get_int("enumerate.bootstrap", 200, IntRange::between(0, 100000)));
    m.entropy.bins = static_cast<std::size_t>(s.get_int("enumerate.energy_bins", 0, IntRange::between(0, 100000)));
    m.entropy.min_states_per_bin =
        static_cast<std::size_t>(s.get_int("enumerate.min_states_per_bin", 3, IntRange::between(1, 100000)));
    m.entropy.n_bootstrap = m.n_bootstrap;
    c.write_states = s.get_bool("output.states", true);
    return c;
}

}  // namespace edwards
