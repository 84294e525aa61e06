// Lees-Edwards box: flow x, gradient y, vorticity z; image offset kept modulo Lx.
#pragma once
#include <cmath>

#include "edwards/box/PeriodicBox.hpp"

namespace edwards {

/// Periodic box whose y images slide in x: the image above (ny = +1) is shifted by
/// +offset in x and moves with +shear_rate * Ly. The streaming profile is
/// u(y) = shear_rate * y e_x; particle velocities are stored relative to it
/// (peculiar), so they do not jump when a particle crosses a y face; the lab
/// velocity does, by -ny * shear_rate * Ly e_x (see velocity_jump()).
///
/// Why the offset is kept modulo Lx and the strain separately: after a strain
/// of 1e4 an unwrapped offset would be 1e4 Lx and carry 1e4 times the rounding
/// error of a wrapped one. Advancing the offset modulo Lx keeps it exact to
/// round-off of Lx at any accumulated strain.
class LeesEdwardsBox : public PeriodicBox {
public:
    static constexpr bool sheared = true;

    explicit LeesEdwardsBox(double L, double shear_rate = 0.0)
        : PeriodicBox(L), m_rate(shear_rate) {}
    LeesEdwardsBox(const Vec3& L, double shear_rate) : PeriodicBox(L), m_rate(shear_rate) {}

    double shear_rate() const { return m_rate; }
    /// Isotropic rescaling (pressure control under shear): the image offset scales with the box.
    void scale(double s) {
        PeriodicBox::scale(s);
        m_offset *= s;
    }
    void set_shear_rate(double r) { m_rate = r; }
    /// x shift of the image above, in [0, Lx).
    double offset() const { return m_offset; }
    /// Accumulated strain gamma (not wrapped).
    double strain() const { return m_strain; }

    /// Set the strain; the offset becomes gamma Ly modulo Lx.
    void set_strain(double gamma) {
        m_strain = gamma;
        m_offset = std::fmod(gamma * m_L.y(), m_L.x());
        if (m_offset < 0) m_offset += m_L.x();
    }
    /// Restore a state exactly as strain() and offset() returned it (a checkpoint: set_strain would
    /// recompute the offset, which after many steps differs from the advanced one in its last bits).
    void restore(double gamma, double offset) {
        m_strain = gamma;
        m_offset = offset;
    }
    /// Advance the shear by a time dt.
    void advance(double dt) {
        const double d_gamma = m_rate * dt;
        m_strain += d_gamma;
        m_offset += d_gamma * m_L.y();
        m_offset -= m_L.x() * std::floor(m_offset / m_L.x());
        if (m_offset >= m_L.x()) m_offset = 0.0;
    }

    Vec3 image_shift(int nx, int ny, int nz) const {
        return Vec3(nx * m_L.x() + ny * m_offset, ny * m_L.y(), nz * m_L.z());
    }
    Vec3 minimum_image(Vec3 dr) const {
        const double ny = std::round(dr.y() / m_L.y());
        dr.x() -= ny * m_offset;
        dr.y() -= ny * m_L.y();
        dr.x() -= m_L.x() * std::round(dr.x() / m_L.x());
        dr.z() -= m_L.z() * std::round(dr.z() / m_L.z());
        return dr;
    }
    /// Map x into the box, counting crossings in `image`; returns the y crossings. Each y crossing
    /// moves x by the offset, including the one of a y within round-off below the lower face, which
    /// the shift puts on the upper face (moving it to 0 is one more crossing, and x moves back).
    int wrap(Vec3& x, Eigen::Vector3i& image) const {
        int ny = static_cast<int>(std::floor(x.y() / m_L.y()));
        if (ny != 0) x.y() -= ny * m_L.y();
        if (x.y() >= m_L.y()) {  // round-off onto the upper face
            x.y() -= m_L.y();
            ++ny;
        }
        if (x.y() < 0) x.y() = 0;
        if (ny != 0) {
            x.x() -= ny * m_offset;
            image.y() += ny;
        }
        wrap_axis(x, image, 0);
        wrap_axis(x, image, 2);
        return ny;
    }
    /// Change of the lab-frame velocity of a particle that crossed ny y faces.
    Vec3 velocity_jump(int ny) const { return Vec3(-ny * m_rate * m_L.y(), 0, 0); }
    /// u(y_i) - u(y_j) for the pair separation dr (minimum image or image shifted).
    Vec3 streaming_difference(const Vec3& dr) const { return Vec3(m_rate * dr.y(), 0, 0); }
    /// Box vectors as columns: b = (offset, Ly, 0) carries the tilt.
    Mat3 matrix() const {
        Mat3 m = m_L.asDiagonal();
        m(0, 1) = m_offset;
        return m;
    }

private:
    double m_rate = 0.0;
    double m_offset = 0.0;
    double m_strain = 0.0;
};

}  // namespace edwards
