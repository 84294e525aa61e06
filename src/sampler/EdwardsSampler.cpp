// The sampler's non-template-hot parts: power iteration and time step, the T_aux = 0 descent
// (FIRE and Levenberg-Marquardt on E_jammed, the energy quench) and the Hessian report, instantiated
// for PeriodicBox and LeesEdwardsBox.
#include "edwards/sampler/EdwardsSampler.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/integrate/Fire.hpp"

namespace edwards {

namespace {

/// What fire_minimize reads of a pass: the minimised energy and the contact totals.
ForceTotals fire_totals(const JammedTotals& j, double energy) {
    ForceTotals t;
    t.energy = energy;
    t.contacts = j.contacts;
    t.normal_force_sum = j.normal_force_sum;
    t.max_overlap_ratio = j.max_overlap_ratio;
    return t;
}

/// fire_minimize's view of E_jammed: p.f = 2c H F = -grad E_jammed (the FIRE residual then reads
/// |2c H F|; the caller stops on max |F_a| instead).
template <class Box>
struct JammedDescentField {
    JammedEnergy<Box>& energy;
    JammedTotals last{};
    bool update(Particles& p, const Box& box) { return energy.update(p, box); }
    ForceTotals compute(Particles& p, const Box&, double, bool = true) {
        last = energy.compute(p, 0.0);
        return fire_totals(last, last.jammed_energy);
    }
};

/// fire_minimize's view of E: p.f = F (compensated sums, the same forces as the sampler's).
template <class Box>
struct EnergyField {
    JammedEnergy<Box>& energy;
    bool update(Particles& p, const Box& box) { return energy.update(p, box); }
    ForceTotals compute(Particles& p, const Box&, double, bool = true) {
        const JammedTotals j = energy.forces(p);
        for (std::size_t a = 0; a < p.size(); ++a) p.f[a] = energy.hertz_forces()[a];
        return fire_totals(j, j.energy);
    }
};

/// FIRE settings for a descent whose stiffest mode is omega_max^2 = w2: semi-implicit Euler is
/// stable below 2 / omega, so dt_max = 1 / omega_max.
FireParams descent_fire_params(double w2, double max_step, long max_iterations, double force_tol) {
    FireParams fp;
    fp.dt_max = w2 > 0 ? 1.0 / std::sqrt(w2) : 1.0;
    fp.dt_start = 0.1 * fp.dt_max;
    fp.dt_min = 1e-4 * fp.dt_max;
    fp.max_step = max_step;
    fp.max_iterations = max_iterations;
    fp.force_tol = force_tol;
    return fp;
}

}  // namespace

template <class Box>
double EdwardsSampler<Box>::omega_max_squared(double a, double b, int iterations) {
    const std::size_t n = m_p.size();
    bool fresh = true;
    for (const auto& v : m_mode)
        if (v.squaredNorm() > 0) fresh = false;
    if (fresh) {
        NormalGenerator g(0x5eed);
        for (auto& v : m_mode) g.fill3(v);
    }
    std::vector<Vec3> z(n), hz, hhz;
    double lambda = 0;
    for (int it = 0; it < iterations; ++it) {
        double norm2 = 0;
        for (const auto& v : m_mode) norm2 += v.squaredNorm();
        const double inv = 1.0 / std::sqrt(norm2);
        for (std::size_t k = 0; k < n; ++k) z[k] = (inv / std::sqrt(m_p.mass[k])) * m_mode[k];
        m_energy.hessian_product(z, hz);
        if (b != 0) m_energy.hessian_product(hz, hhz);
        double ray = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const Vec3 y =
                (b != 0 ? Vec3(a * hz[k] + b * hhz[k]) : Vec3(a * hz[k])) / std::sqrt(m_p.mass[k]);
            ray += y.dot(m_mode[k]) * inv;
            m_mode[k] = y;
        }
        lambda = ray;
    }
    return std::max(lambda, 0.0);
}

template <class Box>
double EdwardsSampler<Box>::choose_time_step() {
    if (m_prm.dt_fixed > 0) return m_dt = m_prm.dt_fixed;
    const int it = m_dt > 0 ? std::max(3, m_prm.power_iterations / 3) : m_prm.power_iterations;
    const double w2 = omega_max_squared(m_w, 2.0 * m_energy.c(), it);
    double dt = w2 > 0 ? m_prm.dt_safety * 2.0 / std::sqrt(w2) : m_prm.dt_max;
    if (!std::isfinite(dt)) {
        if (!std::isfinite(m_prm.dt_max))
            throw PhysicsError("EdwardsSampler: no contacts and no dt_max: the time step is undefined");
        dt = m_prm.dt_max;
    }
    m_dt = std::min(dt, m_prm.dt_max);
    return m_dt;
}

template <class Box>
void EdwardsSampler<Box>::minimise_jammed(const DescentParams& prm, DescentResult& res) {
    m_energy.update(m_p, m_box);
    m_totals = m_energy.compute(m_p, 0.0);
    if (prm.fire_max_iterations > 0 && residual_of(m_totals) >= prm.fire_force_tol) fire_jammed(prm, res);
    if (prm.newton && 3 * m_p.size() <= prm.newton_max_dof) newton_jammed(prm, res);
    m_energy.update(m_p, m_box);
    m_totals = m_energy.compute(m_p, 0.0);
}

template <class Box>
void EdwardsSampler<Box>::fire_jammed(const DescentParams& prm, DescentResult& res) {
    const double w2 = omega_max_squared(0.0, 2.0 * m_energy.c(), m_prm.power_iterations);
    // force_tol 0: the stop criterion below decides.
    const FireParams fp = descent_fire_params(w2, 1e-3, prm.fire_max_iterations, 0.0);
    JammedDescentField<Box> field{m_energy};
    const double tol = prm.fire_force_tol;
    auto stop = [&](const ForceTotals&) { return residual_of(field.last) < tol; };
    const FireResult fr = fire_minimize(m_p, m_box, field, fp, stop);
    res.fire_iterations += fr.iterations;
}

template <class Box>
void EdwardsSampler<Box>::newton_jammed(const DescentParams& prm, DescentResult& res) {
    const std::size_t dof = 3 * m_p.size();
    // Levenberg-Marquardt on the residual F (Jacobian -H): (H^2 + mu I) dx = H F, solved in the
    // eigenbasis of H (one dense decomposition per iteration, any number of mu trials). mu -> 0 is
    // Gauss-Newton, dx = H^+ F, quadratic near a balanced state; a large mu is a short gradient
    // step on E_jammed (-grad E_jammed = 2c H F). Zero modes of H (translations, rattlers) get no
    // step. Steps longer than newton_max_step are scaled down; a trial that overlaps beyond the
    // limit counts as a failure.
    double mu_rel = 1e-6;
    std::vector<double> history;
    for (int it = 0; it < prm.newton_max_iterations; ++it) {
        m_energy.update(m_p, m_box);
        m_totals = m_energy.forces(m_p);
        const double Ej = m_totals.jammed_energy;
        if (Ej == 0) break;
        // Stagnation (a minimum of |F|^2 with F != 0): less than 10% gained over 5 iterations.
        history.push_back(Ej);
        if (history.size() > 5 && Ej > 0.9 * history[history.size() - 6]) break;
        const Eigen::MatrixXd H = m_energy.dense_hessian(m_p.size());
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
        const Eigen::VectorXd& ev = es.eigenvalues();
        const double lmax = ev.cwiseAbs().maxCoeff();
        const double tol = prm.newton_zero_tol * lmax;
        Eigen::VectorXd F(dof);
        const auto& Fa = m_energy.hertz_forces();
        for (std::size_t a = 0; a < m_p.size(); ++a) F.segment<3>(3 * a) = Fa[a];
        const Eigen::VectorXd proj = es.eigenvectors().transpose() * F;
        const std::vector<Vec3> x0 = m_p.x;
        bool improved = false;
        for (int trial = 0; trial < 40 && !improved; ++trial) {
            const double mu = mu_rel * lmax * lmax;
            Eigen::VectorXd y(ev.size());
            for (Eigen::Index k = 0; k < ev.size(); ++k)
                y[k] = std::abs(ev[k]) > tol ? ev[k] * proj[k] / (ev[k] * ev[k] + mu) : 0.0;
            Eigen::VectorXd dx = es.eigenvectors() * y;
            double dmax = 0;
            for (std::size_t a = 0; a < m_p.size(); ++a)
                dmax = std::max(dmax, dx.segment<3>(3 * a).norm());
            if (dmax > prm.newton_max_step) dx *= prm.newton_max_step / dmax;
            for (std::size_t a = 0; a < m_p.size(); ++a) m_p.x[a] = x0[a] + dx.segment<3>(3 * a);
            try {
                m_energy.update(m_p, m_box);
                improved = m_energy.forces(m_p).jammed_energy < Ej;
            } catch (const PhysicsError&) {
                improved = false;
            }
            if (improved)
                mu_rel = std::max(mu_rel * 0.1, 1e-30);
            else
                mu_rel *= 10;
        }
        ++res.newton_iterations;
        if (!improved) {
            m_p.x = x0;  // no step lowers E_jammed: at the round-off floor (or stuck)
            m_energy.list().invalidate();
            m_energy.update(m_p, m_box);
            break;
        }
    }
}

template <class Box>
void EdwardsSampler<Box>::quench_energy(const DescentParams& prm, DescentResult& res) {
    m_energy.update(m_p, m_box);
    m_energy.forces(m_p);
    const double w2 = omega_max_squared(1.0, 0.0, m_prm.power_iterations);
    const FireParams fp = descent_fire_params(w2, 1e-2, prm.quench_max_iterations, prm.quench_force_tol);
    EnergyField<Box> field{m_energy};
    const FireResult fr = fire_minimize(m_p, m_box, field, fp);
    res.quench_iterations = fr.iterations;
    res.quenched = true;
}

template <class Box>
DescentResult EdwardsSampler<Box>::descend(const DescentParams& prm) {
    DescentResult res;
    set_weight(0.0);
    m_energy.update(m_p, m_box);
    m_totals = m_energy.compute(m_p, 0.0);
    res.E_start = m_totals.energy;
    res.E_jammed_start = m_totals.jammed_energy;
    res.residual_start = residual_of(m_totals);
    Random rng(12345);
    auto at_floor = [&] {
        res.floor = m_energy.round_off_floor(m_p, rng, 4);
        return m_totals.jammed_energy <= prm.floor_factor * res.floor;
    };
    if (prm.method != DescentMethod::energy) minimise_jammed(prm, res);
    res.at_floor = at_floor();
    if (!res.at_floor && prm.method != DescentMethod::jammed) {
        res.E_jammed_before_quench = m_totals.jammed_energy;
        res.residual_before_quench = residual_of(m_totals);
        quench_energy(prm, res);
        DescentParams polish = prm;
        polish.fire_max_iterations = 0;
        minimise_jammed(polish, res);
        res.at_floor = at_floor();
    }
    for (auto& v : m_p.v) v.setZero();
    res.E = m_totals.energy;
    res.E_jammed = m_totals.jammed_energy;
    res.residual = residual_of(m_totals);
    m_prev_x = m_p.x;
    return res;
}

template <class Box>
HessianReport EdwardsSampler<Box>::hessian(double zero_tol) {
    m_energy.update(m_p, m_box);
    m_energy.forces(m_p);
    const ContactStatistics cs = contact_statistics(m_p, m_energy.list(), 4);
    const Eigen::MatrixXd H = m_energy.dense_hessian(m_p.size(), &cs.rattler);
    std::vector<Eigen::Index> keep;
    for (std::size_t a = 0; a < m_p.size(); ++a)
        if (!cs.rattler[a])
            for (int d = 0; d < 3; ++d) keep.push_back(static_cast<Eigen::Index>(3 * a + d));
    HessianReport r;
    r.rattlers = m_p.size() - keep.size() / 3;
    r.dof = keep.size();
    r.zero_tol = zero_tol;
    r.Z_without_rattlers = cs.Z_without_rattlers;
    if (keep.empty()) return r;
    Eigen::MatrixXd Hb(keep.size(), keep.size());
    for (std::size_t a = 0; a < keep.size(); ++a)
        for (std::size_t b = 0; b < keep.size(); ++b) Hb(a, b) = H(keep[a], keep[b]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hb, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& ev = es.eigenvalues();
    r.lambda_max = ev.cwiseAbs().maxCoeff();
    const double tol = zero_tol * r.lambda_max;
    for (Eigen::Index k = 0; k < ev.size(); ++k) {
        if (ev[k] < -tol)
            ++r.negative;
        else if (ev[k] <= tol)
            ++r.zero;
        if (std::abs(ev[k]) > tol) {
            r.mean_log_lambda += std::log(std::abs(ev[k]));
            ++r.nonzero;
        }
        if (k < 10) r.lowest.push_back(ev[k]);
    }
    if (r.nonzero > 0) r.mean_log_lambda /= r.nonzero;
    return r;
}

#define EDWARDS_INSTANTIATE_SAMPLER(Box)                                                              \
    template double EdwardsSampler<Box>::omega_max_squared(double, double, int);                      \
    template double EdwardsSampler<Box>::choose_time_step();                                          \
    template void EdwardsSampler<Box>::minimise_jammed(const DescentParams&, DescentResult&);         \
    template void EdwardsSampler<Box>::fire_jammed(const DescentParams&, DescentResult&);             \
    template void EdwardsSampler<Box>::newton_jammed(const DescentParams&, DescentResult&);           \
    template void EdwardsSampler<Box>::quench_energy(const DescentParams&, DescentResult&);           \
    template DescentResult EdwardsSampler<Box>::descend(const DescentParams&);                        \
    template HessianReport EdwardsSampler<Box>::hessian(double);

EDWARDS_INSTANTIATE_SAMPLER(PeriodicBox)
EDWARDS_INSTANTIATE_SAMPLER(LeesEdwardsBox)
#undef EDWARDS_INSTANTIATE_SAMPLER

}  // namespace edwards
