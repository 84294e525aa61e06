// Entropy protocol: the scene's keys ([entropy], optional [entropy.exchange], [material], seed) read into an EntropyScene.
#include <fmt/format.h>

#include <algorithm>

#include "edwards/core/Error.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/EntropyProtocol.hpp"

namespace edwards {

namespace {

std::vector<std::size_t> read_sizes(Scene& s) {
    const auto n = s.get_int_list("entropy.n", std::nullopt, IntRange::between(2, std::int64_t(enumeration_dense_limit)), 1);
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < n.size(); ++k) {
        if (k > 0 && !(n[k] > n[k - 1]))
            throw InputError(fmt::format("scene file '{}': key 'entropy.n' must be strictly ascending, got {} after {}",
                                         s.source(), n[k], n[k - 1]));
        out.push_back(static_cast<std::size_t>(n[k]));
    }
    return out;
}

ExchangeScene read_sampler(Scene& s, const EntropyScene& c) {
    ExchangeScene x;
    x.material = c.material;
    x.system = c.count;
    x.system.quenches = 0;
    const auto n = s.get_int("entropy.exchange.n", std::nullopt, IntRange::at_least(2));
    if (std::find(c.n.begin(), c.n.end(), std::size_t(n)) == c.n.end())
        throw InputError(fmt::format("scene file '{}': key 'entropy.exchange.n' must be one of the counted sizes "
                                     "'entropy.n', got {}",
                                     s.source(), n));
    x.system.n = static_cast<std::size_t>(n);
    const std::vector<double> T_star = read_ascending_list(s, "entropy.exchange.T_star", 2);
    read_exchange_keys(s, "entropy.exchange.", x);
    x.system.quenches = 0;  // the count at this N is the protocol's own
    x.exchange.ladder = x.ladder_for(T_star);
    return x;
}

}  // namespace

EntropyScene read_entropy_scene(Scene& s) {
    EntropyScene c;
    c.material = read_material(s);
    c.count = read_small_system(s, c.material);
    EnumerationConfig& e = c.count;
    c.n = read_sizes(s);
    e.phi = s.get_double("entropy.phi", 0.8, Range::open(0, 1));
    e.quenches = static_cast<std::size_t>(s.get_int("entropy.quenches", 20000, IntRange::positive()));
    e.threads = static_cast<int>(s.get_int("entropy.threads", 0, IntRange::between(0, 1024)));
    s.mark_execution_only("entropy.threads");
    c.bins = static_cast<std::size_t>(s.get_int("entropy.bins", 8, IntRange::between(2, 10000)));
    c.ensemble.n_bootstrap = static_cast<std::size_t>(s.get_int("entropy.bootstrap", 200, IntRange::between(2, 100000)));
    c.ensemble.entropy.n_bootstrap = c.ensemble.n_bootstrap;
    if (s.has("entropy.exchange.n")) c.exchange = read_sampler(s, c);
    return c;
}

}  // namespace edwards
