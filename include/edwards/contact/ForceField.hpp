// The contact force loop, written once as a template over the contact model and the box.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "edwards/contact/Contact.hpp"
#include "edwards/contact/OverlapError.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/neighbor/ForEachContact.hpp"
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
    /// Flattened: every call in the pair loop (the kernel's visitors, the laws) is inlined; a
    /// contact visitor left out of line costs the frictional loop ~16% in instructions (callgrind).
    template <bool Virial>
    [[gnu::flatten]] ForceTotals compute_impl(Particles& p, const Box& box, double dt_history);
    struct Saved {
        std::int64_t a, b;  // ids, a < b
        Vec3 xi;            // oriented as the spring of a relative to b
        bool operator<(const Saved& o) const { return a < o.a || (a == o.a && b < o.b); }
    };
    void save_history(const Particles& p);
    void restore_history(const Particles& p);
    /// The velocity-dependent part of one contact: damping (which may lower fn, passed in as the
    /// Hertz force) and the tangential spring (advanced by v_t dt_history; its energy into e_t,
    /// its torques into p.torque). Returns the total force on i.
    Vec3 dissipative_force(Particles& p, const Box& box, const PairContact& c, const HertzNormal::Result& hz,
                           double& fn, double& e_t, double dt_history);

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
    double energy = 0, e_t = 0, worst = 0, fn_sum = 0, f_check = 0;
    std::size_t contacts = 0;
    Mat3 virial = Mat3::Zero();

    const PairKernel kernel(m_list, p);
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 fi = Vec3::Zero();
        for_each_contact_of(
            kernel, p, i,
            [&](const PairContact& c) {
                const auto hz = m_model.normal.evaluate(c.delta, c.R_eff);
                double fn = hz.force;
                energy += hz.energy;
                ++contacts;
                worst = std::max(worst, c.overlap_ratio());
                Vec3 F;
                if constexpr (Model::needs_velocity) {
                    F = dissipative_force(p, box, c, hz, fn, e_t, dt_history);
                } else {
                    F = fn * c.n;
                }
                fn_sum += fn;
                f_check += F.x() + F.y() + F.z();  // cheap non-finite detector when the virial is off
                fi += F;
                p.f[c.j] -= F;
                if constexpr (Virial) virial.noalias() += c.dr * F.transpose();
            },
            [&](const ListedPair& pr) {
                if constexpr (Model::needs_history) m_xi[pr.q].setZero();
            });
        p.f[i] += fi;
    }
    t.energy = energy;
    t.tangential_energy = e_t;
    t.virial = virial;
    t.contacts = contacts;
    t.normal_force_sum = fn_sum;
    t.max_overlap_ratio = worst;
    if (!(worst <= m_overlap_limit) || !std::isfinite(energy) || !std::isfinite(f_check) ||
        !virial.allFinite())
        throw_bad_pair("ForceField", m_list, p, m_overlap_limit, &p.f);
    return t;
}

template <class Model, class Box>
Vec3 ForceField<Model, Box>::dissipative_force(Particles& p, const Box& box, const PairContact& c,
                                               const HertzNormal::Result& hz, double& fn, double& e_t,
                                               [[maybe_unused]] double dt_history) {
    const std::size_t i = c.i, j = c.j;
    const Vec3 vrel = p.v[i] - p.v[j] + box.streaming_difference(c.dr);
    const double vn = vrel.dot(c.n);
    [[maybe_unused]] double root_mkn = 0;
    if constexpr (Model::damped) {
        root_mkn = ViscousDamping::root_mass_stiffness(effective_mass(p.mass[i], p.mass[j]), hz.stiffness);
        // Contacts never pull; written so that a NaN propagates (std::max would hide it).
        const double total = fn + m_model.damping.normal_from_root(root_mkn, vn);
        fn = total < 0.0 ? 0.0 : total;
    }
    Vec3 F = fn * c.n;
    if constexpr (Model::needs_history) {
        const MindlinTangential& law = m_model.tangential;
        const double li = c.Ri - 0.5 * c.delta, lj = c.Rj - 0.5 * c.delta;
        const Vec3 vt = vrel - vn * c.n - (li * p.omega[i] + lj * p.omega[j]).cross(c.n);
        Vec3& xi = m_xi[c.q];
        // The contact frame also turns with the mean spin about the normal (twist).
        law.advance_history(xi, c.n, 0.5 * (p.omega[i] + p.omega[j]).dot(c.n) * dt_history, vt, dt_history);
        const double kt = law.stiffness_ratio(m_model.normal) * hz.stiffness;
        Vec3 fd = Vec3::Zero();
        if constexpr (Model::damped) {
            const double root_ratio = law.root_stiffness_ratio(m_model.normal);
            fd = -m_model.damping.tangential_coefficient_from_root(root_mkn, root_ratio) * vt;
        }
        const Vec3 ft = law.force(xi, kt, fn, fd);
        e_t += 0.5 * kt * xi.squaredNorm();
        F += ft;
        const Vec3 nxft = c.n.cross(ft);
        p.torque[i] -= li * nxft;
        p.torque[j] -= lj * nxft;
    }
    return F;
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
