// Inverse search on ln T* with NLopt (BOBYQA), bracket-aware tolerance and bootstrap errors.
#include "edwards/match/InverseSearch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>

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

}  // namespace

InverseSearchResult inverse_search(const ReplicaObjective& objective, const InverseSearchOptions& o) {
    const auto t0 = std::chrono::steady_clock::now();
    if (!(o.T_min > 0 && o.T_max > o.T_min && std::isfinite(o.T_max)))
        throw InputError(fmt::format("inverse_search: bounds must satisfy 0 < T_min < T_max, got [{}, {}]",
                                     o.T_min, o.T_max));
    if (o.max_evaluations < 3) throw InputError("inverse_search: max_evaluations must be >= 3");
    InverseSearchResult r;
    std::exception_ptr interrupted;  // a stop request inside NLopt: carried out of it, then rethrown
    bool in_optimizer = false;
    auto eval = [&](double T) {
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
    };
    auto finish = [&](std::string outcome) {
        r.outcome = std::move(outcome);
        r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return r;
    };

    const double xlo = std::log(o.T_min), xhi = std::log(o.T_max);
    const InverseEvaluation lo = eval(o.T_min), hi = eval(o.T_max);
    r.E_min = std::min(lo.mean, hi.mean);
    r.E_max = std::max(lo.mean, hi.mean);
    const double margin = o.E_target_err;
    if (o.E_target + margin < r.E_min || o.E_target - margin > r.E_max)
        return finish(fmt::format("target outside reachable range [{:.6g}, {:.6g}]", r.E_min, r.E_max));
    // A search needs E to change over the bounds by more than the replicas' noise.
    if (std::abs(hi.mean - lo.mean) <= 2.0 * std::hypot(lo.error, hi.error))
        return finish(fmt::format("failed: flat objective, E(T*) does not change over the bounds beyond the "
                                  "replica noise ({:.6g} at both ends)", 0.5 * (lo.mean + hi.mean)));

    // Statistical scale of the objective and the resolvable width in ln T*.
    double slope_x = (hi.mean - lo.mean) / (xhi - xlo);  // dE / d ln T*
    const double sigma_rep = std::max(lo.error, hi.error);
    const double sigma = std::sqrt(o.E_target_err * o.E_target_err + sigma_rep * sigma_rep);
    const double scale = sigma > 0 ? sigma : std::max(1e-300, 1e-6 * std::abs(o.E_target));
    auto xtol = [&] {
        const double s = std::abs(slope_x) > 0 ? o.resolution * scale / std::abs(slope_x) : 1e-3 * (xhi - xlo);
        return std::clamp(s, 1e-9 * (xhi - xlo), 0.25 * (xhi - xlo));
    };
    // Starting guess: interpolate ln E linearly in ln T* (elastic energies of annealed
    // packings vary over decades, roughly as a power of T*), else E linearly.
    double x0;
    if (lo.mean > 0 && hi.mean > 0 && o.E_target > 0)
        x0 = xlo + std::log(o.E_target / lo.mean) / std::log(hi.mean / lo.mean) * (xhi - xlo);
    else
        x0 = xlo + (o.E_target - lo.mean) / (hi.mean - lo.mean) * (xhi - xlo);
    if (!std::isfinite(x0)) x0 = 0.5 * (xlo + xhi);
    x0 = std::clamp(x0, xlo, xhi);

    nlopt::opt opt(nlopt::LN_BOBYQA, 1);
    opt.set_lower_bounds(std::vector<double>{xlo});
    opt.set_upper_bounds(std::vector<double>{xhi});
    opt.set_xtol_abs(xtol());
    opt.set_initial_step(std::vector<double>{std::clamp(0.1 * (xhi - xlo), 4 * xtol(), 0.5 * (xhi - xlo))});
    opt.set_maxeval(o.max_evaluations - r.evaluations);
    std::function<double(double)> objective_at = [&](double T) { return eval(T).mean; };
    struct Ctx { std::function<double(double)>* f; double target, scale; } ctx{&objective_at, o.E_target, scale};
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
            auto* c = static_cast<Ctx*>(data);
            const double d = ((*c->f)(std::exp(x[0])) - c->target) / c->scale;
            return d * d;
        },
        &ctx);
    std::vector<double> x{x0};
    double fmin = 0;
    std::string failure;
    nlopt::result code = nlopt::FAILURE;
    try {
        in_optimizer = true;
        code = opt.optimize(x, fmin);
        in_optimizer = false;
    } catch (const Budget&) {
        code = nlopt::MAXEVAL_REACHED;
    } catch (const nlopt::roundoff_limited&) {
        code = nlopt::ROUNDOFF_LIMITED;
    } catch (const nlopt::forced_stop&) {
        code = nlopt::FORCED_STOP;
    } catch (const std::exception& e) {
        failure = e.what();
    }
    in_optimizer = false;
    if (interrupted) std::rethrow_exception(interrupted);
    if (!failure.empty()) return finish("failed: " + failure);

    // Best evaluated point (the optimiser's x may not have been evaluated last); a copy, since the
    // history grows below (an iterator into it would dangle after a reallocation).
    const InverseEvaluation best_point =
        *std::min_element(r.history.begin(), r.history.end(), [&](const auto& a, const auto& b) {
            return std::abs(a.mean - o.E_target) < std::abs(b.mean - o.E_target);
        });
    const InverseEvaluation* const best = &best_point;
    r.T_star = best->T_star;
    r.E_at_root = best->mean;
    r.E_at_root_err = best->error;
    const bool close = std::abs(best->mean - o.E_target) <= 2.0 * scale;
    const bool converged_code = code == nlopt::XTOL_REACHED || code == nlopt::FTOL_REACHED ||
                                code == nlopt::SUCCESS || code == nlopt::STOPVAL_REACHED ||
                                code == nlopt::ROUNDOFF_LIMITED;
    if (!(converged_code && close)) {
        if (code == nlopt::MAXEVAL_REACHED || r.evaluations >= o.max_evaluations) return finish("budget exhausted");
        return finish(fmt::format("failed: NLopt returned code {} with |E - E_target| = {:.3g} sigma", int(code),
                                  std::abs(best->mean - o.E_target) / scale));
    }

    // Local slope and bootstrap error (common replica indices at the root and at ln T* +- h).
    const double xr = std::log(r.T_star);
    const double h = std::max(4 * xtol(), 0.05);
    InverseEvaluation em, ep;
    try {
        em = evaluate(objective, std::exp(xr - h));
        ep = evaluate(objective, std::exp(xr + h));
        r.evaluations += 2;
        r.history.push_back(em);
        r.history.push_back(ep);
    } catch (const Interrupted&) {
        throw;
    } catch (const std::exception& e) {
        return finish(std::string("failed: ") + e.what());
    }
    slope_x = (ep.mean - em.mean) / (2 * h);
    if (!(std::abs(ep.mean - em.mean) > 2.0 * std::hypot(ep.error, em.error)))
        return finish("failed: dE/dT* is not resolved at the root (the objective is flat there)");
    r.slope = slope_x / r.T_star;  // dE/dT*
    const std::size_t n = best->replicas.size();
    Random rng(o.seed);
    std::vector<double> roots;
    for (int b = 0; b < o.bootstrap; ++b) {
        double m0 = 0, mm = 0, mp = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const std::size_t j = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * n));
            m0 += best->replicas[j];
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
    if (roots.size() > 1) {
        double m = 0, s2 = 0;
        for (double v : roots) m += v;
        m /= roots.size();
        for (double v : roots) s2 += (v - m) * (v - m);
        const double sx = std::sqrt(s2 / (roots.size() - 1));
        r.T_star_err = r.T_star * sx;  // d T* = T* d ln T*
    }
    r.converged = true;
    return finish("converged");
}

}  // namespace edwards
