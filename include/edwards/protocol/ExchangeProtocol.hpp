// The exchange protocol as a scene: replica exchange on an (T*, T_aux) ladder for a small Hertz system, the
// raw and flat-corrected Edwards averages, diagnostics, and the exact test against an in-process count.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/core/Material.hpp"
#include "edwards/enumerate/EnumerationConfig.hpp"
#include "edwards/exchange/ExchangeAnalysis.hpp"
#include "edwards/exchange/ExchangeParams.hpp"
#include "edwards/exchange/ExchangeRun.hpp"
#include "edwards/protocol/ExchangeTarget.hpp"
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
    /// exchange.E_target (exchange protocol only, read only when given): energies [G d_L^3] whose X_E
    /// the run reports on both measures, with the reference count's beside them (results.compactivity).
    std::vector<double> E_target;
    /// PREFIX.target_rel_error_X_E, PREFIX.target_prediction (read only when given) and their budget
    /// PREFIX.max_rounds (default 4 x rounds), PREFIX "exchange." or "verify.exchange.".
    ExchangeTarget target;
    /// The ladder's rows: explicit (rows > 0) or from a target harmonic acceptance.
    double target_acceptance = 0;
    std::array<double, 2> T_aux_over_T_star{1e-5, 10.0};  ///< bottom and top
    std::size_t rows = 0;

    /// The geometric ladder of these rows over the T* columns (ascending) [G d_L^3].
    ExchangeLadder ladder_for(std::vector<double> T_star) const;
};

/// Declare and read every key of [exchange] (and [material], seed).
ExchangeScene read_exchange_scene(Scene& scene);
/// The keys of an exchange stage under `prefix` ("exchange." or "verify.exchange."): everything but
/// n, phi and the T* columns, which `c.system` and the caller hold (c.system.n and seed must be set).
/// The ladder's rows are read; the caller builds it with c.ladder_for(T_star).
void read_exchange_keys(Scene& scene, const std::string& prefix, ExchangeScene& c);

/// What an exchange stage produced: the reference count (if one was asked), the run and its analysis.
struct ExchangeOutcome {
    std::optional<EnumerationResult> reference;
    ExchangeResult run;  ///< without_start_memory of the run (run.h5 holds every sample)
    ExchangeAnalysis analysis;
    std::vector<CompactivityEstimate> estimates;  ///< invert_exchange at the stage's energies (none: empty)
    std::optional<ExchangeTargetOutcome> target;  ///< with cfg.target: what the run reached
};

/// The count (if cfg.system.quenches > 0; DIR/states.xyz), the balanced starts, the exchange (with
/// ctx's checkpoints), its analysis and X_E at `targets` (invert_exchange); the series into run.h5
/// under exchange/. With cfg.target the run is extended until it is met or the budget is spent.
ExchangeOutcome run_exchange_stage(const ExchangeScene& cfg, RunContext& ctx,
                                   const std::vector<EnergyTarget>& targets = {});
/// The JSON of an exchange stage (results of the exchange protocol, without the table; with a target,
/// results.target).
nlohmann::json exchange_stage_json(const ExchangeOutcome& o);

/// Run it: the count (if asked), the exchange, the analysis; DIR/states.xyz (the reference) and the
/// series in run.h5; returns the "results" part of summary.json.
nlohmann::json run_exchange_protocol(const ExchangeScene& cfg, RunContext& ctx);

}  // namespace edwards
