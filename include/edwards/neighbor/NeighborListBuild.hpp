// The bodies of NeighborList's build (NeighborList.hpp): the rebuild at the box's current shape, the
// cell grid, the binning, the stencil of periodic (and Lees-Edwards) images, and the rows, in one pass
// or by chunks on the system threads. Included at the end of NeighborList.hpp; not meant to be
// included alone.
#pragma once
#include "edwards/neighbor/NeighborList.hpp"

namespace edwards {

template <class Box>
void NeighborList::build(Particles& p, const Box& box) {
    const std::size_t n = p.size();
    const Vec3 L = box.lengths();
    m_rmax = p.max_radius();

    for_each_item(n, [&](std::size_t i) { box.wrap(p.x[i], p.image[i]); });

    const CellGrid g = make_grid(L, 2.0 * m_rmax + m_skin, offset_of(box));
    bin(p, g);
    m_reordered = false;
    if (n >= m_sort_threshold) {
        // Cell order (items are already grouped by cell, in index order within a cell).
        p.permute(m_cell_items);
        m_reordered = true;
        bin(p, g);
    }

    // The image table for the build-time box; shifts include the current offset.
    m_images.update(box, g.offset);
    m_L_shifts = L;

    build_rows(p, g);

    m_x_build = p.x;
    m_L_build = L;
    m_strain_build = strain_of(box);
    m_offset_build = g.offset;
    m_valid = true;
    ++m_builds;
    m_stamp = next_stamp();
}

inline NeighborList::CellGrid NeighborList::make_grid(const Vec3& L, double rc, double offset) {
    CellGrid g;
    g.rc = rc;
    g.offset = offset;
    for (int d = 0; d < 3; ++d) {
        const double cells = std::floor(L[d] / rc);  // compared as a double: no overflowing int cast
        if (!(cells < 1e6))
            throw InputError(fmt::format("NeighborList: box length {} along axis {} is over 1e6 interaction ranges {}",
                                         L[d], d, rc));
        g.nc[d] = std::max(1, static_cast<int>(cells));
        g.w[d] = L[d] / g.nc[d];
        const double span = std::ceil(rc / g.w[d] - 1e-12);
        g.reach[d] = span <= 2 ? static_cast<int>(span) : 3;
        if (g.reach[d] > 2)
            throw InputError(fmt::format(
                "NeighborList: box length {} along axis {} is below half the interaction range {}; "
                "the system is too small for its particles", L[d], d, rc));
    }
    g.ncell = static_cast<std::size_t>(g.nc.x()) * g.nc.y() * g.nc.z();
    return g;
}

inline void NeighborList::bin(const Particles& p, const CellGrid& g) {
    const std::size_t n = p.size();
    m_cell_of.resize(n);
    m_cell_start.assign(g.ncell + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        m_cell_of[i] = static_cast<std::uint32_t>(g.index(g.coords(p.x[i])));
        ++m_cell_start[m_cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < g.ncell; ++c) m_cell_start[c + 1] += m_cell_start[c];
    m_cell_items.resize(n);
    std::vector<std::uint32_t> fill(m_cell_start.begin(), m_cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) m_cell_items[fill[m_cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

inline void NeighborList::fill_stencil(const CellGrid& g, const Eigen::Vector3i& ci,
                                       std::vector<Target>& stencil) const {
    const Eigen::Vector3i& nc = g.nc;
    const Eigen::Vector3i& reach = g.reach;
    const Vec3& w = g.w;
    stencil.clear();
    for (int b = -reach.y(); b <= reach.y(); ++b) {
        const int ry = ci.y() + b;
        const int iy = static_cast<int>(std::floor(static_cast<double>(ry) / nc.y()));
        const int cy = ry - iy * nc.y();
        // x range of cells whose (image-shifted) particles can be within rc.
        const double sx = iy * g.offset;
        const int x_lo = static_cast<int>(std::floor((ci.x() * w.x() - g.rc - sx) / w.x()));
        const int x_hi = static_cast<int>(std::floor(((ci.x() + 1) * w.x() + g.rc - sx) / w.x()));
        const int xa = (iy == 0) ? ci.x() - reach.x() : x_lo;
        const int xb = (iy == 0) ? ci.x() + reach.x() : x_hi;
        for (int rx = xa; rx <= xb; ++rx) {
            const int ix = static_cast<int>(std::floor(static_cast<double>(rx) / nc.x()));
            const int cx = rx - ix * nc.x();
            for (int c = -reach.z(); c <= reach.z(); ++c) {
                const int rz = ci.z() + c;
                const int iz = static_cast<int>(std::floor(static_cast<double>(rz) / nc.z()));
                const int cz = rz - iz * nc.z();
                const Eigen::Vector3i img(ix, iy, iz);
                if (!ImageTable::representable(img))
                    throw InputError("NeighborList: periodic image beyond reach; box too small");
                stencil.push_back({static_cast<std::uint32_t>(g.index(Eigen::Vector3i(cx, cy, cz))),
                                   ImageTable::index(img)});
            }
        }
    }
}

// A row depends only on the particle and the cells, so rows built apart and joined in order are the
// rows built in one pass.
inline void NeighborList::append_rows(const Particles& p, const CellGrid& g, std::size_t i0, std::size_t i1,
                                      std::vector<std::uint32_t>& J, std::vector<std::uint16_t>& IMG,
                                      std::uint32_t* row_end) const {
    const double sk = m_skin;
    std::vector<Target> stencil;
    std::size_t stencil_cell = g.ncell;  // none yet
    for (std::size_t i = i0; i < i1; ++i) {
        const Eigen::Vector3i ci = g.coords(p.x[i]);
        const std::size_t cidx = g.index(ci);
        if (cidx != stencil_cell) {
            fill_stencil(g, ci, stencil);
            stencil_cell = cidx;
        }
        const Vec3 xi = p.x[i];
        const double ri = p.radius[i];
        for (const Target& t : stencil) {
            const Vec3& s = m_images.shift(t.image);
            const bool zero_image = t.image == ImageTable::zero_index;
            for (std::uint32_t q = m_cell_start[t.cell]; q < m_cell_start[t.cell + 1]; ++q) {
                const std::uint32_t j = m_cell_items[q];
                if (j < i) continue;
                if (j == i && (zero_image || t.image < ImageTable::zero_index)) continue;
                const Vec3 dr = xi - p.x[j] - s;
                const double cut = ri + p.radius[j] + sk;
                if (dr.squaredNorm() < cut * cut) {
                    J.push_back(j);
                    IMG.push_back(t.image);
                }
            }
        }
        row_end[i - i0] = static_cast<std::uint32_t>(J.size());
    }
}

inline void NeighborList::build_rows(const Particles& p, const CellGrid& g) {
    const std::size_t n = p.size();
    m_start.assign(n + 1, 0);
    m_j.clear();
    m_img.clear();
    const std::size_t chunks = chunk_count(n);
    if (chunks <= 1 || system_threads() <= 1) {
        m_j.reserve(n * 8);
        m_img.reserve(n * 8);
        append_rows(p, g, 0, n, m_j, m_img, m_start.data() + 1);
        return;
    }
    m_chunk_j.resize(chunks);
    m_chunk_img.resize(chunks);
    for_each_chunk(n, [&](std::size_t c) {
        m_chunk_j[c].clear();
        m_chunk_img[c].clear();
        append_rows(p, g, chunk_begin(c), chunk_end(c, n), m_chunk_j[c], m_chunk_img[c],
                    m_start.data() + chunk_begin(c) + 1);
    });
    std::size_t total = 0;
    for (std::size_t c = 0; c < chunks; ++c) total += m_chunk_j[c].size();
    m_j.reserve(total);
    m_img.reserve(total);
    for (std::size_t c = 0; c < chunks; ++c) {
        const auto offset_rows = static_cast<std::uint32_t>(m_j.size());
        for (std::size_t i = chunk_begin(c); i < chunk_end(c, n); ++i) m_start[i + 1] += offset_rows;
        m_j.insert(m_j.end(), m_chunk_j[c].begin(), m_chunk_j[c].end());
        m_img.insert(m_img.end(), m_chunk_img[c].begin(), m_chunk_img[c].end());
    }
}

}  // namespace edwards
