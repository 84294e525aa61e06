// E_jammed = c sum_a |F_a|^2 over the frictionless Hertz forces, its exact gradient -2c H F, and H products.
#pragma once
#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "edwards/contact/HertzNormal.hpp"
#include "edwards/contact/OverlapError.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/Random.hpp"
#include "edwards/neighbor/ForEachContact.hpp"
#include "edwards/neighbor/NeighborList.hpp"

namespace edwards {

/// The constant c of E_jammed = c sum_a |F_a|^2: c = 1 / k_ref [1/(G d_L)], with
/// k_ref = k_n(delta_ref) = (3/2) K delta_ref^{1/2} the Hertz normal stiffness of a
/// large-large contact (R* = d_L/4) carrying the force f = P d_L^2 of the scene's
/// pressure P [G]. Then E_jammed is an energy [G d_L^3]: the energy a reference
/// contact spring would store if it carried the residual forces.
///
/// Why c does not matter at T_aux -> 0: c enters the sampled weight
/// exp(-E/T* - c sum|F|^2 / T_aux) only through T_aux / c, so changing c is the
/// same as rescaling T_aux. In the limit T_aux -> 0 the weight concentrates on the
/// force-balanced states nu (F = 0) and, by Laplace's method, each of them gets
/// exp(-E_nu / T*) (pi T_aux / c)^{m/2} / prod' |lambda_nu| (m non-zero modes of H,
/// prod' over them): the c-dependent factor is common to all states and cancels in
/// every average. What c does set is how far from balance the states at a finite
/// T_aux are: near a balanced state E_jammed ~ c dx^T H^2 dx, so the equipartition
/// value <E_jammed> ~ (m/2) T_aux does not depend on c, the width of dx does.
inline double jammed_energy_constant(double pressure, double E_star) {
    const double f = pressure;  // P d_L^2 with d_L = 1
    const double R_eff = 0.25;  // two large spheres, R = 1/2
    const double K = 4.0 / 3.0 * E_star * std::sqrt(R_eff);
    const double delta = std::pow(f / K, 2.0 / 3.0);
    return 1.0 / (1.5 * K * std::sqrt(delta));
}

/// Totals of one E_jammed evaluation (reduced units).
struct JammedTotals {
    double energy = 0;             ///< Hertz elastic energy E [G d^3]
    double jammed_energy = 0;      ///< E_jammed = c sum_a |F_a|^2 [G d^3]
    double potential = 0;          ///< U = w E + E_jammed, w the weight of compute() [G d^3]
    std::size_t contacts = 0;      ///< pairs with delta > 0
    double normal_force_sum = 0;   ///< sum over contacts of F_n [G d^2]
    double max_force = 0;          ///< max_a |F_a| [G d^2]
    double max_overlap_ratio = 0;  ///< max delta / min(R_i, R_j)

    /// Mean contact force [G d^2] (0 without contacts).
    double mean_contact_force() const { return contacts ? normal_force_sum / double(contacts) : 0.0; }
};

/// Laplacians (sum over all 3N coordinates of the second derivatives), for the
/// configurational temperature <|grad U|^2> / <lap U>.
struct JammedLaplacian {
    double energy = 0;         ///< lap E = tr H [G d]
    double jammed_energy = 0;  ///< lap E_jammed = 2c [tr H^2 + sum_a F_a . lap F_a] [G d]
};

/// One contact of the last force pass, as the H pass needs it: the pair block is
/// k_ij = k_n n n^T - (F_n / r) (I - n n^T) (HertzNormal::stiffness_block).
struct JammedContact {
    std::uint32_t i, j;
    Vec3 n;           ///< (x_i - x_j - shift) / r
    double kn;        ///< k_n = dF_n/d delta [G d]
    double f_over_r;  ///< F_n / r [G d]
    double kn_plus_f_over_r;  ///< kn + f_over_r, the factor of n (n . v) in the H product [G d]
};

/// E_jammed and its gradient for frictionless Hertz spheres in a box (PeriodicBox
/// or LeesEdwardsBox), with F_a = -dE/dx_a the net Hertz force on a and H the
/// Hessian of E (H_ii = sum_j k_ij, H_ij = -k_ij per contact):
///   E_jammed = c sum_a |F_a|^2,
///   dE_jammed/dx_b = -2c (H F)_b,  (H F)_b = sum_{contacts (b,j)} k_bj (F_b - F_j)
/// (exact, since dF_a/dx_b = -H_ab and H is symmetric). compute() does one force
/// pass over the neighbour list, which stores every contact's n, k_n, F_n/r, then
/// one pass over those contacts for H F; U = w E + E_jammed has the force
/// -grad U = w F + 2c H F. The same contact store gives H-vector products
/// (hessian_product) and the dense H (dense_hessian).
///
/// Precision near balanced states. F_a is a small difference of contact forces of
/// size f. Each contact force carries the rounding of its separation: dr is formed as
/// (x_i - x_j) - shift, the difference of the two positions first (exact by Sterbenz's
/// lemma for nearby coordinates, else within eps L), so each contact force is as exact
/// as the positions themselves allow, k_n eps L (L the box length). That is the
/// round-off floor of F_a, which no arithmetic can beat (see round_off_floor()). The
/// plain per-particle sum adds at most about eps z f (z contacts): smaller than the
/// floor by 1.5 (L/delta)/z, about 100 at 10 MPa and N = 200 and more for larger N or
/// lower pressure. Compensated (Knuth two-sum) per-particle sums, which reduce the sum
/// error to eps |F_a|, are therefore optional (set_compensated(true)): the tests find
/// E_jammed at a FIRE-balanced state identical with and without them, and they cost
/// 1.8 times the force pass.
///
/// The list never reorders particles (callers keep per-particle state).
template <class Box>
class JammedEnergy {
public:
    /// `law`: the Hertz law; `c` [1/(G d)] > 0 (see jammed_energy_constant); `skin` [d_L].
    JammedEnergy(HertzNormal law, double c, double skin) : m_law(law), m_c(c), m_list(skin) {
        if (!(c > 0) || !std::isfinite(c))
            throw InputError(fmt::format("JammedEnergy: c must be in (0, inf), got {}", c));
        m_list.set_sort_threshold(std::numeric_limits<std::size_t>::max());
    }

    double c() const { return m_c; }
    const HertzNormal& law() const { return m_law; }
    NeighborList& list() { return m_list; }
    const NeighborList& list() const { return m_list; }
    /// Overlaps beyond this fraction of the smaller radius stop the run (PhysicsError).
    void set_overlap_limit(double fraction) { m_overlap_limit = fraction; }
    /// Compensated (two-sum) instead of plain per-particle force sums (default: plain; see above).
    void set_compensated(bool on) { m_compensated = on; }
    bool compensated() const { return m_compensated; }

    /// Bring the neighbour list up to date (wraps positions on a rebuild). Returns true on rebuild.
    bool update(Particles& p, const Box& box) { return m_list.update(p, box); }

    /// Force pass and H F pass at the current positions (list up to date). Writes
    /// p.f = -grad U = w F + 2c H F for U = w E + E_jammed (w = T_aux / T*, >= 0).
    /// The force pass leaves sum_a |F_a|^2 and max |F_a| to the H F pass, which reads every F_a in
    /// particle order anyway, and p.f is written there as soon as a particle's (H F)_a is complete
    /// (the same expressions and order as separate passes, so the same bits, with two passes over
    /// the particles saved).
    JammedTotals compute(Particles& p, double w) {
        return compute(p, w, [](std::size_t) {});
    }
    /// compute() that calls done(a) once for every particle a as soon as p.f[a] is written (an
    /// integrator's last half kick, LangevinBAOAB::step_kicking).
    template <class Done>
    JammedTotals compute(Particles& p, double w, const Done& done) {
        JammedTotals t = m_compensated ? force_pass<true>(p) : force_pass<false>(p);
        check_pairs(t, p);  // a bad pair stops the run before p.f is written or any particle kicked
        const double two_c = 2.0 * m_c;
        Vec3* f = p.f.data();
        const ForceNorms s = hessian_rows(m_F, m_HF, [&](std::size_t a, const Vec3& Fa, const Vec3& HFa) {
            f[a] = w * Fa + two_c * HFa;
            done(a);
        });
        finish(t, s, p);
        t.potential = w * t.energy + t.jammed_energy;
        return t;
    }

    /// Force pass only: F_a (hertz_forces()), E, E_jammed and the contact store; p is not written.
    JammedTotals forces(const Particles& p) {
        JammedTotals t = m_compensated ? force_pass<true>(p) : force_pass<false>(p);
        ForceNorms s;
        for (const Vec3& Fa : m_F) s.add(Fa);
        finish(t, s, p);
        return t;
    }

    /// out = H v using the contacts of the last force pass (v, out: one Vec3 per particle).
    /// The contacts come in rows of the same i (list order): out[i] is kept in a register over its
    /// row (out[i] += g, then out[j] -= g per contact, in that order, as a loop over the contacts
    /// through memory would do: the same bits, without a store and reload of out[i] per contact).
    void hessian_product(const std::vector<Vec3>& v, std::vector<Vec3>& out) const {
        hessian_rows(v, out, [](std::size_t, const Vec3&, const Vec3&) {});
    }

    /// Net Hertz forces F_a of the last force pass [G d^2].
    const std::vector<Vec3>& hertz_forces() const { return m_F; }
    /// (H F)_a of the last compute() [G^2 d^3].
    const std::vector<Vec3>& hf() const { return m_HF; }
    /// Contacts of the last force pass.
    std::span<const JammedContact> contacts() const { return {m_contacts.data(), m_ncontacts}; }

    /// The dense Hessian H of E (3N x 3N, coordinates x0,y0,z0,x1,...) from the last force pass.
    /// With `skip` (one flag per particle), contacts that touch a flagged particle are left out: the
    /// Hessian of the rest of the network (rattlers removed keeps the translations exact zero modes).
    Eigen::MatrixXd dense_hessian(std::size_t n, const std::vector<std::uint8_t>* skip = nullptr) const {
        Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3 * n, 3 * n);
        for (const JammedContact& k : contacts()) {
            if (k.i == k.j) continue;  // a particle touching its own image: blocks cancel
            if (skip && ((*skip)[k.i] || (*skip)[k.j])) continue;
            const Mat3 nn = k.n * k.n.transpose();
            const Mat3 b = k.kn * nn - k.f_over_r * (Mat3::Identity() - nn);
            H.block<3, 3>(3 * k.i, 3 * k.i) += b;
            H.block<3, 3>(3 * k.j, 3 * k.j) += b;
            H.block<3, 3>(3 * k.i, 3 * k.j) -= b;
            H.block<3, 3>(3 * k.j, 3 * k.i) -= b;
        }
        return H;
    }

    /// Exact Laplacians of E and E_jammed at the positions of the last force pass.
    /// With f(dr) = F_n n the pair force on i, lap_dr f = -(V''' + 2V''/r - 2V'/r^2) n,
    /// V' = -F_n, V'' = k_n, V''' = -k_n / (2 delta) (Hertz), and
    /// lap E_jammed = 2c [sum_ab |H_ab|_F^2 + sum_pairs 2 (F_i - F_j) . lap_dr f_ij].
    [[gnu::flatten]] JammedLaplacian laplacian(const Particles& p) const;

    /// Round-off floor of E_jammed at the current positions: c <sum_a |dF_a|^2> over
    /// `samples` copies of the configuration with every coordinate moved by one ulp in
    /// a random direction (the positions' own resolution). A balanced state cannot be
    /// resolved below it. The list must be up to date; state of *this is restored.
    double round_off_floor(const Particles& p, Random& rng, int samples = 4);

private:
    /// sum_a |F_a|^2 and max_a |F_a|^2, accumulated in particle order.
    struct ForceNorms {
        double sum2 = 0, max2 = 0;
        void add(const Vec3& F) {
            const double f2 = F.squaredNorm();
            sum2 += f2;
            max2 = std::max(max2, f2);
        }
    };

    /// out = H v over the contacts of the last force pass, row by row (the list is a half list with
    /// j >= i, so out[a] is complete once row a is done: done(a, v[a], out[a]) is called then).
    /// Also returns the norms of v (E_jammed's sums when v = F).
    template <class Done>
    ForceNorms hessian_rows(const std::vector<Vec3>& v, std::vector<Vec3>& out, Done&& done) const;

    /// Flattened like ForceField::compute_impl, so that the pair kernel's visitor is inlined. Leaves
    /// E_jammed and max_force to finish().
    template <bool Compensated>
    [[gnu::flatten]] JammedTotals force_pass(const Particles& p);
    /// Stops the run on an overlap beyond the limit or a non-finite E (from the force pass alone).
    void check_pairs(const JammedTotals& t, const Particles& p) const {
        if (!(t.max_overlap_ratio <= m_overlap_limit) || !std::isfinite(t.energy))
            throw_bad_pair("JammedEnergy", m_list, p, m_overlap_limit, nullptr);
    }
    /// E_jammed and max |F_a| from the norms of F; stops the run on a bad pair or a non-finite sum.
    /// In compute() the pairs were checked before p.f was written, so only a sum of |F_a|^2 that
    /// overflows with every pair finite (|F| beyond 1e154 G d^2) throws after p.f and the kicks.
    void finish(JammedTotals& t, const ForceNorms& s, const Particles& p) const {
        t.jammed_energy = m_c * s.sum2;
        t.potential = t.jammed_energy;
        t.max_force = std::sqrt(s.max2);
        check_pairs(t, p);
        if (!std::isfinite(s.sum2)) throw_bad_pair("JammedEnergy", m_list, p, m_overlap_limit, nullptr);
    }
    /// R* of every listed pair, for this list build (as ForceField: the expression of
    /// PairContact::R_eff, once per build instead of per contact, so the same bits).
    void build_pair_constants(const Particles& p);

    HertzNormal m_law;
    double m_c;
    NeighborList m_list;
    double m_overlap_limit = 0.5;
    bool m_compensated = false;
    std::vector<Vec3> m_F, m_comp, m_HF;
    std::vector<JammedContact> m_contacts;  // the store: its first m_ncontacts entries are the contacts
    std::size_t m_ncontacts = 0;
    std::vector<std::uint32_t> m_row_end;  // contacts of particle i: [m_row_end[i-1], m_row_end[i]) (0 for i = 0)
    std::vector<double> m_reff;
    std::uint64_t m_const_stamp = 0;  // the list stamp m_reff belongs to (0: none)
};

}  // namespace edwards

#include "edwards/sampler/JammedEnergyPasses.hpp"  // the member templates' bodies
