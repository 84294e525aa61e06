// Cell list plus Verlet half list with skin, periodic images stored per pair; O(N) build.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/box/PeriodicBox.hpp"
#include "edwards/core/Error.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/core/SystemThreads.hpp"
#include "edwards/neighbor/ImageTable.hpp"

namespace edwards {

/// Verlet half list in CSR form: the partners of i are j[start[i] .. start[i+1]), all with
/// j >= i (j == i: a particle and one of its own images), each with the index of the periodic
/// image of j it interacts with. A pair is listed when r < R_i + R_j + skin at build time.
///
/// Rebuild criterion. Between builds positions are not wrapped, so images are
/// fixed. Write x_i(t) = s x_i(b) + s d_gamma y_i(b) e_x + a_i, with s the isotropic
/// box scale and d_gamma the strain since the build: a_i is the non-affine
/// displacement. A pair separation then changes by a_i - a_j plus an affine part
/// bounded by (|1 - s| + |d_gamma|) (2 R_max + skin) (also across the sheared
/// y faces, where the image offset grows by d_gamma Ly exactly as the affine
/// field does). The list is rebuilt before 2 max|a_i| plus that bound reaches
/// the skin, so no contact is ever missed.
class NeighborList {
public:
    explicit NeighborList(double skin, std::size_t sort_threshold = 20000)
        : m_skin(skin), m_sort_threshold(sort_threshold) {
        if (!(skin > 0) || !std::isfinite(skin))
            throw InputError(fmt::format("NeighborList: skin must be in (0, inf), got {}", skin));
    }

    double skin() const { return m_skin; }
    std::size_t pair_count() const { return m_j.size(); }
    std::size_t builds() const { return m_builds; }
    /// Changes at every build() and load(), and is never the same for two lists: per-pair data kept
    /// beside the list (pair constants, a reverse list) is recomputed when it changes.
    std::uint64_t stamp() const { return m_stamp; }
    const std::vector<std::uint32_t>& start() const { return m_start; }
    const std::vector<std::uint32_t>& partner() const { return m_j; }
    const std::vector<std::uint16_t>& image_index() const { return m_img; }
    const ImageTable& images() const { return m_images; }
    /// Particles are reordered by cell at a build when N >= this (cache locality).
    void set_sort_threshold(std::size_t n) { m_sort_threshold = n; }
    /// True if the last build() reordered the particles.
    bool reordered() const { return m_reordered; }

    /// Force a rebuild at the next update() (e.g. after particles were moved by hand).
    void invalidate() { m_valid = false; }

    /// Rebuild if needed; refresh the image shifts for the current box. Returns true on rebuild.
    template <class Box>
    bool update(Particles& p, const Box& box) {
        if (!m_valid || needs_rebuild(p, box)) {
            build(p, box);
            return true;
        }
        refresh(box);
        return false;
    }

    /// Recompute the image shifts for the current box (after a step that changed
    /// the shear offset or the box size without a rebuild).
    template <class Box>
    void refresh(const Box& box) { refresh_shifts(box); }

    template <class Box>
    bool needs_rebuild(const Particles& p, const Box& box) const {
        if (!m_valid || p.size() != m_x_build.size()) return true;
        const double s = box.lengths().x() / m_L_build.x();
        const double dg = strain_of(box) - m_strain_build;
        const double reach = 2.0 * m_rmax + m_skin;
        const double affine = (std::abs(1.0 - s) + std::abs(dg)) * reach;
        if (affine >= m_skin) return true;
        const double limit = 0.5 * (m_skin - affine);
        const double limit2 = limit * limit;
        // Any particle past the limit: a test of each chunk on the system threads (an any-of, the
        // same for any thread count).
        // The largest squared displacement of the chunk, branch-free in plain doubles (an early exit and
        // Eigen temporaries made this loop a chain of stack round trips: 21 ns per particle at N = 1000).
        // Per particle the arithmetic is the old a = x - s xb, a.x -= (s dg) xb.y, |a|^2, in its order.
        const double sdg = s * dg;
        auto moved = [&p, this, s, sdg, limit2](std::size_t b, std::size_t e) {
            double worst = 0;
            for (std::size_t i = b; i < e; ++i) {
                const Vec3& xb = m_x_build[i];
                const Vec3& x = p.x[i];
                const double ax = (x.x() - s * xb.x()) - sdg * xb.y();
                const double ay = x.y() - s * xb.y();
                const double az = x.z() - s * xb.z();
                const double a2 = (ax * ax + ay * ay) + az * az;
                worst = a2 > worst ? a2 : worst;  // a NaN never moves (as a2 >= limit2 was false for it)
            }
            return worst >= limit2;
        };
        const std::size_t n = p.size();
        return any_chunk(n, [&](std::size_t c) { return moved(chunk_begin(c), chunk_end(c, n)); });
    }

    /// Wrap positions into the box, optionally sort particles by cell, and rebuild.
    template <class Box>
    void build(Particles& p, const Box& box);

    /// Checkpoint: the pairs exactly as built (their order fixes the order of the force sums, so a
    /// resumed run is bitwise identical only with the very same list) and the build reference.
    /// `Archive`: ArchiveWriter / ArchiveReader (io/Archive.hpp).
    template <class Archive>
    void save(Archive& a) const {
        a.put(m_valid);
        a.put(static_cast<std::int64_t>(m_builds));
        a.put(m_rmax);
        a.put(m_start);
        a.put(m_j);
        a.put(m_img);
        a.put(m_x_build);
        a.put(m_L_build);
        a.put(m_strain_build);
        a.put(m_offset_build);
    }
    /// Restore what save() wrote for a system of `n` particles; every index is range-checked
    /// (InputError naming the file) before the list is used. The image shifts are recomputed at
    /// the next update()/refresh().
    template <class Archive>
    void load(Archive& a, std::size_t n) {
        a.get(m_valid);
        m_builds = static_cast<std::size_t>(a.get_int());
        a.get(m_rmax);
        a.get(m_start);
        a.get(m_j);
        a.get(m_img);
        a.get(m_x_build);
        m_L_build = a.get_vec3();
        a.get(m_strain_build);
        a.get(m_offset_build);
        m_L_shifts = Vec3::Zero();  // forces refresh_shifts to recompute the table
        m_stamp = next_stamp();
        m_reordered = false;
        if (const std::string bad = loaded_problem(n); !bad.empty())
            throw InputError(fmt::format("checkpoint '{}': neighbour-list record: {}", a.path().string(), bad));
    }

private:
    static std::uint64_t next_stamp() {
        static std::atomic<std::uint64_t> counter{0};
        return ++counter;
    }
    /// Why the loaded list cannot belong to `n` particles, or an empty string.
    std::string loaded_problem(std::size_t n) const {
        if (!m_valid) return "";
        if (m_start.size() != n + 1 || m_x_build.size() != n)
            return fmt::format("{} row starts and {} build positions for N = {}", m_start.size(), m_x_build.size(), n);
        if (m_start.front() != 0 || m_start.back() != m_j.size() || m_img.size() != m_j.size())
            return fmt::format("rows end at {} for {} pairs and {} images", m_start.back(), m_j.size(), m_img.size());
        for (std::size_t i = 0; i < n; ++i)
            if (m_start[i] > m_start[i + 1]) return fmt::format("row {} starts after row {}", i, i + 1);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t q = m_start[i]; q < m_start[i + 1]; ++q) {
                if (m_j[q] >= n) return fmt::format("pair {} names particle {} of {}", q, m_j[q], n);
                // A half list: JammedEnergy::hessian_rows takes (H v)_i as complete after row i.
                if (m_j[q] < i)
                    return fmt::format("pair {} of row {} names particle {} (a half list has j >= i)", q, i, m_j[q]);
                if (m_img[q] >= ImageTable::count) return fmt::format("pair {} has image index {}", q, m_img[q]);
            }
        return "";
    }
    /// The cells of one build: nc[d] cells of width w[d] >= rc = 2 R_max + skin along each axis, so
    /// that a stencil of reach[d] cells either side covers the interaction range; `offset` is the
    /// shear offset of the build (0 in a periodic box).
    struct CellGrid {
        Eigen::Vector3i nc, reach;
        Vec3 w;
        double rc = 0;
        double offset = 0;
        std::size_t ncell = 0;
        Eigen::Vector3i coords(const Vec3& x) const {
            Eigen::Vector3i c;
            for (int d = 0; d < 3; ++d) c[d] = std::min(nc[d] - 1, static_cast<int>(x[d] / w[d]));
            return c;
        }
        std::size_t index(const Eigen::Vector3i& c) const {
            return (static_cast<std::size_t>(c.x()) * nc.y() + c.y()) * nc.z() + c.z();
        }
    };
    /// A cell of a row's stencil and the periodic image its particles are seen through.
    struct Target {
        std::uint32_t cell;
        std::uint16_t image;
    };
    /// The grid for a box of lengths L; InputError when the box is too large or too small for rc.
    static CellGrid make_grid(const Vec3& L, double rc, double offset);
    /// Cell of every particle and the particles of every cell, in index order within a cell.
    void bin(const Particles& p, const CellGrid& g);
    /// The cells (and images) whose particles can lie within rc of a particle in cell ci.
    void fill_stencil(const CellGrid& g, const Eigen::Vector3i& ci, std::vector<Target>& stencil) const;
    /// The half-list rows [i0, i1) appended to J and IMG; row_end[i - i0] = J.size() after row i.
    void append_rows(const Particles& p, const CellGrid& g, std::size_t i0, std::size_t i1,
                     std::vector<std::uint32_t>& J, std::vector<std::uint16_t>& IMG, std::uint32_t* row_end) const;
    /// Every row into m_start, m_j, m_img: in one pass, or by chunks on the system threads, joined in order.
    void build_rows(const Particles& p, const CellGrid& g);

    template <class Box>
    static double strain_of(const Box& box) {
        if constexpr (Box::sheared) return box.strain(); else return 0.0;
    }
    template <class Box>
    static double offset_of(const Box& box) {
        if constexpr (Box::sheared) return box.offset(); else return 0.0;
    }
    template <class Box>
    void refresh_shifts(const Box& box) {
        if constexpr (Box::sheared) {
            // Continue the offset from its value at the build (it is stored modulo Lx).
            const double Lx = box.lengths().x();
            double d = box.offset() - m_offset_build * box.lengths().x() / m_L_build.x();
            d -= Lx * std::round(d / Lx);
            m_images.update(box, m_offset_build * box.lengths().x() / m_L_build.x() + d);
        } else if (box.lengths() != m_L_shifts) {
            m_images.update(box, 0.0);
            m_L_shifts = box.lengths();
        }
    }

    double m_skin;
    std::size_t m_sort_threshold;
    bool m_valid = false;
    bool m_reordered = false;
    std::size_t m_builds = 0;
    std::uint64_t m_stamp = 0;
    double m_rmax = 0;
    std::vector<std::uint32_t> m_start, m_j;
    std::vector<std::uint16_t> m_img;
    ImageTable m_images;
    std::vector<Vec3> m_x_build;
    Vec3 m_L_build = Vec3::Ones();
    Vec3 m_L_shifts = Vec3::Zero();
    double m_strain_build = 0;
    double m_offset_build = 0;
    // cell list scratch
    std::vector<std::uint32_t> m_cell_of, m_cell_start, m_cell_items;
    // threaded build: per-chunk rows
    std::vector<std::vector<std::uint32_t>> m_chunk_j;
    std::vector<std::vector<std::uint16_t>> m_chunk_img;
};

}  // namespace edwards

#include "edwards/neighbor/NeighborListBuild.hpp"  // the build's bodies
