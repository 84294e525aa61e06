// Quench to force balance: FIRE on the Hertz energy, rattlers out of contact, Newton on the dense Hessian.
#include "edwards/enumerate/Quench.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/integrate/Fire.hpp"
#include "edwards/sampler/JammedEnergy.hpp"

namespace edwards {

namespace {

using Energy = JammedEnergy<PeriodicBox>;

/// fire_minimize's view of E: p.f = F.
struct HertzField {
    Energy& energy;
    bool update(Particles& p, const PeriodicBox& box) { return energy.update(p, box); }
    ForceTotals compute(Particles& p, const PeriodicBox&, double, bool = true) {
        const JammedTotals j = energy.forces(p);
        for (std::size_t a = 0; a < p.size(); ++a) p.f[a] = energy.hertz_forces()[a];
        ForceTotals t;
        t.energy = j.energy;
        t.contacts = j.contacts;
        t.normal_force_sum = j.normal_force_sum;
        t.max_overlap_ratio = j.max_overlap_ratio;
        return t;
    }
};

double residual_of(const JammedTotals& t) {
    const double fbar = t.mean_contact_force();
    return fbar > 0 ? t.max_force / fbar : t.max_force;
}

/// Gershgorin bound on the largest eigenvalue of M^{-1/2} H M^{-1/2} at the last force pass.
double omega_max_squared(const Energy& e, const Particles& p) {
    std::vector<double> row(p.size(), 0.0);
    for (const JammedContact& k : e.contacts()) {
        const double b = k.kn + std::abs(k.f_over_r);  // largest |eigenvalue| of the pair block
        row[k.i] += 2 * b;
        row[k.j] += 2 * b;
    }
    double w2 = 0;
    for (std::size_t a = 0; a < p.size(); ++a) w2 = std::max(w2, row[a] / p.mass[a]);
    return w2;
}

long fire_stage(Particles& p, PeriodicBox box, Energy& e, double tol, long max_iterations) {
    e.update(p, box);
    e.forces(p);
    const double w2 = omega_max_squared(e, p);
    FireParams fp;
    fp.dt_max = w2 > 0 ? 1.0 / std::sqrt(w2) : 1.0;  // semi-implicit Euler is stable below 2 / omega
    fp.dt_start = 0.1 * fp.dt_max;
    fp.dt_min = 1e-4 * fp.dt_max;
    fp.max_step = 0.05;
    fp.max_iterations = max_iterations;
    fp.force_tol = tol;
    HertzField field{e};
    return fire_minimize(p, box, field, fp).iterations;
}

/// Moves rattlers that still touch along their net force, out of contact (at most 2x their
/// deepest overlap). Returns true if any moved.
bool free_rattlers(Particles& p, const PeriodicBox& box, Energy& e) {
    e.update(p, box);
    e.forces(p);
    const ContactStatistics cs = contact_statistics(p, e.list(), 4);
    std::vector<double> deepest(p.size(), 0.0);
    const auto& list = e.list();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = list.start()[i]; q < list.start()[i + 1]; ++q) {
            const auto j = list.partner()[q];
            const Vec3 dr = p.x[i] - p.x[j] - list.images().shift(list.image_index()[q]);
            const double delta = p.radius[i] + p.radius[j] - dr.norm();
            if (delta > 0) {
                deepest[i] = std::max(deepest[i], delta);
                deepest[j] = std::max(deepest[j], delta);
            }
        }
    bool moved = false;
    for (std::size_t a = 0; a < p.size(); ++a) {
        const Vec3& F = e.hertz_forces()[a];
        if (!cs.rattler[a] || deepest[a] == 0 || F.norm() == 0) continue;
        p.x[a] += (2.0 * deepest[a] / F.norm()) * F;
        moved = true;
    }
    return moved;
}

/// Newton on F(x) = 0 from the current state (the polish of quench_to_balance, see Quench.hpp),
/// with the energy's list as it stands; fills the residual history, iterations and residual.
void newton_polish(Particles& p, const PeriodicBox& box, Energy& e, const QuenchParams& prm, QuenchResult& res) {
    e.set_compensated(true);
    const std::size_t n = p.size();
    auto evaluate = [&]() {
        e.update(p, box);
        return e.forces(p);
    };
    JammedTotals t = evaluate();
    for (int it = 0;; ++it) {
        res.residual = residual_of(t);
        res.newton_residuals.push_back(res.residual);
        if (t.contacts == 0) {
            res.no_contacts = true;
            res.residual = t.max_force;
            break;
        }
        if (res.residual <= prm.force_tol || it >= prm.newton_max_iterations) break;
        const Eigen::MatrixXd H = e.dense_hessian(n);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
        const Eigen::VectorXd& ev = es.eigenvalues();
        const double tol = prm.newton_zero_tol * ev.cwiseAbs().maxCoeff();
        Eigen::VectorXd F(3 * n);
        for (std::size_t a = 0; a < n; ++a) F.segment<3>(3 * a) = e.hertz_forces()[a];
        Eigen::VectorXd y = es.eigenvectors().transpose() * F;
        for (Eigen::Index k = 0; k < ev.size(); ++k) y[k] = std::abs(ev[k]) > tol ? y[k] / ev[k] : 0.0;
        const Eigen::VectorXd dx = es.eigenvectors() * y;
        const double f2 = F.squaredNorm();
        const std::vector<Vec3> x0 = p.x;
        bool improved = false;
        double step = 1.0;
        for (int trial = 0; trial < 30 && !improved; ++trial, step *= 0.5) {
            for (std::size_t a = 0; a < n; ++a) p.x[a] = x0[a] + step * dx.segment<3>(3 * a);
            t = evaluate();
            double g2 = 0;
            for (const Vec3& f : e.hertz_forces()) g2 += f.squaredNorm();
            improved = g2 < f2;
        }
        ++res.newton_iterations;
        if (!improved) {  // at the round-off floor: keep the best point
            p.x = x0;
            t = evaluate();
            res.residual = residual_of(t);
            break;
        }
    }
}

}  // namespace

QuenchResult quench_to_balance(Particles& p, const PeriodicBox& box, const HertzNormal& law,
                               const QuenchParams& prm) {
    QuenchResult res;
    Energy e(law, 1.0, prm.skin);
    e.set_overlap_limit(std::numeric_limits<double>::infinity());  // random starts overlap
    res.fire_iterations += fire_stage(p, box, e, 1e-2, prm.fire_max_iterations);
    res.fire_iterations += fire_stage(p, box, e, prm.fire_force_tol, prm.fire_max_iterations);
    for (int k = 0; k < 3 && free_rattlers(p, box, e); ++k) {
    }

    newton_polish(p, box, e, prm, res);
    res.converged = res.no_contacts ? res.residual == 0 : res.residual <= prm.force_tol;
    return res;
}

QuenchResult polish_to_balance(Particles& p, const PeriodicBox& box, const HertzNormal& law, const QuenchParams& prm) {
    QuenchResult res;
    Energy e(law, 1.0, prm.skin);
    e.set_overlap_limit(std::numeric_limits<double>::infinity());
    newton_polish(p, box, e, prm, res);
    res.converged = res.no_contacts ? res.residual == 0 : res.residual <= prm.force_tol;
    return res;
}

}  // namespace edwards
