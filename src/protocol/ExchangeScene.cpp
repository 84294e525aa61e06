// Exchange protocol: the scene's keys ([exchange], [material], seed) read into an ExchangeScene.
#include <string>
#include <vector>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"
#include "edwards/io/Scene.hpp"
#include "edwards/protocol/ConfigReaders.hpp"
#include "edwards/protocol/ExchangeProtocol.hpp"

namespace edwards {

namespace {

void read_ladder_rows(Scene& s, const std::string& prefix, ExchangeScene& c) {
    const auto ends = s.get_double_list(prefix + "T_aux_over_T_star", std::vector<double>{1e-5, 10.0},
                                        Range::positive(), 2);
    if (ends.size() != 2 || !(ends[1] > ends[0]))
        throw InputError(fmt::format("scene file '{}': key '{}T_aux_over_T_star' must be [bottom, top] with "
                                     "0 < bottom < top, got {} values",
                                     s.source(), prefix, ends.size()));
    const auto rows = s.get_int(prefix + "rows", 0, IntRange::between(0, 10000));
    c.target_acceptance = s.get_double(prefix + "target_acceptance", 0.4, Range::open(0, 1));
    const std::size_t modes = 3 * c.system.n - 3;
    std::size_t k = static_cast<std::size_t>(rows);
    if (rows == 0) {
        try {
            k = rows_for_acceptance(ends[0], ends[1], c.target_acceptance, modes);
        } catch (const InputError& e) {
            throw InputError(fmt::format("scene file '{}': keys '{}target_acceptance' and '{}T_aux_over_T_star': {} "
                                         "(key '{}rows')",
                                         s.source(), prefix, prefix, e.what(), prefix));
        }
    }
    if (k < 2)
        throw InputError(fmt::format("scene file '{}': key '{}rows' must be 0 (from target_acceptance) or "
                                     "at least 2, got {}",
                                     s.source(), prefix, k));
    c.T_aux_over_T_star = {ends[0], ends[1]};
    c.rows = k;
}

/// The target keys under `prefix`, each read only when given (scenes without them resolve as before).
void read_target_keys(Scene& s, const std::string& prefix, ExchangeScene& c) {
    ExchangeTarget& t = c.target;
    const std::string rel = prefix + "target_rel_error_X_E", pred = prefix + "target_prediction",
                      budget = prefix + "max_rounds";
    if (s.has(rel)) t.rel_error_X_E = s.get_double(rel, std::nullopt, Range::open(0, 1));
    if (s.has(pred)) t.prediction = s.get_bool(pred, std::nullopt);
    if (!t.active()) {
        if (s.has(budget))
            throw InputError(fmt::format("scene file '{}': key '{}' is the budget of a target; it needs '{}' in (0, 1) "
                                         "or '{}' = true",
                                         s.source(), budget, rel, pred));
        return;
    }
    // Default budget: four times the first production (the error can fall by about half).
    ExchangeParams& x = c.exchange;
    const long def = x.rounds > 250000000 ? 1000000000 : 4 * x.rounds;
    x.max_rounds = s.has(budget) ? s.get_int(budget, std::nullopt, IntRange::between(x.rounds, 1000000000)) : def;
}

}  // namespace

ExchangeLadder ExchangeScene::ladder_for(std::vector<double> T_star) const {
    return geometric_ladder(std::move(T_star), T_aux_over_T_star[0], T_aux_over_T_star[1], rows);
}

void read_exchange_keys(Scene& s, const std::string& prefix, ExchangeScene& c) {
    EnumerationConfig& e = c.system;
    const auto key = [&](const char* k) { return prefix + k; };
    e.quenches = static_cast<std::size_t>(s.get_int(key("reference_quenches"), 0, IntRange::non_negative()));
    e.threads = static_cast<int>(s.get_int(key("threads"), 0, IntRange::between(0, 1024)));
    s.mark_execution_only(key("threads"));
    c.starts = static_cast<std::size_t>(s.get_int(key("starts"), 4, IntRange::between(1, 100000)));
    read_ladder_rows(s, prefix, c);
    ExchangeParams& x = c.exchange;
    x.seed = e.seed;
    x.threads = e.threads;
    x.c = s.get_double(key("c"), x.c, Range::positive());
    x.friction = s.get_double(key("friction"), x.friction, Range::positive());
    x.dt_safety = s.get_double(key("dt_safety"), x.dt_safety, Range::open(0, 1));
    x.skin = s.get_double(key("skin"), x.skin, Range::left_open(0, 1));
    x.steps_per_round = s.get_int(key("steps_per_round"), x.steps_per_round, IntRange::between(1, 1000000000));
    x.equilibration_rounds =
        s.get_int(key("equilibration_rounds"), x.equilibration_rounds, IntRange::between(0, 1000000000));
    x.rounds = s.get_int(key("rounds"), x.rounds, IntRange::between(16, 1000000000));
    x.sample_every = s.get_int(key("sample_every"), x.sample_every, IntRange::between(1, 1000000000));
    if (x.rounds / x.sample_every < 16)
        throw InputError(fmt::format("scene file '{}': keys '{}' ({}) / '{}' ({}) give fewer than 16 samples, too "
                                     "few for an error",
                                     s.source(), key("rounds"), x.rounds, key("sample_every"), x.sample_every));
    x.swap_sweeps = static_cast<int>(s.get_int(key("swap_sweeps"), x.swap_sweeps, IntRange::between(1, 100000)));
    x.polish.newton_max_iterations =
        static_cast<int>(s.get_int(key("newton_max_iterations"), 15, IntRange::between(1, 1000)));
    x.polish.force_tol = s.get_double(key("force_tol"), x.polish.force_tol, Range::left_open(0, 1e-6));
    x.zero_tol = s.get_double(key("zero_tol"), x.zero_tol, Range::open(0, 1e-3));
    e.quench.force_tol = x.polish.force_tol;
    e.zero_tol = x.zero_tol;
    ExchangeAnalysisParams& a = c.analysis;
    a.n_bootstrap = static_cast<std::size_t>(s.get_int(key("bootstrap"), 200, IntRange::between(2, 100000)));
    a.min_round_trips = s.get_int(key("min_round_trips"), 5, IntRange::between(1, 1000000));
    c.checkpoint_seconds = s.get_double(key("checkpoint_seconds"), 300, Range::positive());
    s.mark_execution_only(key("checkpoint_seconds"));
    read_target_keys(s, prefix, c);
}

ExchangeScene read_exchange_scene(Scene& s) {
    ExchangeScene c;
    c.material = read_material(s);
    c.system = read_small_system(s, c.material);
    EnumerationConfig& e = c.system;
    e.n = read_dense_n(s, "exchange.n", 6, "the dense-Hessian limit of the state assignment");
    e.phi = s.get_double("exchange.phi", 0.8, Range::open(0, 1));
    const std::vector<double> T_star = read_ascending_list(s, "exchange.T_star", 1);
    read_exchange_keys(s, "exchange.", c);
    if (s.has("exchange.E_target")) c.E_target = s.get_double_list("exchange.E_target", std::nullopt, Range::positive());
    if (c.target.rel_error_X_E > 0 && c.E_target.empty())
        throw InputError(fmt::format("scene file '{}': key 'exchange.target_rel_error_X_E' is the error of X_E at the "
                                     "energies of 'exchange.E_target', which the scene does not give",
                                     s.source()));
    c.exchange.ladder = c.ladder_for(T_star);
    return c;
}

}  // namespace edwards
