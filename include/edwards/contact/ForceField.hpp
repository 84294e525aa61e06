// The contact force loop, written once as a template over the contact model and the box.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "edwards/contact/Contact.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/neighbor/NeighborList.hpp"

namespace edwards {

/// Totals of one force evaluation (reduced units).
struct ForceTotals {
    double energy = 0;          ///< Hertz elastic energy E = sum_c V(delta_c) [G d^3]
    double tangential_energy = 0;  ///< sum_c k_t |xi|^2 / 2 [G d^3] (frictional models)
    Mat3 virial = Mat3::Zero(); ///< sum_c r_ij (x) F_ij [G d^3]; stress = virial / V
    std::size_t contacts = 0;   ///< pairs with delta > 0
    double normal_force_sum = 0;   ///< sum_c F_n [G d^2] (for the mean contact force)
    double max_overlap_ratio = 0;  ///< max delta / min(R_i, R_j)
};

/// Owns the neighbour list and (for frictional models) the contact histories,
/// aligned with the list and carried over at every rebuild by particle id.
template <class Model, class Box>
class ForceField {
public:
    using model_type = Model;

    ForceField(Model model, double skin) : m_model(model), m_list(skin) {}

    const Model& model() const { return m_model; }
    Model& model() { return m_model; }
    NeighborList& list() { return m_list; }
    const NeighborList& list() const { return m_list; }
    /// Tangential springs, one per listed pair; empty for models without history.
    const std::vector<Vec3>& history() const { return m_xi; }
    std::vector<Vec3>& history() { return m_xi; }
    /// Overlaps beyond this fraction of the smaller radius stop the run.
    void set_overlap_limit(double fraction) { m_overlap_limit = fraction; }

    /// Bring the neighbour list up to date (carrying histories across a rebuild).
    /// Returns true if the list was rebuilt.
    bool update(Particles& p, const Box& box) {
        if (!m_list.needs_rebuild(p, box)) {
            m_list.refresh(box);
            return false;
        }
        if constexpr (Model::needs_history) save_history(p);
        m_list.build(p, box);
        if constexpr (Model::needs_history) restore_history(p);
        return true;
    }

    /// Forces (and torques) into p.f (p.torque); tangential springs advance by
    /// v_t dt_history (pass 0 to evaluate without advancing them). The virial
    /// (9 products per contact) is accumulated only when `virial` is true; the
    /// energy and contact count always are.
    ForceTotals compute(Particles& p, const Box& box, double dt_history, bool virial = true) {
        return virial ? compute_impl<true>(p, box, dt_history) : compute_impl<false>(p, box, dt_history);
    }

private:
    template <bool Virial>
    ForceTotals compute_impl(Particles& p, const Box& box, double dt_history);
    struct Saved {
        std::int64_t a, b;  // ids, a < b
        Vec3 xi;            // oriented as the spring of a relative to b
        bool operator<(const Saved& o) const { return a < o.a || (a == o.a && b < o.b); }
    };
    void save_history(const Particles& p);
    void restore_history(const Particles& p);
    [[noreturn]] void fail(const Particles& p, std::size_t i, std::size_t j, double delta) const;

    Model m_model;
    NeighborList m_list;
    std::vector<Vec3> m_xi;
    std::vector<Saved> m_saved;
    double m_overlap_limit = 0.5;
};

template <class Model, class Box>
template <bool Virial>
ForceTotals ForceField<Model, Box>::compute_impl(Particles& p, const Box& box, double dt_history) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) p.f[i].setZero();
    if constexpr (Model::needs_rotation)
        for (std::size_t i = 0; i < n; ++i) p.torque[i].setZero();

    ForceTotals t;
    const auto& start = m_list.start();
    const auto& partner = m_list.partner();
    const auto& img = m_list.image_index();
    const ImageTable& images = m_list.images();
    double energy = 0, e_t = 0, worst = 0, fn_sum = 0, f_check = 0;
    std::size_t contacts = 0;
    Mat3 virial = Mat3::Zero();

    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 xi_pos = p.x[i];
        const double Ri = p.radius[i];
        Vec3 fi = Vec3::Zero();
        for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
            const std::uint32_t j = partner[q];
            const Vec3 dr = xi_pos - p.x[j] - images.shift(img[q]);
            const double Rj = p.radius[j];
            const double sigma = Ri + Rj;
            const double r2 = dr.squaredNorm();
            if (r2 >= sigma * sigma) {
                if constexpr (Model::needs_history) m_xi[q].setZero();
                continue;
            }
            const double r = std::sqrt(r2);
            const double delta = sigma - r;
            const Vec3 nrm = dr / r;
            const double R_eff = Ri * Rj / sigma;
            const auto hz = m_model.normal.evaluate(delta, R_eff);
            double fn = hz.force;
            energy += hz.energy;
            ++contacts;
            worst = std::max(worst, delta / std::min(Ri, Rj));

            Vec3 F;
            if constexpr (Model::needs_velocity) {
                const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
                const Vec3 vrel = p.v[i] - p.v[j] + box.streaming_difference(dr);
                const double vn = vrel.dot(nrm);
                // sqrt(m* k_n): one square root serves the normal and (k_t / k_n is a material
                // constant) the tangential damping.
                [[maybe_unused]] double root_mkn = 0;
                if constexpr (Model::damped) {
                    root_mkn = std::sqrt(m_eff * hz.stiffness);
                    // Contacts never pull; written so that a NaN propagates (std::max would hide it).
                    const double total = fn - m_model.damping.gamma_n * root_mkn * vn;
                    fn = total < 0.0 ? 0.0 : total;
                }
                F = fn * nrm;
                if constexpr (Model::needs_history) {
                    const double li = Ri - 0.5 * delta, lj = Rj - 0.5 * delta;
                    const Vec3 vt = vrel - vn * nrm - (li * p.omega[i] + lj * p.omega[j]).cross(nrm);
                    Vec3& xi = m_xi[q];
                    MindlinTangential::rotate_history(xi, nrm);
                    // The contact frame also turns with the mean spin about the normal (twist).
                    MindlinTangential::twist_history(xi, nrm, 0.5 * (p.omega[i] + p.omega[j]).dot(nrm) * dt_history);
                    xi += vt * dt_history;
                    const double kt = m_model.tangential.stiffness_ratio(m_model.normal) * hz.stiffness;
                    Vec3 fd = Vec3::Zero();
                    if constexpr (Model::damped)
                        fd = -(m_model.damping.gamma_t * root_mkn *
                               m_model.tangential.root_stiffness_ratio(m_model.normal)) * vt;
                    const Vec3 ft = m_model.tangential.force(xi, kt, fn, fd);
                    e_t += 0.5 * kt * xi.squaredNorm();
                    F += ft;
                    const Vec3 nxft = nrm.cross(ft);
                    p.torque[i] -= li * nxft;
                    p.torque[j] -= lj * nxft;
                }
            } else {
                F = fn * nrm;
            }
            fn_sum += fn;
            f_check += F.x() + F.y() + F.z();  // cheap non-finite detector when the virial is off
            fi += F;
            p.f[j] -= F;
            if constexpr (Virial) virial.noalias() += dr * F.transpose();
        }
        p.f[i] += fi;
    }
    t.energy = energy;
    t.tangential_energy = e_t;
    t.virial = virial;
    t.contacts = contacts;
    t.normal_force_sum = fn_sum;
    t.max_overlap_ratio = worst;
    if (!(worst <= m_overlap_limit) || !std::isfinite(energy) || !std::isfinite(f_check) || !virial.allFinite()) {
        // Cold path: name the offending pair. First a pair beyond the overlap limit (coincident
        // pairs included), then a pair with a non-finite separation, then a non-finite force.
        for (int pass = 0; pass < 3; ++pass)
            for (std::size_t i = 0; i < n; ++i)
                for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
                    const std::uint32_t j = partner[q];
                    const Vec3 dr = p.x[i] - p.x[j] - images.shift(img[q]);
                    const double delta = p.radius[i] + p.radius[j] - dr.norm();
                    const bool bad = pass == 0 ? delta / std::min(p.radius[i], p.radius[j]) > m_overlap_limit
                                   : pass == 1 ? !std::isfinite(delta)
                                               : delta > 0 && (!p.f[i].allFinite() || !p.f[j].allFinite());
                    if (bad) fail(p, i, j, delta);
                }
        throw PhysicsError("ForceField: non-finite force or energy (no single pair identified; "
                           "check velocities and positions for NaN)");
    }
    return t;
}

template <class Model, class Box>
void ForceField<Model, Box>::fail(const Particles& p, std::size_t i, std::size_t j, double delta) const {
    throw PhysicsError(fmt::format(
        "ForceField: pair (id {}, id {}) has overlap delta = {:.6g} d = {:.4g} of the smaller radius "
        "(limit {}), force on id {} = ({:.6g}, {:.6g}, {:.6g}); positions ({:.6g}, {:.6g}, {:.6g}) and "
        "({:.6g}, {:.6g}, {:.6g})",
        p.id[i], p.id[j], delta, delta / std::min(p.radius[i], p.radius[j]), m_overlap_limit, p.id[i],
        p.f[i].x(), p.f[i].y(), p.f[i].z(), p.x[i].x(), p.x[i].y(), p.x[i].z(), p.x[j].x(), p.x[j].y(),
        p.x[j].z()));
}

template <class Model, class Box>
void ForceField<Model, Box>::save_history(const Particles& p) {
    m_saved.clear();
    const auto& start = m_list.start();
    const auto& partner = m_list.partner();
    for (std::size_t i = 0; i + 1 < start.size() && i < p.size(); ++i)
        for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
            if (q >= m_xi.size() || m_xi[q].squaredNorm() == 0.0) continue;
            const std::int64_t a = p.id[i], b = p.id[partner[q]];
            if (a < b) m_saved.push_back({a, b, m_xi[q]});
            else m_saved.push_back({b, a, -m_xi[q]});
        }
    std::sort(m_saved.begin(), m_saved.end());
}

template <class Model, class Box>
void ForceField<Model, Box>::restore_history(const Particles& p) {
    m_xi.assign(m_list.pair_count(), Vec3::Zero());
    if (m_saved.empty()) return;
    const auto& start = m_list.start();
    const auto& partner = m_list.partner();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
            const std::int64_t a = p.id[i], b = p.id[partner[q]];
            const Saved key{std::min(a, b), std::max(a, b), Vec3::Zero()};
            auto it = std::lower_bound(m_saved.begin(), m_saved.end(), key);
            if (it != m_saved.end() && it->a == key.a && it->b == key.b) m_xi[q] = a < b ? it->xi : Vec3(-it->xi);
        }
}

}  // namespace edwards
