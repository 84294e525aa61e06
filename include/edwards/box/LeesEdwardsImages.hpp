// Integer image counts that unwrap Lees-Edwards positions with the box vectors of each frame (H5MD image).
#pragma once
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <fmt/format.h>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"

namespace edwards {

/// Images n (by particle id) such that u = x + n_x a + n_y b + n_z c, with x the wrapped position
/// (LeesEdwardsBox::wrap from a zero image) and a = (Lx, 0, 0), b = (offset, Ly, 0), c = (0, 0, Lz)
/// the box vectors of the same instant, is a continuous trajectory from start() on: the particle's
/// path through the sheared lattice of images, the H5MD 1.1 convention for `image`.
///
/// Why Particles::image is not enough: the offset is kept modulo Lx, and each of its wraps moves the
/// images above (n_y > 0) by -Lx; and a particle the neighbour list wrapped across a y face at an
/// earlier time t_b lost the offset of t_b, not the current one. With K(t) the wraps of the offset
/// since start(), k = Particles::image - its value at start() and c = sum over the y crossings of
/// dn_y K(t_b), the image of a frame taken with wrap image j is (j_x + k_x + k_y K(t) - c, j_y + k_y,
/// j_z + k_z). after_step() keeps K and c; it needs the box at constant size (it runs in the
/// constant-volume measurement: a rescaled box would change the offset without a wrap).
class LeesEdwardsImages {
public:
    /// Track from now on: each particle's unwrapped position starts at its current one.
    void start(const Particles& p, const LeesEdwardsBox& box, std::size_t builds) {
        m_start.assign(p.size(), Eigen::Vector3i::Zero());
        m_last_y.assign(p.size(), 0);
        m_c.assign(p.size(), 0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            m_start[p.id[i]] = p.image[i];
            m_last_y[p.id[i]] = p.image[i].y();
        }
        m_wraps = 0;
        m_offset = box.offset();
        m_builds = builds;
    }

    /// After every step (`builds`: the neighbour list's build count, whose builds wrap the particles).
    void after_step(const Particles& p, const LeesEdwardsBox& box, std::size_t builds) {
        const double Lx = box.lengths().x();
        if (box.offset() < m_offset - 0.5 * Lx) ++m_wraps;  // wrapped forward past Lx
        if (box.offset() > m_offset + 0.5 * Lx) --m_wraps;  // backward (a negative rate)
        m_offset = box.offset();
        if (builds == m_builds) return;
        m_builds = builds;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const auto id = static_cast<std::size_t>(p.id[i]);
            const int dy = p.image[i].y() - m_last_y[id];
            if (dy != 0) {
                m_c[id] += static_cast<long>(dy) * m_wraps;
                m_last_y[id] = p.image[i].y();
            }
        }
    }

    /// The image of each particle (by id) for its position wrapped now.
    std::vector<Eigen::Vector3i> images(const Particles& p, const LeesEdwardsBox& box) const {
        std::vector<Eigen::Vector3i> out(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
            const auto id = static_cast<std::size_t>(p.id[i]);
            Vec3 x = p.x[i];
            Eigen::Vector3i j = Eigen::Vector3i::Zero();
            box.wrap(x, j);
            const Eigen::Vector3i k = p.image[i] - m_start[id];
            out[id] = j + k;
            out[id].x() += static_cast<int>(static_cast<long>(k.y()) * m_wraps - m_c[id]);
        }
        return out;
    }

    /// Checkpoint: every member, bitwise (`Archive`: ArchiveWriter / ArchiveReader, io/Archive.hpp).
    template <class Archive>
    void save(Archive& a) const {
        a.put(m_start);
        a.put(m_last_y);
        a.put(std::vector<std::int64_t>(m_c.begin(), m_c.end()));
        a.put(static_cast<std::int64_t>(m_wraps));
        a.put(m_offset);
        a.put(static_cast<std::int64_t>(m_builds));
    }
    /// Restore what save() wrote for `n` particles (InputError naming the file when the sizes differ).
    template <class Archive>
    void load(Archive& a, std::size_t n) {
        a.get(m_start);
        a.get(m_last_y);
        const auto c = a.template get_vector<std::int64_t>();
        m_c.assign(c.begin(), c.end());
        m_wraps = static_cast<long>(a.get_int());
        a.get(m_offset);
        m_builds = static_cast<std::size_t>(a.get_int());
        const bool empty = m_start.empty() && m_last_y.empty() && m_c.empty();  // never started
        if (!empty && (m_start.size() != n || m_last_y.size() != n || m_c.size() != n))
            throw InputError(fmt::format("checkpoint '{}': trajectory-image record: {} entries for N = {}",
                                         a.path().string(), m_start.size(), n));
    }

private:
    std::vector<Eigen::Vector3i> m_start;  ///< Particles::image at start(), by id
    std::vector<int> m_last_y;             ///< its y at the last build, by id
    std::vector<long> m_c;                 ///< sum of dn_y K(t_b) over the y crossings, by id
    long m_wraps = 0;                      ///< K: wraps of the offset since start()
    double m_offset = 0;
    std::size_t m_builds = 0;
};

}  // namespace edwards
