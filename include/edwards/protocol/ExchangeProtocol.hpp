// The exchange protocol as a scene: replica exchange on an (T*, T_aux) ladder for a small Hertz system, the
// raw and flat-corrected Edwards averages, diagnostics, and the exact test against an in-process count.
#pragma once
#include <cstddef>

#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/exchange/ExchangeParams.hpp"
#include "edwards/protocol/RunContext.hpp"

namespace edwards {

class Scene;

struct ExchangeScene {
    Material material;
    /// The system (n, phi, radius ratio, Poisson ratio), and the exact reference: an enumeration of
    /// `system.quenches` random starts (0: no exact test). The replicas start from `starts` of its
    /// random starts quenched to force balance (seed + 1000 + k streams, apart from the count's).
    EnumerationConfig system;
    std::size_t starts = 4;
    ExchangeParams exchange;
    ExchangeAnalysisParams analysis;
    double checkpoint_seconds = 300;
    /// The ladder's rows: explicit (rows > 0) or from a target harmonic acceptance.
    double target_acceptance = 0;
};

/// Declare and read every key of [exchange] (and [material], seed).
ExchangeScene read_exchange_scene(Scene& scene);

/// Run it: the count (if asked), the exchange, the analysis; DIR/states.xyz (the reference) and the
/// series in run.h5; returns the "results" part of summary.json.
nlohmann::json run_exchange_protocol(const ExchangeScene& cfg, RunContext& ctx);

}  // namespace edwards
