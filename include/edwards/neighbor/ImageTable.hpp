// Periodic images (nx, ny, nz) in [-3, 3]^3 as small indices, with their current shift vectors.
#pragma once
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// A pair in the neighbour list refers to its image of j by a 16-bit index;
/// the shift vectors are recomputed from the box whenever it changes (shear,
/// compression), so the hot loop does dr = x_i - x_j - shift[index].
class ImageTable {
public:
    static constexpr int reach = 3;
    static constexpr int width = 2 * reach + 1;
    static constexpr int count = width * width * width;
    static constexpr std::uint16_t zero_index = (reach * width + reach) * width + reach;

    static bool representable(const Eigen::Vector3i& n) {
        return n.cwiseAbs().maxCoeff() <= reach;
    }
    static std::uint16_t index(const Eigen::Vector3i& n) {
        return static_cast<std::uint16_t>(((n.x() + reach) * width + (n.y() + reach)) * width +
                                          (n.z() + reach));
    }
    static Eigen::Vector3i image(std::uint16_t k) {
        return Eigen::Vector3i(k / (width * width) - reach, (k / width) % width - reach,
                               k % width - reach);
    }
    /// Fill shifts from the box: shift = box.image_shift(n) with the x offset of
    /// the sheared images continued from `offset_continuation`.
    template <class Box>
    void update(const Box& box, double x_offset) {
        const Vec3& L = box.lengths();
        for (int k = 0; k < count; ++k) {
            const Eigen::Vector3i n = image(static_cast<std::uint16_t>(k));
            m_shift[k] = Vec3(n.x() * L.x() + n.y() * x_offset, n.y() * L.y(), n.z() * L.z());
        }
    }
    const Vec3& shift(std::uint16_t k) const { return m_shift[k]; }

private:
    std::array<Vec3, count> m_shift{};
};

}  // namespace edwards
