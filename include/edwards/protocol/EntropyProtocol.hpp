// The entropy protocol: S(E) and X_E(E) = 1/S'(E) from counts at several N (s = S/N against e = E/N, to see
// whether S is extensive) and, optionally, from the exchange sampler beside the count at its N.
#pragma once
#include <cstddef>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerateSummary.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/protocol/ExchangeProtocol.hpp"
#include "edwards/protocol/RunContext.hpp"

namespace edwards {

class Scene;

struct EntropyScene {
    Material material;
    std::vector<std::size_t> n;    ///< the counted sizes, ascending
    EnumerationConfig count;       ///< phi, quenches, seed, ... (n set per size)
    std::size_t bins = 8;          ///< equal bins of [E_min, E_max] per size for s(e)
    EnsembleParams ensemble;       ///< the count's S(E) fit and X_E(E) band (EntropyCurve)
    /// The sampler at exchange->system.n (one of n): its states' flat weights (MBAR, StateWeight)
    /// binned on the count's bins at that N.
    std::optional<ExchangeScene> exchange;
};

/// Declare and read every key of [entropy] (and [material], seed); [entropy.exchange] is optional.
EntropyScene read_entropy_scene(Scene& scene);
/// Run the counts (and the sampler); the table on stdout; returns the "results" of summary.json.
nlohmann::json run_entropy_protocol(const EntropyScene& cfg, RunContext& ctx);

}  // namespace edwards
