// Prepare protocol: the scene's keys ([prepare], output.packings) read into a PrepareScene.
#include <fmt/format.h>

#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/PrepareProtocol.hpp"

namespace edwards {

PrepareScene read_prepare_scene(Scene& s) {
    PrepareScene c;
    c.base = read_prepare_config(s, 10'000'000, c.base);
    std::vector<double> P_MPa;
    for (double p : c.base.pressures_Pa) P_MPa.push_back(p / 1e6);
    const auto P = s.get_double_list("prepare.pressures_MPa", P_MPa, Range::left_open(0, 1e4));
    c.base.pressures_Pa.clear();
    for (double x : P) c.base.pressures_Pa.push_back(x * 1e6);
    c.models.clear();
    const bool frictionless = s.get_bool("prepare.frictionless", true);
    const bool frictional = s.get_bool("prepare.frictional", true);
    if (frictionless) c.models.push_back("frictionless");
    if (frictional) c.models.push_back("frictional");
    if (c.models.empty())
        throw InputError(fmt::format("scene file '{}': keys 'prepare.frictionless' and 'prepare.frictional' "
                                     "are both false; at least one model is needed", s.source()));
    c.base.mu = s.get_double("prepare.mu", c.base.mu, Range::non_negative());
    c.base.restitution = s.get_double("prepare.restitution", c.base.restitution, Range::left_open(0, 1));
    c.base.route = s.get_string("prepare.route", c.base.route, {"sequential", "independent"});
    c.replicas = static_cast<int>(s.get_int("prepare.replicas", c.replicas, IntRange::between(1, 1000)));
    if (!c.base.from.empty() && c.replicas > 1)
        throw InputError(fmt::format("scene file '{}': key 'prepare.replicas' must be 1 with prepare.from (one "
                                     "packing: the replicas would be copies of one run), got {}",
                                     s.source(), c.replicas));
    c.threads = static_cast<int>(s.get_int("prepare.threads", c.threads, IntRange::between(0, 1024)));
    s.mark_execution_only("prepare.threads");
    c.write_packings = s.get_bool("output.packings", c.write_packings);
    return c;
}

}  // namespace edwards
