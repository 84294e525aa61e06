// Inverse search on ln T* with NLopt (BOBYQA), bracket-aware tolerance and bootstrap errors.
#include "edwards/match/InverseSearch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

namespace edwards {

namespace {

InverseEvaluation evaluate(const ReplicaObjective& f, double T) {
    InverseEvaluation e{T, 0, 0, f(T)};
    if (e.replicas.empty()) throw InputError("inverse_search: the objective returned no replicas");
    for (double x : e.replicas) e.mean += x;
    e.mean /= e.replicas.size();
    double s2 = 0;
    for (double x : e.replicas) s2 += (x - e.mean) * (x - e.mean);
    e.error = e.replicas.size() > 1 ? std::sqrt(s2 / (e.replicas.size() - 1) / e.replicas.size()) : 0.0;
    return e;
}

struct Budget : std::exception {};

void check_options(const InverseSearchOptions& o) {
    if (!(o.T_min > 0 && o.T_max > o.T_min && std::isfinite(o.T_max)))
        throw InputError(fmt::format("inverse_search: bounds must satisfy 0 < T_min < T_max, got [{}, {}]",
                                     o.T_min, o.T_max));
    if (o.max_evaluations < 3) throw InputError("inverse_search: max_evaluations must be >= 3");
}

/// What the steps of one search share: the objective and options, the result so far, and a stop
/// request raised inside NLopt.
struct Search {
    const ReplicaObjective& objective;
    const InverseSearchOptions& o;
    std::chrono::steady_clock::time_point t0;
    InverseSearchResult r;
    std::exception_ptr interrupted;  // a stop request inside NLopt: carried out of it, then rethrown
    bool in_optimizer = false;

    /// One evaluation within the budget (Budget beyond it), kept in the history.
    InverseEvaluation eval(double T) {
        if (r.evaluations >= o.max_evaluations) throw Budget{};
        try {
            r.history.push_back(evaluate(objective, T));
        } catch (const Interrupted&) {
            if (!in_optimizer) throw;
            interrupted = std::current_exception();
            throw nlopt::forced_stop();
        }
        ++r.evaluations;
        return r.history.back();
    }

    /// The result with its outcome and wall time.
    InverseSearchResult finish(std::string outcome) {
        r.outcome = std::move(outcome);
        r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return r;
    }
};

/// Why no search can start from the bounds' evaluations (target out of reach, flat objective), or "".
std::string bracket_problem(InverseSearchResult& r, const InverseEvaluation& lo, const InverseEvaluation& hi,
                            const InverseSearchOptions& o) {
    r.E_min = std::min(lo.mean, hi.mean);
    r.E_max = std::max(lo.mean, hi.mean);
    const double margin = o.E_target_err;
    if (o.E_target + margin < r.E_min || o.E_target - margin > r.E_max)
        return fmt::format("target outside reachable range [{:.6g}, {:.6g}]", r.E_min, r.E_max);
    // A search needs E to change over the bounds by more than the replicas' noise.
    if (std::abs(hi.mean - lo.mean) <= 2.0 * std::hypot(lo.error, hi.error))
        return fmt::format("failed: flat objective, E(T*) does not change over the bounds beyond the "
                           "replica noise ({:.6g} at both ends)", 0.5 * (lo.mean + hi.mean));
    return {};
}

/// Starting guess on ln T*: interpolate ln E linearly in ln T* (elastic energies of annealed
/// packings vary over decades, roughly as a power of T*), else E linearly.
double starting_guess(const InverseEvaluation& lo, const InverseEvaluation& hi, double E_target, double xlo,
                      double xhi) {
    double x0;
    if (lo.mean > 0 && hi.mean > 0 && E_target > 0)
        x0 = xlo + std::log(E_target / lo.mean) / std::log(hi.mean / lo.mean) * (xhi - xlo);
    else
        x0 = xlo + (E_target - lo.mean) / (hi.mean - lo.mean) * (xhi - xlo);
    if (!std::isfinite(x0)) x0 = 0.5 * (xlo + xhi);
    return std::clamp(x0, xlo, xhi);
}

/// BOBYQA on ((E(exp x) - E_target) / scale)^2 over [xlo, xhi] from x0. NLopt's code (MAXEVAL_REACHED
/// when the budget ran out), or `failure` set to the message of any other exception.
nlopt::result run_bobyqa(Search& s, double x0, double xlo, double xhi, double xtol, double scale,
                         std::string& failure) {
    nlopt::opt opt(nlopt::LN_BOBYQA, 1);
    opt.set_lower_bounds(std::vector<double>{xlo});
    opt.set_upper_bounds(std::vector<double>{xhi});
    opt.set_xtol_abs(xtol);
    opt.set_initial_step(std::vector<double>{std::clamp(0.1 * (xhi - xlo), 4 * xtol, 0.5 * (xhi - xlo))});
    opt.set_maxeval(s.o.max_evaluations - s.r.evaluations);
    std::function<double(double)> objective_at = [&](double T) { return s.eval(T).mean; };
    struct Ctx {
        std::function<double(double)>* f;
        double target, scale;
    } ctx{&objective_at, s.o.E_target, scale};
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
            auto* c = static_cast<Ctx*>(data);
            const double d = ((*c->f)(std::exp(x[0])) - c->target) / c->scale;
            return d * d;
        },
        &ctx);
    std::vector<double> x{x0};
    double fmin = 0;
    nlopt::result code = nlopt::FAILURE;
    try {
        s.in_optimizer = true;
        code = opt.optimize(x, fmin);
        s.in_optimizer = false;
    } catch (const Budget&) {
        code = nlopt::MAXEVAL_REACHED;
    } catch (const nlopt::roundoff_limited&) {
        code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
        code = nlopt::FORCED_STOP;
    } catch (const std::exception& e) {
        failure = e.what();
    }
    s.in_optimizer = false;
    return code;
}

/// Why the best point is not a root (budget, NLopt's code, too far from the target), or "".
std::string convergence_problem(const Search& s, nlopt::result code, const InverseEvaluation& best, double scale) {
    const InverseSearchOptions& o = s.o;
    const bool close = std::abs(best.mean - o.E_target) <= 2.0 * scale;
    const bool converged_code = code == nlopt::XTOL_REACHED || code == nlopt::FTOL_REACHED ||
                                code == nlopt::SUCCESS || code == nlopt::STOPVAL_REACHED ||
                                code == nlopt::ROUNDOFF_LIMITED;
    if (converged_code && close) return {};
    if (code == nlopt::MAXEVAL_REACHED || s.r.evaluations >= o.max_evaluations) return "budget exhausted";
    return fmt::format("failed: NLopt returned code {} with |E - E_target| = {:.3g} sigma", int(code),
                       std::abs(best.mean - o.E_target) / scale);
}

/// Standard deviation of ln T* over bootstrap resamples of the replicas (common indices at the root xr
/// and at xr -+ h, giving each resample's slope and root) with the target drawn within its error;
/// none with fewer than 2 usable resamples.
std::optional<double> bootstrap_spread(const InverseSearchOptions& o, const InverseEvaluation& best, const InverseEvaluation& em,
                        const InverseEvaluation& ep, double xr, double h) {
    const std::size_t n = best.replicas.size();
    Random rng(o.seed);
    std::vector<double> roots;
    for (int b = 0; b < o.bootstrap; ++b) {
        double m0 = 0, mm = 0, mp = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t j = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * n));
            m0 += best.replicas[j];
            mm += em.replicas[std::min(j, em.replicas.size() - 1)];
            mp += ep.replicas[std::min(j, ep.replicas.size() - 1)];
        }
        m0 /= n;
        mm /= n;
        mp /= n;
        const double sb = (mp - mm) / (2 * h);
        const double target_b = o.E_target + o.E_target_err * rng.normal();
        if (sb != 0) roots.push_back(xr - (m0 - target_b) / sb);
    }
    if (roots.size() <= 1) return std::nullopt;
    double m = 0, s2 = 0;
    for (double v : roots) m += v;
    m /= roots.size();
    for (double v : roots) s2 += (v - m) * (v - m);
    return std::sqrt(s2 / (roots.size() - 1));
}

/// Local slope and bootstrap error at the root (evaluations at ln T* +- h), then "converged".
InverseSearchResult finish_at_root(Search& s, const InverseEvaluation& best, double xtol) {
    InverseSearchResult& r = s.r;
    const double xr = std::log(r.T_star);
    const double h = std::max(4 * xtol, 0.05);
    InverseEvaluation em, ep;
    try {
        em = evaluate(s.objective, std::exp(xr - h));
        ep = evaluate(s.objective, std::exp(xr + h));
        r.evaluations += 2;
        r.history.push_back(em);
        r.history.push_back(ep);
    } catch (const Interrupted&) {
        throw;
    } catch (const std::exception& e) {
        return s.finish(std::string("failed: ") + e.what());
    }
    const double slope_x = (ep.mean - em.mean) / (2 * h);
    if (!(std::abs(ep.mean - em.mean) > 2.0 * std::hypot(ep.error, em.error)))
        return s.finish("failed: dE/dT* is not resolved at the root (the objective is flat there)");
    r.slope = slope_x / r.T_star;  // dE/dT*
    if (const std::optional<double> sx = bootstrap_spread(s.o, best, em, ep, xr, h))
        r.T_star_err = r.T_star * *sx;  // d T* = T* d ln T*
    r.converged = true;
    return s.finish("converged");
}

}  // namespace

InverseSearchResult inverse_search(const ReplicaObjective& objective, const InverseSearchOptions& o) {
    Search s{objective, o, std::chrono::steady_clock::now(), {}, nullptr, false};
    check_options(o);
    const double xlo = std::log(o.T_min), xhi = std::log(o.T_max);
    const InverseEvaluation lo = s.eval(o.T_min), hi = s.eval(o.T_max);
    if (const std::string problem = bracket_problem(s.r, lo, hi, o); !problem.empty()) return s.finish(problem);

    // Statistical scale of the objective and the resolvable width in ln T*.
    const double slope_x = (hi.mean - lo.mean) / (xhi - xlo);  // dE / d ln T*
    const double sigma_rep = std::max(lo.error, hi.error);
    const double sigma = std::sqrt(o.E_target_err * o.E_target_err + sigma_rep * sigma_rep);
    const double scale = sigma > 0 ? sigma : std::max(1e-300, 1e-6 * std::abs(o.E_target));
    const double s_x = std::abs(slope_x) > 0 ? o.resolution * scale / std::abs(slope_x) : 1e-3 * (xhi - xlo);
    const double xtol = std::clamp(s_x, 1e-9 * (xhi - xlo), 0.25 * (xhi - xlo));

    std::string failure;
    const nlopt::result code = run_bobyqa(s, starting_guess(lo, hi, o.E_target, xlo, xhi), xlo, xhi, xtol, scale,
                                          failure);
    if (s.interrupted) std::rethrow_exception(s.interrupted);
    if (!failure.empty()) return s.finish("failed: " + failure);

    // Best evaluated point (the optimiser's x may not have been evaluated last); a copy, since
    // finish_at_root adds to the history.
    const InverseEvaluation best =
        *std::min_element(s.r.history.begin(), s.r.history.end(), [&](const auto& a, const auto& b) {
            return std::abs(a.mean - o.E_target) < std::abs(b.mean - o.E_target);
        });
    s.r.T_star = best.T_star;
    s.r.E_at_root = best.mean;
    s.r.E_at_root_err = best.error;
    if (const std::string problem = convergence_problem(s, code, best, scale); !problem.empty())
        return s.finish(problem);
    return finish_at_root(s, best, xtol);
}

}  // namespace edwards
