// The contact force loop, written once as a template over the contact model and the box; on the system
// threads, with the same bits as on one.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "edwards/contact/Contact.hpp"
#include "edwards/contact/OverlapError.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/SystemThreads.hpp"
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
    ///
    /// Chunks and threads. For N > chunk_rows the rows of the half list are split into fixed chunks
    /// (chunk_rows each), and the pass runs chunk by chunk, on the system threads or on one:
    ///  1. each chunk zeroes its particles' forces and runs its rows in order; a contact whose partner
    ///     j lies in the same chunk is added to j at once (as in the plain loop), one whose partner lies
    ///     in a later chunk stores its force (and the torque on j) for later;
    ///  2. each chunk then subtracts, particle by particle, the stored forces of the pairs that list
    ///     its particles from earlier chunks, in list order (a reverse list of those pairs).
    /// No chunk writes another's particles, and the order of every sum is fixed by the chunks, so the
    /// result is the same for any thread count. Totals are summed per chunk, then over chunks in
    /// order. For N <= chunk_rows (one chunk) this is the plain serial loop, bit for bit.
    ForceTotals compute(Particles& p, const Box& box, double dt_history, bool virial = true) {
        return virial ? compute_impl<true>(p, box, dt_history) : compute_impl<false>(p, box, dt_history);
    }

private:
    /// One chunk's totals.
    struct Partial {
        double energy = 0, e_t = 0, fn_sum = 0, f_check = 0, worst = 0;
        std::size_t contacts = 0;
        Mat3 virial = Mat3::Zero();
    };
    /// Ratios of the laws' constants, computed once per pass (with the laws' own expressions, so
    /// the same bits as per contact; the loop's stores to double arrays would keep the compiler from
    /// hoisting them, and each costs a division or a square root).
    struct LawConstants {
        double kt_ratio = 0;    ///< k_t / k_n
        double root_ratio = 0;  ///< sqrt(k_t / k_n)
    };
    /// The torques of one contact on i and on j (subtracted from each).
    struct PairTorque {
        Vec3 i = Vec3::Zero(), j = Vec3::Zero();
    };
    template <bool Virial>
    ForceTotals compute_impl(Particles& p, const Box& box, double dt_history);
    /// Flattened: every call in the pair loop (the kernel's visitors, the laws) is inlined; a
    /// contact visitor left out of line costs the frictional loop ~16% in instructions (callgrind).
    /// Step 1 for one chunk: its rows; pairs whose partner lies in a later chunk are stored.
    template <bool Virial>
    [[gnu::flatten]] void row_pass(Particles& p, const Box& box, double dt_history, std::size_t chunk, Partial& s);
    /// Step 2 for one chunk: the stored forces (and torques) of pairs from earlier chunks.
    void gather(Particles& p, std::size_t chunk) const;
    /// The reverse list of the pairs that cross chunks (for each particle, those from earlier
    /// chunks that list it, in list order), for this build.
    void build_reverse();
    /// R* and m* of every listed pair, for this build.
    void build_pair_constants(const Particles& p);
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
    Vec3 dissipative_force(const Model& model, const Particles& p, const Box& box, const PairContact& c,
                           const HertzNormal::Result& hz, const LawConstants& k, double& fn, double& e_t,
                           double dt_history, PairTorque& torque);

    Model m_model;
    NeighborList m_list;
    std::vector<Vec3> m_xi;
    std::vector<Saved> m_saved;
    double m_overlap_limit = 0.5;
    // Threaded passes: per-chunk totals, stored pair forces and torques, the reverse list.
    std::vector<Partial> m_partial;
    std::vector<Vec3> m_pair_f, m_pair_tj;  // force and torque on j of pairs that cross chunks
    std::vector<std::uint32_t> m_rev_start, m_rev_q;
    std::uint64_t m_rev_stamp = 0;  // the list stamp the reverse list belongs to (0: none)
    // Per-pair constants of this list build (R*, and m* for damped models): computed once per build
    // with the expressions the loop used to evaluate per contact, so they are the same bits.
    std::vector<double> m_reff, m_meff;
    std::uint64_t m_const_stamp = 0;
};

template <class Model, class Box>
template <bool Virial>
ForceTotals ForceField<Model, Box>::compute_impl(Particles& p, const Box& box, double dt_history) {
    const std::size_t n = p.size();
    build_pair_constants(p);
    const std::size_t chunks = chunk_count(n);
    m_partial.assign(chunks, Partial{});
    if (chunks <= 1) {
        if (chunks == 1) row_pass<Virial>(p, box, dt_history, 0, m_partial[0]);
    } else {
        build_reverse();
        m_pair_f.resize(m_list.pair_count());
        if constexpr (Model::needs_rotation) m_pair_tj.resize(m_list.pair_count());
        for_each_chunk(n, [&](std::size_t c) { row_pass<Virial>(p, box, dt_history, c, m_partial[c]); });
        for_each_chunk(n, [&](std::size_t c) { gather(p, c); });
    }

    ForceTotals t;
    double f_check = 0, worst = 0;
    for (const Partial& s : m_partial) {
        t.energy += s.energy;
        t.tangential_energy += s.e_t;
        t.normal_force_sum += s.fn_sum;
        f_check += s.f_check;
        worst = std::max(worst, s.worst);
        t.contacts += s.contacts;
        if constexpr (Virial) t.virial += s.virial;
    }
    t.max_overlap_ratio = worst;
    if (!(worst <= m_overlap_limit) || !std::isfinite(t.energy) || !std::isfinite(f_check) ||
        !t.virial.allFinite())
        throw_bad_pair("ForceField", m_list, p, m_overlap_limit, &p.f);
    return t;
}

template <class Model, class Box>
template <bool Virial>
void ForceField<Model, Box>::row_pass(Particles& p, const Box& box, double dt_history, std::size_t chunk,
                                      Partial& s) {
    const std::size_t begin = chunk_begin(chunk), end = chunk_end(chunk, p.size());
    for (std::size_t k = begin; k < end; ++k) p.f[k].setZero();
    if constexpr (Model::needs_rotation)
        for (std::size_t k = begin; k < end; ++k) p.torque[k].setZero();
    double energy = 0, e_t = 0, worst = 0, fn_sum = 0, f_check = 0;
    // The overlap ratio delta / min(R_i, R_j) is divided out only for a contact that may exceed the
    // largest so far: skipping those with delta < (1 - 1e-15) worst min(R_i, R_j) (rounded) leaves the
    // maximum of the rounded ratios unchanged, bit for bit, and saves a division per contact.
    double worst_guard = 0;
    std::size_t contacts = 0;
    Mat3 virial = Mat3::Zero();
    const double* reff = m_reff.data();
    [[maybe_unused]] LawConstants k;
    if constexpr (Model::needs_history) {
        k.kt_ratio = m_model.tangential.stiffness_ratio(m_model.normal);
        k.root_ratio = m_model.tangential.root_stiffness_ratio(m_model.normal);
    }

    // The laws' parameters as a local copy: the loop's stores to double arrays would otherwise make the
    // compiler reload each of them at every contact.
    const Model model = m_model;
    const PairKernel kernel(m_list, p);
    for (std::size_t i = begin; i < end; ++i) {
        Vec3 fi = Vec3::Zero();
        // The torque on i in a register over its row, as fi: the same subtractions in the same order as
        // p.torque[i] -= ... at each contact (a self-image pair, j == i, subtracts both of its torques here).
        [[maybe_unused]] Vec3 ti;
        if constexpr (Model::needs_rotation) ti = p.torque[i];
        for_each_contact_of(
            kernel, p, i,
            [&](const PairContact& c) {
                const auto hz = model.normal.evaluate(c.delta, reff[c.q]);
                double fn = hz.force;
                energy += hz.energy;
                ++contacts;
                if (const double min_r = std::min(c.Ri, c.Rj); c.delta >= worst_guard * min_r) {
                    worst = std::max(worst, c.delta / min_r);
                    worst_guard = worst * (1.0 - 1e-15);
                }
                Vec3 F;
                [[maybe_unused]] PairTorque tq;
                if constexpr (Model::needs_velocity) {
                    F = dissipative_force(model, p, box, c, hz, k, fn, e_t, dt_history, tq);
                } else {
                    F = fn * c.n;
                }
                fn_sum += fn;
                f_check += F.x() + F.y() + F.z();  // cheap non-finite detector when the virial is off
                fi += F;
                if constexpr (Model::needs_rotation) ti -= tq.i;
                if (c.j < end) {  // j in this chunk (j >= i in a half list)
                    p.f[c.j] -= F;
                    if constexpr (Model::needs_rotation) {
                        if (c.j == i) ti -= tq.j;
                        else p.torque[c.j] -= tq.j;
                    }
                } else {
                    m_pair_f[c.q] = F;
                    if constexpr (Model::needs_rotation) m_pair_tj[c.q] = tq.j;
                }
                if constexpr (Virial) virial.noalias() += c.dr * F.transpose();
            },
            [&](const ListedPair& pr) {
                if constexpr (Model::needs_history) m_xi[pr.q].setZero();
                // A separated pair that crosses chunks stores +0: x - (+0) is x for every x (-0 and
                // NaN included), so step 2 may subtract it as if the pair had been skipped.
                if (pr.j >= end) {
                    m_pair_f[pr.q].setZero();
                    if constexpr (Model::needs_rotation) m_pair_tj[pr.q].setZero();
                }
            });
        p.f[i] += fi;
        if constexpr (Model::needs_rotation) p.torque[i] = ti;
    }
    s.energy = energy;
    s.e_t = e_t;
    s.fn_sum = fn_sum;
    s.f_check = f_check;
    s.worst = worst;
    s.contacts = contacts;
    if constexpr (Virial) s.virial = virial;
}

template <class Model, class Box>
void ForceField<Model, Box>::gather(Particles& p, std::size_t chunk) const {
    for (std::size_t k = chunk_begin(chunk), end = chunk_end(chunk, p.size()); k < end; ++k) {
        Vec3 f = p.f[k];
        [[maybe_unused]] Vec3 t;
        if constexpr (Model::needs_rotation) t = p.torque[k];
        for (std::uint32_t r = m_rev_start[k]; r < m_rev_start[k + 1]; ++r) {
            const std::uint32_t q = m_rev_q[r];
            f -= m_pair_f[q];
            if constexpr (Model::needs_rotation) t -= m_pair_tj[q];
        }
        p.f[k] = f;
        if constexpr (Model::needs_rotation) p.torque[k] = t;
    }
}

template <class Model, class Box>
void ForceField<Model, Box>::build_pair_constants(const Particles& p) {
    if (m_const_stamp == m_list.stamp()) return;
    const std::uint32_t* start = m_list.start().data();
    const std::uint32_t* partner = m_list.partner().data();
    m_reff.resize(m_list.pair_count());
    if constexpr (Model::damped) m_meff.resize(m_list.pair_count());
    for_each_chunk(p.size(), [&](std::size_t c) {
        for (std::size_t i = chunk_begin(c), e = chunk_end(c, p.size()); i < e; ++i)
            for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
                const std::uint32_t j = partner[q];
                m_reff[q] = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);  // as PairContact::R_eff
                if constexpr (Model::damped) m_meff[q] = effective_mass(p.mass[i], p.mass[j]);
            }
    });
    m_const_stamp = m_list.stamp();
}

template <class Model, class Box>
void ForceField<Model, Box>::build_reverse() {
    // Rebuilt after every list build (and after a checkpoint load, which replaces the arrays).
    if (m_rev_stamp == m_list.stamp()) return;
    const auto& start = m_list.start();
    const auto& partner = m_list.partner();
    const std::size_t n = start.size() - 1;
    // Pair q of row i crosses when its partner lies beyond i's chunk.
    std::vector<std::uint8_t> crosses(partner.size(), 0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::uint32_t q = start[i]; q < start[i + 1]; ++q)
            crosses[q] = partner[q] >= chunk_end(i / chunk_rows, n);
    m_rev_start.assign(n + 1, 0);
    for (std::uint32_t q = 0; q < partner.size(); ++q)
        if (crosses[q]) ++m_rev_start[partner[q] + 1];
    for (std::size_t k = 0; k < n; ++k) m_rev_start[k + 1] += m_rev_start[k];
    m_rev_q.resize(m_rev_start[n]);
    std::vector<std::uint32_t> fill(m_rev_start.begin(), m_rev_start.end() - 1);
    for (std::uint32_t q = 0; q < partner.size(); ++q)
        if (crosses[q]) m_rev_q[fill[partner[q]]++] = q;  // ascending q
    m_rev_stamp = m_list.stamp();
}

template <class Model, class Box>
Vec3 ForceField<Model, Box>::dissipative_force(const Model& model, const Particles& p, const Box& box,
                                               const PairContact& c, const HertzNormal::Result& hz,
                                               [[maybe_unused]] const LawConstants& k,
                                               double& fn, double& e_t, [[maybe_unused]] double dt_history,
                                               [[maybe_unused]] PairTorque& torque) {
    const std::size_t i = c.i, j = c.j;
    const Vec3 vrel = p.v[i] - p.v[j] + box.streaming_difference(c.dr);
    const double vn = vrel.dot(c.n);
    [[maybe_unused]] double root_mkn = 0;
    if constexpr (Model::damped) {
        root_mkn = ViscousDamping::root_mass_stiffness(m_meff[c.q], hz.stiffness);
        // Contacts never pull; written so that a NaN propagates (std::max would hide it).
        const double total = fn + model.damping.normal_from_root(root_mkn, vn);
        fn = total < 0.0 ? 0.0 : total;
    }
    Vec3 F = fn * c.n;
    if constexpr (Model::needs_history) {
        const MindlinTangential& law = model.tangential;
        const double li = c.Ri - 0.5 * c.delta, lj = c.Rj - 0.5 * c.delta;
        const Vec3 vt = vrel - vn * c.n - (li * p.omega[i] + lj * p.omega[j]).cross(c.n);
        Vec3& xi = m_xi[c.q];
        // The contact frame also turns with the mean spin about the normal (twist).
        law.advance_history(xi, c.n, 0.5 * (p.omega[i] + p.omega[j]).dot(c.n) * dt_history, vt, dt_history);
        const double kt = k.kt_ratio * hz.stiffness;
        Vec3 fd = Vec3::Zero();
        if constexpr (Model::damped) {
            fd = -model.damping.tangential_coefficient_from_root(root_mkn, k.root_ratio) * vt;
        }
        const Vec3 ft = law.force(xi, kt, fn, fd);
        e_t += 0.5 * kt * xi.squaredNorm();
        F += ft;
        const Vec3 nxft = c.n.cross(ft);
        torque.i = li * nxft;
        torque.j = lj * nxft;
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
