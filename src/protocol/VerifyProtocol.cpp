// Verification: the sheared <E> and T_eff, the T* whose annealed end energy matches <E>, and the path test.
#include "edwards/protocol/VerifyProtocol.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <gsl/gsl_cdf.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Ranks.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/protocol/Run.hpp"
#include "edwards/protocol/VerifyStates.hpp"

namespace edwards {

namespace {

/// The annealing run for one final T* [G d^3]: A -> B trunk, then T* -> T_final with T_aux
/// falling by final_T_aux_factor, then T_aux = 0 exactly (descent). Replica k has the same
/// noise stream at every T_final (common random numbers).
AnnealConfig config_for(const VerifyScene& c, double T_eff, double phi, double T_final) {
    AnnealConfig a = c.anneal;
    a.target_phi = phi;
    const double TA = c.A_over_T_eff * T_eff, TB = c.B_over_T_eff * T_eff;
    a.trunk_start = {TA, c.T_aux_over_T_star * TA};
    ScheduleSegment eq{"equilibrate", c.equilibrate_steps, {TA, c.T_aux_over_T_star * TA}};
    ScheduleSegment an{"anneal", c.anneal_steps, {TB, c.T_aux_over_T_star * TB}};
    a.trunk = {eq, an};
    ScheduleSegment cool{"cool", c.cool_steps, {T_final, c.T_aux_over_T_star * TB * c.final_T_aux_factor}};
    a.branches = {AnnealBranchSpec{"path", {cool}, true}};
    return a;
}

std::vector<double> end_energies(const AnnealResult& r) {
    std::vector<double> e;
    for (const auto& rep : r.replicas) {
        const auto& br = rep.branches.front();
        e.push_back(br.descended ? br.descent.E : br.E_annealed);
    }
    return e;
}


/// The search's objective: the end energies of the annealing run to T* (one per replica).
/// With a checkpoint directory every run shares one trunk per replica (its checkpoint, loaded
/// bitwise), finished evaluations are kept in evaluations.json, and a resumed run replays them in
/// order (the search is deterministic, so it asks the same T* again) before annealing anew.
class CachedEvaluations {
public:
    /// phi: the volume fraction to anneal at (0: the packing prepared at the pressure).
    CachedEvaluations(const VerifyScene& cfg, double T_eff, double phi, const CheckpointOptions* checkpoint,
                      bool quiet)
        : m_cfg(cfg), m_T_eff(T_eff), m_phi(phi), m_checkpoint(checkpoint), m_quiet(quiet) {
        if (!checkpoint || !checkpoint->enabled()) return;
        m_anneal_dir = checkpoint->dir / "anneal";
        m_file = checkpoint->dir / "evaluations.json";
        std::filesystem::create_directories(m_anneal_dir);
        if (checkpoint->resume && std::filesystem::exists(m_file)) {
            std::ifstream in(m_file);
            m_cache = nlohmann::json::parse(in, nullptr, false);
            if (!m_cache.is_array())
                throw InputError(fmt::format("checkpoint '{}' is not a JSON array of evaluations", m_file.string()));
        }
    }

    std::vector<double> operator()(double T) {
        const std::size_t i = m_history.size();
        std::vector<double> e = i < m_cache.size() ? replay(i, T) : anneal(i, T);
        m_history.push_back({{"T_star", T}, {"E_end", e}});
        if (!m_quiet) std::fprintf(stderr, "verify: T* = %.4g G d^3 -> <E> = %.5g G d^3\n", T, mean_and_error(e).first);
        return e;
    }
    long steps() const { return m_steps; }
    const std::vector<nlohmann::json>& history() const { return m_history; }
    /// The packing the anneals start from, as measured (phi, pressure [Pa], residual); the same for
    /// every evaluation.
    const nlohmann::json& packing() const { return m_packing; }

private:
    std::vector<double> replay(std::size_t i, double T) {
        const nlohmann::json& c = m_cache[i];
        if (c.at("T_star").get<double>() != T)
            throw InputError(fmt::format("checkpoint '{}': evaluation {} was at T* = {}, the search now asks {}",
                                         m_file.string(), i, c.at("T_star").get<double>(), T));
        m_steps += c.at("steps").get<long>();
        m_packing = c.value("packing", nlohmann::json(nullptr));
        return c.at("E_end").get<std::vector<double>>();
    }
    /// One evaluation of the search, agreed over the ranks (its files are each rank's own: a failure on
    /// one rank must not let the ranks' searches part).
    std::vector<double> anneal(std::size_t i, double T) {
        std::vector<double> e;
        agreed([&] { e = anneal_here(i, T); });
        return e;
    }

    std::vector<double> anneal_here(std::size_t i, double T) {
        AnnealConfig a = config_for(m_cfg, m_T_eff, m_phi, T);
        a.branches[0].name = fmt::format("eval{}", i);
        std::optional<CheckpointOptions> o;
        if (m_checkpoint) {
            o = *m_checkpoint;
            o->dir = m_anneal_dir;
            o->resume = true;  // the shared trunk (and this evaluation's branch, if interrupted)
        }
        const AnnealResult r = run_anneal(a, nullptr, o ? &*o : nullptr);
        m_steps += r.total_steps;
        std::vector<double> e = end_energies(r);
        const PackingReport& pr = r.packing.report;
        m_packing = {{"phi", pr.phi},
                     {"pressure_Pa", pr.pressure * Units(m_cfg.shear.base.material).stress},
                     {"residual_force", pr.residual},
                     {"rescaled_to_phi", a.target_phi > 0}};
        if (!m_file.empty()) {
            m_cache.push_back({{"T_star", T}, {"E_end", e}, {"steps", r.total_steps}, {"packing", m_packing}});
            write_file_atomic(m_file, m_cache.dump(1) + "\n");
            const std::string done = fmt::format("_eval{}.ckpt", i);  // this evaluation's branches
            for (const auto& f : std::filesystem::directory_iterator(m_anneal_dir))
                if (f.path().filename().string().find(done) != std::string::npos) std::filesystem::remove(f.path());
        }
        return e;
    }

    const VerifyScene& m_cfg;
    double m_T_eff;
    double m_phi;
    const CheckpointOptions* m_checkpoint;
    bool m_quiet;
    std::filesystem::path m_anneal_dir, m_file;  ///< empty without a checkpoint directory
    nlohmann::json m_cache = nlohmann::json::array();
    std::vector<nlohmann::json> m_history;
    nlohmann::json m_packing;
    long m_steps = 0;
};
VerifySummary::EnergyTarget energy_target(const ShearSummary::Run& shear, bool quenched) {
    if (!quenched) return {shear.energy.mean, shear.energy.standard_error, std::sqrt(shear.energy.variance)};
    if (!shear.inherent_structures)
        throw PhysicsError("verify: verify.target = \"quenched\" but the shear produced fewer than 2 quenched "
                           "states (raise verify.shear.samples or lower verify.shear.quench_every)");
    const ShearSummary::InherentStructures& is = *shear.inherent_structures;
    return {is.energy.mean, is.energy.standard_error, std::sqrt(is.energy.variance)};
}

VerifySummary::PathTest path_test(const std::vector<double>& end_energies, const VerifySummary::EnergyTarget& t) {
    VerifySummary::PathTest p;
    std::tie(p.mean, p.error) = mean_and_error(end_energies);
    p.z = t.std > 0 ? (p.mean - t.mean) / t.std : NAN;
    p.percentile = 100.0 * gsl_cdf_ugaussian_P(p.z);
    return p;
}

VerifySummary::Comparison compare(const InverseSearchResult& s, double T_eff, double T_eff_err) {
    if (!s.converged) return VerifySummary::none("the inverse search ended with '" + s.outcome + "'");
    return VerifySummary::compare(s.T_star, s.T_star_err, T_eff, T_eff_err);
}

}  // namespace

VerifySummary run_verify_protocol(const VerifyScene& cfg, RunContext& ctx) {
    const auto t0 = std::chrono::steady_clock::now();
    VerifySummary out;
    out.target = cfg.target;
    // 1. Shear: T_eff and the distribution of E on the system.
    out.shear = run_shear_protocol(cfg.shear, ctx);
    const ShearSummary::Run& shear = out.shear.first();
    const double T_eff = shear.estimate.T_eff.value, T_eff_err = shear.estimate.T_eff.error;
    out.energy_target = energy_target(shear, out.quenched_target());
    out.measure = cfg.measure;
    if (cfg.measure != "anneal") {
        verify_on_states(cfg, T_eff, ctx, out);
        out.conclude_states(T_eff, T_eff_err);
        out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fputs(out.table().c_str(), stdout);
        return out;
    }

    // 2. Inverse search for X_E (common random numbers: every evaluation anneals the same trunk).
    out.anneal_phi = cfg.anneal_at_shear_phi ? shear.phi_mean : 0.0;
    CachedEvaluations anneal_at(cfg, T_eff, out.anneal_phi, ctx.checkpoint, ctx.quiet);
    const ReplicaObjective objective = [&](double T) { return anneal_at(T); };
    InverseSearchOptions o;
    o.T_min = cfg.search_min_over_T_eff * T_eff;
    o.T_max = cfg.search_max_over_T_eff * T_eff;
    o.E_target = out.energy_target.mean;
    o.E_target_err = out.energy_target.error;
    o.max_evaluations = cfg.max_evaluations;
    o.resolution = cfg.resolution;
    o.seed = cfg.shear.base.seed;
    out.search = inverse_search(objective, o);

    // 3. The seed's path test: anneal with T* = T_eff; where does the end energy fall?
    out.path1 = path_test(objective(T_eff), out.energy_target);
    out.comparison = compare(out.search, T_eff, T_eff_err);
    out.write_h5(ctx.h5);
    out.anneal_packing = anneal_at.packing();
    out.search_history = anneal_at.history();
    out.annealing_steps = anneal_at.steps();

    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::fputs(out.table().c_str(), stdout);
    return out;
}

}  // namespace edwards
