// The enumeration driver: parallel quenches in batches, then classification and ordered deduplication.
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "edwards/core/Error.hpp"
#include "edwards/core/Distributed.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/enumerate/CubeSymmetry.hpp"
#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/enumerate/RichnessEstimate.hpp"
#include "edwards/enumerate/Quench.hpp"
#include "edwards/enumerate/RandomStart.hpp"
#include "edwards/enumerate/StateCatalogue.hpp"
#include "QuenchRecord.hpp"

namespace edwards {

std::uint64_t quench_seed(std::uint64_t seed, std::uint64_t k) {
    auto mix = [](std::uint64_t z) {
        z += 0x9E3779B97F4A7C15ull;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    return mix(mix(seed) ^ k);
}

std::vector<std::size_t> EnumerationResult::discovery_curve() const {
    std::vector<std::size_t> curve;
    curve.reserve(outcome.size());
    std::int32_t seen = -1;
    for (std::int32_t o : outcome) {
        seen = std::max(seen, o);
        curve.push_back(static_cast<std::size_t>(seen + 1));
    }
    return curve;
}

std::size_t EnumerationResult::last_discovery() const {
    std::size_t last = 0;
    std::int32_t seen = -1;
    for (std::size_t k = 0; k < outcome.size(); ++k)
        if (outcome[k] > seen) {
            seen = outcome[k];
            last = k + 1;
        }
    return last;
}

namespace {

void check_config(const EnumerationConfig& c) {
    if (c.n < 2 || c.n > enumeration_dense_limit)
        throw InputError(fmt::format("enumerate: n must be in [2, {}] (the dense-Hessian limit), got {}",
                                     enumeration_dense_limit, c.n));
    if (!(c.phi > 0 && c.phi < 1)) throw InputError(fmt::format("enumerate: phi must be in (0, 1), got {}", c.phi));
    if (c.quenches < 1) throw InputError("enumerate: quenches must be >= 1, got 0");
    if (c.batch < 1) throw InputError("enumerate: batch must be >= 1, got 0");
}

/// The outcome of a quench that did not reach a rigid state (outcome_* codes of EnumerationResult).
std::int32_t outcome_not_rigid(const QuenchRecord& r) {
    const StateAnalysis& a = r.analysis;
    if (a.kind == StateKind::unjammed && (r.quench.no_contacts || r.quench.converged)) return outcome_unjammed;
    if (!r.quench.converged) return outcome_not_converged;
    if (a.kind == StateKind::saddle) return outcome_saddle;
    if (a.kind == StateKind::floppy) return outcome_floppy;
    return outcome_not_converged;
}

/// A rigid state into the catalogue: counted against the state it matches, else added as a new
/// state (positions wrapped into the box, its automorphisms counted). Returns its index.
std::int32_t catalogue_rigid(const EnumerationConfig& cfg, const QuenchRecord& r, std::size_t quench,
                             StateCatalogue& catalogue, EnumerationResult& res) {
    const StateAnalysis& a = r.analysis;
    ++res.rigid;
    res.rigid_with_rattlers += a.has_rattlers();
    double dE = 0, dl = 0;
    const std::ptrdiff_t k = catalogue.find(a, &dE, &dl);
    if (k >= 0) {
        EnumeratedState& s = res.states[static_cast<std::size_t>(k)];
        ++s.count;
        s.max_dE_rel = std::max(s.max_dE_rel, dE);
        s.max_dlambda_rel = std::max(s.max_dlambda_rel, dl);
        s.max_residual = std::max(s.max_residual, a.residual);
        return static_cast<std::int32_t>(k);
    }
    EnumeratedState s;
    s.analysis = a;
    s.x = r.p.x;
    for (Vec3& x : s.x)
        for (int d = 0; d < 3; ++d) x[d] -= res.L * std::floor(x[d] / res.L);
    s.radius = r.p.radius;
    s.species = r.p.species;
    s.automorphisms = automorphism_count(s.x, s.species, a.rattler, res.L, cfg.symmetry_tol);
    s.count = 1;
    s.first_quench = quench;
    s.max_residual = a.residual;
    const auto index = static_cast<std::int32_t>(catalogue.add(a));
    res.states.push_back(std::move(s));
    return index;
}

/// One quench's outcome into the result: its state catalogued if rigid, the counts, the residual.
void record_outcome(const EnumerationConfig& cfg, const QuenchRecord& r, std::size_t quench,
                    StateCatalogue& catalogue, EnumerationResult& res) {
    const bool rigid = r.quench.converged && r.analysis.kind == StateKind::rigid;
    const std::int32_t out = rigid ? catalogue_rigid(cfg, r, quench, catalogue, res) : outcome_not_rigid(r);
    if (out == outcome_saddle) ++res.saddle;
    if (out == outcome_floppy) ++res.floppy;
    if (out == outcome_unjammed) ++res.unjammed;
    if (out == outcome_not_converged) ++res.not_converged;
    if (out != outcome_not_converged && !r.quench.no_contacts)
        res.max_residual = std::max(res.max_residual, r.quench.residual);
    res.outcome.push_back(out);
}

}  // namespace

double count_coverage(const EnumerationResult& r) {
    std::vector<std::size_t> counts;
    for (const EnumeratedState& st : r.states) counts.push_back(st.count);
    return estimate_richness(counts, r.outcome.size()).coverage;
}

EnumerationResult run_enumeration(const EnumerationConfig& cfg, const std::function<void(std::size_t)>& progress) {
    check_config(cfg);
    const auto t0 = std::chrono::steady_clock::now();
    EnumerationResult res;
    res.config = cfg;
    res.L = enumeration_box_length(cfg.n, cfg.radius_ratio, cfg.phi);
    const PeriodicBox box(res.L);
    const HertzNormal law{1.0 / (1.0 - cfg.poisson_ratio)};
    StateCatalogue catalogue(cfg.energy_tol, cfg.spectrum_tol);
    res.outcome.reserve(std::min<std::size_t>(cfg.quenches, std::size_t{1} << 20));  // grows past that
    double fire_sum = 0, newton_sum = 0;

    std::vector<QuenchRecord> batch;
    // With a coverage target: looked at when `total` quenches are done, then a block more, to the budget.
    std::size_t total = cfg.quenches;
    const std::size_t block = std::max<std::size_t>(1, cfg.quenches / 4);
    const std::size_t budget = std::max(cfg.quenches, cfg.max_quenches);
    for (std::size_t first = 0; first < total; first += batch.size()) {
        const std::size_t m = std::min(cfg.batch, total - first);
        batch.assign(m, QuenchRecord{});
        // Each quench on its rank (Distributed.hpp); every rank then catalogues the batch alike.
        run_distributed(
            m, cfg.threads,
            [&](std::size_t j) {
                Random rng(quench_seed(cfg.seed, first + j));
                QuenchRecord& r = batch[j];
                r.p = enumeration_start(cfg.n, cfg.radius_ratio, res.L, rng);
                r.quench = quench_to_balance(r.p, box, law, cfg.quench);
                r.analysis = analyse_state(r.p, box, law, cfg.zero_tol, cfg.quench.skin);
            },
            [&](std::size_t j) { return quench_record_bytes(batch[j]); },
            [&](std::size_t j, const std::string& b) { batch[j] = quench_record_from_bytes(b); },
            nullptr, [&](std::size_t j) { return job_rank(first + j); });
        for (std::size_t j = 0; j < m; ++j) {
            fire_sum += double(batch[j].quench.fire_iterations);
            newton_sum += double(batch[j].quench.newton_iterations);
            record_outcome(cfg, batch[j], first + j, catalogue, res);
        }
        if (progress) progress(first + m);
        if (first + m == total && cfg.target_coverage > 0 && total < budget &&
            count_coverage(res) < cfg.target_coverage) {
            total = std::min(budget, total + block);
            ++res.extension_blocks;
        }
    }
    res.mean_fire_iterations = fire_sum / double(res.outcome.size());
    res.mean_newton_iterations = newton_sum / double(res.outcome.size());
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

}  // namespace edwards
