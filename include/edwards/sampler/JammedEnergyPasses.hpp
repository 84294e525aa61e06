// The bodies of JammedEnergy's member templates (JammedEnergy.hpp): the force pass with its contact
// store, the row-by-row H product, the per-pair constants, the Laplacian and the round-off floor.
// Included at the end of JammedEnergy.hpp; not meant to be included alone.
#pragma once
#include "edwards/sampler/JammedEnergy.hpp"

namespace edwards {

namespace jammed_detail {
/// a += b with the rounding error of the addition accumulated into comp (Knuth two-sum).
inline void two_sum_add(double& a, double& comp, double b) {
    const double s = a + b;
    const double bp = s - a;
    comp += (a - (s - bp)) + (b - bp);
    a = s;
}
inline void two_sum_add(Vec3& a, Vec3& comp, const Vec3& b) {
    two_sum_add(a.x(), comp.x(), b.x());
    two_sum_add(a.y(), comp.y(), b.y());
    two_sum_add(a.z(), comp.z(), b.z());
}
}  // namespace jammed_detail

template <class Box>
template <bool Compensated>
JammedTotals JammedEnergy<Box>::force_pass(const Particles& p) {
    const std::size_t n = p.size();
    m_F.assign(n, Vec3::Zero());
    if constexpr (Compensated) m_comp.assign(n, Vec3::Zero());
    build_pair_constants(p);
    // The pass writes through local pointers: stores through the members' vectors (a push_back's end
    // pointer, m_F's doubles) would make the compiler reload every member pointer and the law's
    // modulus per contact. The store has room for every listed pair (grown only, so not zeroed per pass).
    if (m_contacts.size() < m_list.pair_count()) m_contacts.resize(m_list.pair_count());
    m_row_end.resize(n);  // after the store: a failed allocation leaves the last pass's rows whole
    JammedContact* const store = m_contacts.data();
    JammedContact* out = store;
    Vec3* const F_of = m_F.data();
    Vec3* const comp_of = m_comp.data();
    std::uint32_t* const row_end = m_row_end.data();
    const HertzNormal law = m_law;
    const double* reff = m_reff.data();
    double energy = 0, fn_sum = 0, worst = 0;
    // The overlap ratio delta / min(R_i, R_j) is divided out only for a contact that may exceed the
    // largest so far (as in ForceField::row_pass: the maximum of the rounded ratios is unchanged).
    double worst_guard = 0;

    const PairKernel kernel(m_list, p);
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 fi = Vec3::Zero(), ci = Vec3::Zero();
        for_each_contact_of(kernel, p, i, [&](const PairContact& c) {
            const auto hz = law.evaluate(c.delta, reff[c.q]);
            energy += hz.energy;
            fn_sum += hz.force;
            if (const double min_r = std::min(c.Ri, c.Rj); c.delta >= worst_guard * min_r) {
                worst = std::max(worst, c.delta / min_r);
                worst_guard = worst * (1.0 - 1e-15);
            }
            const Vec3 F = hz.force * c.n;
            if constexpr (Compensated) {
                jammed_detail::two_sum_add(fi, ci, F);
                jammed_detail::two_sum_add(F_of[c.j], comp_of[c.j], Vec3(-F));
            } else {
                fi += F;
                F_of[c.j] -= F;
            }
            const double f_over_r = hz.force / c.r;
            *out++ = {static_cast<std::uint32_t>(i), c.j, c.n, hz.stiffness, f_over_r, hz.stiffness + f_over_r};
        });
        if constexpr (Compensated) {
            jammed_detail::two_sum_add(F_of[i], comp_of[i], fi);
            comp_of[i] += ci;
        } else {
            F_of[i] += fi;
        }
        row_end[i] = static_cast<std::uint32_t>(out - store);
    }
    if constexpr (Compensated)
        for (std::size_t a = 0; a < n; ++a) m_F[a] += m_comp[a];
    m_ncontacts = static_cast<std::size_t>(out - store);
    JammedTotals t;
    t.energy = energy;
    t.contacts = m_ncontacts;
    t.normal_force_sum = fn_sum;
    t.max_overlap_ratio = worst;
    return t;
}

template <class Box>
template <class Done>
auto JammedEnergy<Box>::hessian_rows(const std::vector<Vec3>& v, std::vector<Vec3>& out, Done&& done) const
    -> ForceNorms {
    const std::size_t n = m_row_end.size();  // the particles of the last force pass
    out.assign(v.size(), Vec3::Zero());
    ForceNorms s;
    const JammedContact* const store = m_contacts.data();
    const std::uint32_t* const row_end = m_row_end.data();
    const JammedContact* k = store;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 vi = v[i];
        s.add(vi);
        Vec3 oi = out[i];
        for (const JammedContact* const end = store + row_end[i]; k != end; ++k) {
            const Vec3 d = vi - v[k->j];
            const double dn = k->n.dot(d);
            const Vec3 g = (k->kn_plus_f_over_r * dn) * k->n - k->f_over_r * d;
            oi += g;
            if (k->j == i)
                oi -= g;  // a particle touching its own image
            else
                out[k->j] -= g;
        }
        out[i] = oi;
        done(i, vi, oi);
    }
    return s;
}

template <class Box>
void JammedEnergy<Box>::build_pair_constants(const Particles& p) {
    if (m_const_stamp == m_list.stamp()) return;
    const std::uint32_t* start = m_list.start().data();
    const std::uint32_t* partner = m_list.partner().data();
    m_reff.resize(m_list.pair_count());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t q = start[i]; q < start[i + 1]; ++q) {
            const std::uint32_t j = partner[q];
            m_reff[q] = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);  // as PairContact::R_eff
        }
    m_const_stamp = m_list.stamp();
}

template <class Box>
JammedLaplacian JammedEnergy<Box>::laplacian(const Particles& p) const {
    const std::size_t n = p.size();
    std::vector<Mat3> diag(n, Mat3::Zero());
    std::vector<Mat3> off;  // off-diagonal blocks of the partners of i, grouped by j
    std::vector<std::int64_t> slot(n, -1);
    std::vector<std::uint32_t> touched;
    double trH = 0, off2 = 0, third = 0;
    const PairKernel kernel(m_list, p);
    for (std::size_t i = 0; i < n; ++i) {
        off.clear();
        touched.clear();
        for_each_contact_of(kernel, p, i, [&](const PairContact& c) {
            const std::uint32_t j = c.j;
            if (j == i) return;  // a particle touching its own image: its blocks cancel
            const auto hz = m_law.evaluate(c.delta, c.R_eff);
            const Mat3 b = HertzNormal::stiffness_block(hz, c.n, c.r);
            trH += 2.0 * b.trace();
            diag[i] += b;
            diag[j] += b;
            if (slot[j] < 0) {
                slot[j] = static_cast<std::int64_t>(off.size());
                off.push_back(Mat3::Zero());
                touched.push_back(j);
            }
            off[static_cast<std::size_t>(slot[j])] += b;
            // lap_dr f = -(V''' + 2 V''/r - 2 V'/r^2) n with V' = -F_n, V'' = k_n, V''' = -k_n/(2 delta).
            const double s =
                -(-hz.stiffness / (2.0 * c.delta) + 2.0 * hz.stiffness / c.r + 2.0 * hz.force / c.r2);
            third += 2.0 * s * c.n.dot(m_F[i] - m_F[j]);
        });
        for (std::size_t k = 0; k < touched.size(); ++k) {
            off2 += 2.0 * off[k].squaredNorm();
            slot[touched[k]] = -1;
        }
    }
    double diag2 = 0;
    for (const Mat3& d : diag) diag2 += d.squaredNorm();
    return {trH, 2.0 * m_c * (diag2 + off2 + third)};
}

template <class Box>
double JammedEnergy<Box>::round_off_floor(const Particles& p, Random& rng, int samples) {
    const std::vector<Vec3> F0 = m_F;
    const std::vector<JammedContact> c0 = m_contacts;
    const std::size_t n0 = m_ncontacts;
    const std::vector<std::uint32_t> rows0 = m_row_end;
    Particles q = p;
    double acc = 0;
    for (int s = 0; s < samples; ++s) {
        for (std::size_t a = 0; a < p.size(); ++a)
            for (int d = 0; d < 3; ++d) {
                const double x = p.x[a][d];
                const double to = (rng.bits() & 1u) ? std::numeric_limits<double>::infinity()
                                                    : -std::numeric_limits<double>::infinity();
                q.x[a][d] = std::nextafter(x, to);
            }
        forces(q);
        double sum2 = 0;
        for (std::size_t a = 0; a < p.size(); ++a) sum2 += (m_F[a] - F0[a]).squaredNorm();
        acc += m_c * sum2;
    }
    m_F = F0;
    m_contacts = c0;
    m_ncontacts = n0;
    m_row_end = rows0;
    return acc / samples;
}

}  // namespace edwards
