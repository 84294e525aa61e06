// NLopt search for the T* whose annealed end energy matches a target energy, with propagated errors.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace edwards {

/// Per-replica end energies at one T*. Replica k must use the same random
/// stream at every T* (common random numbers), so that the mean is a smooth
/// function of T* and differences between T* values are not drowned by noise.
using ReplicaObjective = std::function<std::vector<double>(double T_star)>;

struct InverseSearchOptions {
    double T_min = 1e-7;          ///< search bounds on T* (the search runs on ln T*)
    double T_max = 1e-2;
    double E_target = 0;          ///< target mean energy
    double E_target_err = 0;      ///< its standard error
    int max_evaluations = 25;     ///< objective evaluations (each = all replicas at one T*)
    double resolution = 0.25;     ///< stop when the bracket on ln T* is below resolution x the
                                  ///< statistical uncertainty of ln T* (see inverse_search)
    int bootstrap = 400;          ///< bootstrap resamplings for the X_E error
    std::uint64_t seed = 1;       ///< bootstrap and target-noise draws
};

struct InverseEvaluation {
    double T_star;
    double mean;
    double error;                 ///< standard error over replicas
    std::vector<double> replicas;
};

struct InverseSearchResult {
    std::string outcome;          ///< "converged", "target outside reachable range [E_min, E_max]",
                                  ///< "budget exhausted", or "failed: <reason>"
    bool converged = false;
    double T_star = 0;            ///< X_E when converged
    double T_star_err = 0;        ///< from the target error and the replicas (bootstrap)
    double slope = 0;             ///< dE/dT* at the root
    double E_min = 0, E_max = 0;  ///< energies at the bounds
    double E_at_root = 0, E_at_root_err = 0;
    int evaluations = 0;
    std::vector<InverseEvaluation> history;
    double wall_seconds = 0;
};

/// Find T* with <E>(T*) = E_target. First the two bounds are evaluated: if the
/// target lies outside [E(T_min), E(T_max)] (by more than its error) the search
/// stops with "target outside reachable range". Otherwise NLopt's derivative-free
/// LN_BOBYQA minimises ((<E>(ln T*) - E_target) / sigma)^2 on ln T* within the
/// bounds, from the secant guess. Tolerance: the statistical uncertainty of the
/// root is sigma_lnT = sqrt(sigma_target^2 + sigma_replicas^2) / |dE/d ln T*|; a
/// finer bracket cannot be resolved, so xtol_abs = resolution * sigma_lnT (slope
/// from the secant through the bounds, refined as the search proceeds). The error
/// of X_E comes from a bootstrap over replicas (common indices at the root and at
/// ln T* +- h, giving the slope and the root of each resample) combined with a
/// normal draw of the target within its error. NLopt's return codes and exceptions
/// are mapped to the outcomes above; nothing is thrown for a failed search.
InverseSearchResult inverse_search(const ReplicaObjective& objective, const InverseSearchOptions& options);

}  // namespace edwards
