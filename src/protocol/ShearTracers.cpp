// The tracers of a shear run: members drawn reproducibly, forces and their compensation (ShearTracers.hpp).
#include "ShearTracers.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

namespace edwards {

std::vector<std::vector<std::int64_t>> assign_tracers(const ShearConfig& cfg, const Particles& p) {
    Random rng(cfg.seed ^ 0x7472616365727321ULL);
    std::vector<char> taken(p.size(), 0);
    std::vector<std::size_t> by_id(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) by_id[static_cast<std::size_t>(p.id[i])] = i;
    std::vector<std::vector<std::int64_t>> sets;
    for (const TracerSet& ts : cfg.tracers) {
        std::vector<std::int64_t> members;
        if (!ts.ids.empty()) {
            for (auto id : ts.ids) {
                if (id < 0 || id >= static_cast<std::int64_t>(p.size()))
                    throw InputError(fmt::format("TracerSet '{}': id {} outside [0, {})", ts.name, id, p.size()));
                if (taken[id]) throw InputError(fmt::format("TracerSet '{}': id {} is already a tracer", ts.name, id));
                members.push_back(id);
            }
        } else {
            std::vector<std::int64_t> pool;
            for (std::size_t id = 0; id < p.size(); ++id)
                if (!taken[id] && (ts.species < 0 || p.species[by_id[id]] == ts.species))
                    pool.push_back(static_cast<std::int64_t>(id));
            // Partial Fisher-Yates with the engine's portable generator.
            const std::size_t k = static_cast<std::size_t>(std::llround(ts.fraction * pool.size()));
            for (std::size_t a = 0; a < k; ++a) {
                const std::size_t b = a + static_cast<std::size_t>(rng.uniform() * (pool.size() - a));
                std::swap(pool[a], pool[std::min(b, pool.size() - 1)]);
                members.push_back(pool[a]);
            }
            std::sort(members.begin(), members.end());
        }
        if (members.empty()) throw InputError(fmt::format("TracerSet '{}': no particle selected", ts.name));
        for (auto id : members) taken[id] = 1;
        sets.push_back(members);
    }
    return sets;
}

namespace shear_stages {

void apply_tracer_forces(const ShearConfig& cfg, Particles& p, ShearRecord& rec) {
    const auto sets = assign_tracers(cfg, p);
    rec.tracer_set.assign(p.size(), -1);
    double total = 0;
    std::size_t n_tr = 0;
    for (std::size_t s = 0; s < sets.size(); ++s)
        for (auto id : sets[s]) {
            rec.tracer_set[id] = static_cast<int>(s);
            total += cfg.tracers[s].force;
            ++n_tr;
        }
    if (n_tr == 0 || total == 0.0) return;
    if (n_tr == p.size()) throw InputError("ShearConfig: every particle is a tracer; nothing can compensate the force");
    p.f_ext.assign(p.size(), Vec3::Zero());
    const double comp = -total / static_cast<double>(p.size() - n_tr);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const int s = rec.tracer_set[p.id[i]];
        p.f_ext[i].z() = s >= 0 ? cfg.tracers[s].force : comp;
    }
}

}  // namespace shear_stages

}  // namespace edwards
