// Particle storage operations.
#include "edwards/core/Particles.hpp"

#include <algorithm>

namespace edwards {

void Particles::add(const Vec3& position, double r, double m, int sp) {
    x.push_back(position);
    v.push_back(Vec3::Zero());
    f.push_back(Vec3::Zero());
    radius.push_back(r);
    mass.push_back(m);
    species.push_back(sp);
    id.push_back(static_cast<std::int64_t>(id.size()));
    image.push_back(Eigen::Vector3i::Zero());
    if (m_rotational) {
        omega.push_back(Vec3::Zero());
        torque.push_back(Vec3::Zero());
    }
    if (!f_ext.empty()) f_ext.push_back(Vec3::Zero());
}

void Particles::enable_rotation() {
    m_rotational = true;
    omega.assign(size(), Vec3::Zero());
    torque.assign(size(), Vec3::Zero());
}

double Particles::max_radius() const {
    return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& order) {
    if (a.empty()) return;
    std::vector<T> b(a.size());
    for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
    a.swap(b);
}
}  // namespace

void Particles::permute(const std::vector<std::uint32_t>& order) {
    apply(x, order);
    apply(v, order);
    apply(f, order);
    apply(radius, order);
    apply(mass, order);
    apply(species, order);
    apply(id, order);
    apply(image, order);
    apply(omega, order);
    apply(torque, order);
    apply(f_ext, order);
}

Vec3 Particles::momentum() const {
    Vec3 p = Vec3::Zero();
    for (std::size_t i = 0; i < size(); ++i) p += mass[i] * v[i];
    return p;
}

double Particles::kinetic_energy() const {
    double k = 0;
    for (std::size_t i = 0; i < size(); ++i) k += 0.5 * mass[i] * v[i].squaredNorm();
    for (std::size_t i = 0; i < omega.size(); ++i) k += 0.5 * inertia(i) * omega[i].squaredNorm();
    return k;
}

}  // namespace edwards
