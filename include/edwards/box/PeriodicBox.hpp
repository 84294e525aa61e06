// Orthorhombic periodic box (cubic by default): minimum image, wrapping, image shifts.
#pragma once
#include <cmath>

#include <Eigen/Core>

#include "edwards/core/Vec3.hpp"

namespace edwards {

/// Fully periodic orthorhombic box [0, Lx) x [0, Ly) x [0, Lz), lengths in d_L.
class PeriodicBox {
public:
    static constexpr bool sheared = false;

    explicit PeriodicBox(double L) : m_L(L, L, L) {}
    explicit PeriodicBox(const Vec3& L) : m_L(L) {}

    const Vec3& lengths() const { return m_L; }
    double volume() const { return m_L.prod(); }
    /// Isotropic rescaling of the box by factor s (positions are rescaled by the caller).
    void scale(double s) { m_L *= s; }
    void set_lengths(const Vec3& L) { m_L = L; }

    /// Position of the image (nx, ny, nz) relative to the original.
    Vec3 image_shift(int nx, int ny, int nz) const {
        return Vec3(nx * m_L.x(), ny * m_L.y(), nz * m_L.z());
    }
    /// Nearest-image separation vector.
    Vec3 minimum_image(Vec3 dr) const {
        for (int d = 0; d < 3; ++d) dr[d] -= m_L[d] * std::round(dr[d] / m_L[d]);
        return dr;
    }
    /// Map x into the box, counting crossings in `image`. Returns the number of
    /// y crossings (the Lees-Edwards box needs it for velocities).
    int wrap(Vec3& x, Eigen::Vector3i& image) const {
        wrap_axis(x, image, 0);
        const int ny = wrap_axis(x, image, 1);
        wrap_axis(x, image, 2);
        return ny;
    }
    /// Streaming velocity difference u(y_i) - u(y_j) for a pair separated by dr (zero here).
    Vec3 streaming_difference(const Vec3&) const { return Vec3::Zero(); }
    double shear_rate() const { return 0.0; }
    /// Box vectors as columns (a, b, c).
    Mat3 matrix() const { return m_L.asDiagonal(); }

protected:
    /// Wrap coordinate d into [0, L_d); returns the number of crossings.
    /// A coordinate within round-off below a face (x = -1e-17) lands on the upper face x = L after the
    /// shift; it is then moved to 0, which is one more crossing (the image count keeps the unwrapped
    /// position). A result within round-off below 0 is clamped to 0 (a move of less than an ulp of L).
    int wrap_axis(Vec3& x, Eigen::Vector3i& image, int d) const {
        int n = static_cast<int>(std::floor(x[d] / m_L[d]));
        if (n != 0) x[d] -= n * m_L[d];
        if (x[d] >= m_L[d]) {  // round-off onto the upper face
            x[d] -= m_L[d];
            ++n;
        }
        if (x[d] < 0) x[d] = 0;
        image[d] += n;
        return n;
    }

    Vec3 m_L;
};

}  // namespace edwards
