// The one loop over the neighbour list: every listed pair (with its periodic image) and its contact geometry.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "edwards/core/Particles.hpp"
#include "edwards/core/Vec3.hpp"
#include "edwards/neighbor/NeighborList.hpp"

namespace edwards {

/// One listed pair (i, j) at the periodic image of j the list stored for it: a pair that
/// touches through several images is listed once per image, and a particle can be listed
/// with an image of itself (j == i) in a small box.
struct ListedPair {
    std::size_t i;    ///< the particle whose half list holds the pair
    std::uint32_t j;  ///< its partner
    std::uint32_t q;  ///< the pair's index in the list (per-pair state such as contact histories)
    Vec3 dr;          ///< x_i - x_j - shift: from that image of j to i [d_L]
};

/// A listed pair in contact (r < R_i + R_j), with the quantities every pair law starts from.
struct PairContact {
    std::size_t i;
    std::uint32_t j;
    std::uint32_t q;
    Vec3 dr;        ///< x_i - x_j - shift [d_L]
    double r2;      ///< |dr|^2 [d_L^2]
    double r;       ///< |dr| [d_L]
    double Ri, Rj;  ///< radii [d_L]
    double delta;   ///< overlap R_i + R_j - r > 0 [d_L]
    Vec3 n;         ///< dr / r, the normal pointing from j to i
    double R_eff;   ///< R* = R_i R_j / (R_i + R_j) [d_L]

    /// delta / min(R_i, R_j), the overlap as a fraction of the smaller radius.
    double overlap_ratio() const { return delta / std::min(Ri, Rj); }
};

/// The list's arrays, read once for a pass over all particles (a loop over i that calls the
/// free functions below would reload them for every particle).
class PairKernel {
public:
    PairKernel(const NeighborList& list, const Particles& p)
        : m_start(list.start().data()),
          m_partner(list.partner().data()),
          m_img(list.image_index().data()),
          m_images(list.images()),
          m_p(p) {}

    /// Calls visit(ListedPair) for every pair in i's half list, in list order. The separation is
    /// formed as (x_i - x_j) - shift: the difference of the two positions first (exact by Sterbenz's
    /// lemma for nearby coordinates), then the image shift.
    template <class Visit>
    void for_each_pair_of(std::size_t i, Visit&& visit) const {
        const Vec3 xi = m_p.x[i];
        for (std::uint32_t q = m_start[i]; q < m_start[i + 1]; ++q) {
            const std::uint32_t j = m_partner[q];
            visit(ListedPair{i, j, q, Vec3((xi - m_p.x[j]) - m_images.shift(m_img[q]))});
        }
    }

private:
    const std::uint32_t* m_start;
    const std::uint32_t* m_partner;
    const std::uint16_t* m_img;
    const ImageTable& m_images;
    const Particles& m_p;
};

/// PairKernel::for_each_pair_of for one particle.
template <class Visit>
inline void for_each_pair_of(const NeighborList& list, const Particles& p, std::size_t i, Visit&& visit) {
    PairKernel(list, p).for_each_pair_of(i, visit);
}

/// for_each_pair_of over every particle.
template <class Visit>
inline void for_each_pair(const NeighborList& list, const Particles& p, Visit&& visit) {
    const PairKernel kernel(list, p);
    for (std::size_t i = 0; i < p.size(); ++i) kernel.for_each_pair_of(i, visit);
}

/// No-op for the pairs of a half list that are not in contact.
struct IgnoreSeparated {
    void operator()(const ListedPair&) const {}
};

/// Calls contact(PairContact) for every pair of i's half list with r < R_i + R_j, and
/// separated(ListedPair) for the others, in list order. Callers keep their per-particle
/// accumulators in their own loop over i (so they stay in registers).
template <class OnContact, class OnSeparated = IgnoreSeparated>
inline void for_each_contact_of(const PairKernel& kernel, const Particles& p, std::size_t i,
                                OnContact&& contact, OnSeparated&& separated = {}) {
    const double Ri = p.radius[i];
    kernel.for_each_pair_of(i, [&](const ListedPair& pr) {
        const double Rj = p.radius[pr.j];
        const double sigma = Ri + Rj;
        const double r2 = pr.dr.squaredNorm();
        if (r2 >= sigma * sigma) {
            separated(pr);
            return;
        }
        const double r = std::sqrt(r2);
        contact(
            PairContact{pr.i, pr.j, pr.q, pr.dr, r2, r, Ri, Rj, sigma - r, Vec3(pr.dr / r), Ri * Rj / sigma});
    });
}

/// for_each_contact_of with a kernel for this call.
template <class OnContact, class OnSeparated = IgnoreSeparated>
inline void for_each_contact_of(const NeighborList& list, const Particles& p, std::size_t i,
                                OnContact&& contact, OnSeparated&& separated = {}) {
    for_each_contact_of(PairKernel(list, p), p, i, contact, separated);
}

/// for_each_contact_of over every particle.
template <class OnContact>
inline void for_each_contact(const NeighborList& list, const Particles& p, OnContact&& contact) {
    const PairKernel kernel(list, p);
    for (std::size_t i = 0; i < p.size(); ++i) for_each_contact_of(kernel, p, i, contact);
}

}  // namespace edwards
