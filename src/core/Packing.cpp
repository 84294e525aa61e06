// Random sequential insertion of bidisperse spheres on a cell grid.
#include "edwards/core/Packing.hpp"

#include <algorithm>

#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Random.hpp"

namespace edwards {

PeriodicBox make_random_packing(const RandomPackingSpec& spec, Particles& p) {
    if (spec.n < 2) throw InputError(fmt::format("RandomPackingSpec: n must be >= 2, got {}", spec.n));
    if (!(spec.phi > 0 && spec.phi < 0.5))
        throw InputError(fmt::format("RandomPackingSpec: phi must be in (0, 0.5), got {}", spec.phi));
    const std::size_t n_small = static_cast<std::size_t>(std::llround(spec.small_fraction * spec.n));
    const std::size_t n_large = spec.n - n_small;
    const double RL = 0.5, RS = 0.5 * spec.radius_ratio;
    const double solid = n_large * sphere_volume(RL) + n_small * sphere_volume(RS);
    const double L = std::cbrt(solid / spec.phi);
    PeriodicBox box(L);
    p = Particles{};

    Random rng(spec.seed);
    const double cell = 2 * RL;
    const int nc = std::max(1, static_cast<int>(std::floor(L / cell)));
    const double w = L / nc;
    std::vector<std::vector<std::uint32_t>> grid(static_cast<std::size_t>(nc) * nc * nc);
    auto cell_of = [&](const Vec3& x, int d) { return std::min(nc - 1, static_cast<int>(x[d] / w)); };
    // Centres at least min_gap (R_i + R_j) apart, and outside each other's sphere (overlap at most the
    // smaller radius): at size ratios below 1/9 the first alone would let a small sphere start deeper
    // than two of its radii inside a large one, beyond what the compression accepts.
    const int reach = static_cast<int>(std::ceil(std::max(2 * RL * spec.min_gap, RL) / w));

    for (std::size_t k = 0; k < spec.n; ++k) {
        const bool small = k >= n_large;
        const double R = small ? RS : RL;
        bool placed = false;
        for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
            const Vec3 x(rng.uniform(0, L), rng.uniform(0, L), rng.uniform(0, L));
            bool ok = true;
            const int cx = cell_of(x, 0), cy = cell_of(x, 1), cz = cell_of(x, 2);
            for (int a = -reach; a <= reach && ok; ++a)
                for (int b = -reach; b <= reach && ok; ++b)
                    for (int c = -reach; c <= reach && ok; ++c) {
                        const std::size_t idx =
                            ((static_cast<std::size_t>((cx + a + nc) % nc) * nc + (cy + b + nc) % nc) * nc +
                             (cz + c + nc) % nc);
                        for (std::uint32_t j : grid[idx]) {
                            const Vec3 dr = box.minimum_image(x - p.x[j]);
                            const double s = std::max(spec.min_gap * (R + p.radius[j]), std::max(R, p.radius[j]));
                            if (dr.squaredNorm() < s * s) { ok = false; break; }
                        }
                    }
            if (!ok) continue;
            p.add(x, R, sphere_volume(R), small ? 1 : 0);
            grid[(static_cast<std::size_t>(cx) * nc + cy) * nc + cz].push_back(static_cast<std::uint32_t>(k));
            placed = true;
        }
        if (!placed)
            throw InputError(fmt::format("RandomPackingSpec: could not insert sphere {} at phi = {}", k, spec.phi));
    }
    return box;
}

}  // namespace edwards
