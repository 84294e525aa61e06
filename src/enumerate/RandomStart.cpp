// Random starts of the enumeration (box length at a volume fraction, uniform positions).
#include "edwards/enumerate/RandomStart.hpp"

#include <cmath>

#include "edwards/core/Material.hpp"

namespace edwards {

namespace {
double radius_of(std::size_t i, std::size_t n, double radius_ratio) {
    return i < (n + 1) / 2 ? 0.5 : 0.5 * radius_ratio;
}
}  // namespace

double enumeration_box_length(std::size_t n, double radius_ratio, double phi) {
    double v = 0;
    for (std::size_t i = 0; i < n; ++i) v += sphere_volume(radius_of(i, n, radius_ratio));
    return std::cbrt(v / phi);
}

Particles enumeration_start(std::size_t n, double radius_ratio, double L, Random& rng) {
    Particles p;
    for (std::size_t i = 0; i < n; ++i) {
        Vec3 x;
        for (int d = 0; d < 3; ++d) x[d] = L * rng.uniform();
        const double R = radius_of(i, n, radius_ratio);
        p.add(x, R, sphere_volume(R), i < (n + 1) / 2 ? 0 : 1);
    }
    return p;
}

}  // namespace edwards
