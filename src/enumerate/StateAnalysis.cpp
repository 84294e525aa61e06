// Analysis of a force-balanced state: contacts with every image, rattlers, backbone spectrum, kind.
#include "edwards/enumerate/StateAnalysis.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "edwards/analysis/ContactNetwork.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/sampler/JammedEnergy.hpp"

namespace edwards {

std::vector<double> StateAnalysis::nonzero_eigenvalues() const {
    std::vector<double> out;
    const double tol = zero_tol * lambda_max;
    for (double l : eigenvalues)
        if (std::abs(l) > tol) out.push_back(l);
    return out;
}

StateAnalysis analyse_state(const Particles& p_in, const PeriodicBox& box, const HertzNormal& law, double zero_tol,
                            double skin) {
    if (p_in.size() > enumeration_dense_limit)
        throw InputError(fmt::format("analyse_state: N = {} exceeds the dense-Hessian limit {}", p_in.size(),
                                     enumeration_dense_limit));
    Particles p = p_in;
    JammedEnergy<PeriodicBox> e(law, 1.0, skin);
    e.set_overlap_limit(std::numeric_limits<double>::infinity());
    e.set_compensated(true);
    e.update(p, box);
    const JammedTotals t = e.forces(p);
    StateAnalysis s;
    s.E = t.energy;
    s.contacts = t.contacts;
    s.max_force = t.max_force;
    s.mean_contact_force = t.mean_contact_force();
    s.residual = s.mean_contact_force > 0 ? t.max_force / s.mean_contact_force : t.max_force;
    s.zero_tol = zero_tol;

    // Virial pressure: every contact pushes its pair apart with F_n along dr.
    const auto& list = e.list();
    double virial = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto q = list.start()[i]; q < list.start()[i + 1]; ++q) {
            const auto j = list.partner()[q];
            const Vec3 dr = (p.x[i] - p.x[j]) - list.images().shift(list.image_index()[q]);
            const double sigma = p.radius[i] + p.radius[j];
            const double r = dr.norm();
            if (r >= sigma) continue;
            virial += law.evaluate(sigma - r, p.radius[i] * p.radius[j] / sigma).force * r;
        }
    s.P = virial / (3.0 * box.volume());

    const ContactStatistics cs = contact_statistics(p, list, 4);
    s.rattler = cs.rattler;
    for (auto r : s.rattler) s.rattlers += r;
    s.backbone = p.size() - s.rattlers;
    s.Z_backbone = cs.Z_without_rattlers;
    if (s.backbone == 0) return s;  // unjammed

    const Eigen::MatrixXd H = e.dense_hessian(p.size(), &cs.rattler);
    std::vector<Eigen::Index> keep;
    for (std::size_t a = 0; a < p.size(); ++a)
        if (!cs.rattler[a])
            for (int d = 0; d < 3; ++d) keep.push_back(static_cast<Eigen::Index>(3 * a + d));
    const auto m = static_cast<Eigen::Index>(keep.size());
    Eigen::MatrixXd Hb(m, m);
    for (Eigen::Index a = 0; a < m; ++a)
        for (Eigen::Index b = 0; b < m; ++b) Hb(a, b) = H(keep[a], keep[b]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hb, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd& ev = es.eigenvalues();
    s.eigenvalues.assign(ev.data(), ev.data() + ev.size());
    s.lambda_max = ev.cwiseAbs().maxCoeff();
    const double tol = zero_tol * s.lambda_max;
    for (double l : s.eigenvalues) {
        if (l < -tol)
            ++s.negative;
        else if (l <= tol)
            ++s.zero;
        if (std::abs(l) > tol) {
            s.ln_det_H += std::log(std::abs(l));
            ++s.nonzero;
        }
    }
    if (s.negative > 0)
        s.kind = StateKind::saddle;
    else if (s.zero == 3)
        s.kind = StateKind::rigid;
    else
        s.kind = StateKind::floppy;
    return s;
}

}  // namespace edwards
