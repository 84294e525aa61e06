// Cube symmetries and the automorphism count of a configuration in a cubic periodic box.
#include "edwards/enumerate/CubeSymmetry.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace edwards {

const std::array<Mat3, 48>& cube_symmetries() {
    static const std::array<Mat3, 48> table = [] {
        std::array<Mat3, 48> g;
        std::array<int, 3> perm{0, 1, 2};
        int k = 0;
        do {
            for (int signs = 0; signs < 8; ++signs) {
                Mat3 m = Mat3::Zero();
                for (int r = 0; r < 3; ++r) m(r, perm[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
                g[k++] = m;
            }
        } while (std::next_permutation(perm.begin(), perm.end()));
        return g;
    }();
    return table;
}

namespace {
Vec3 minimum_image(Vec3 d, double L) {
    for (int k = 0; k < 3; ++k) d[k] -= L * std::round(d[k] / L);
    return d;
}
}  // namespace

int automorphism_count(const std::vector<Vec3>& x, const std::vector<int>& species,
                       const std::vector<std::uint8_t>& skip, double L, double tol) {
    std::vector<std::size_t> bb;
    for (std::size_t a = 0; a < x.size(); ++a)
        if (!skip[a]) bb.push_back(a);
    if (bb.empty()) return 0;
    std::map<int, int> per_species;
    for (std::size_t a : bb) ++per_species[species[a]];
    int rare = per_species.begin()->first;
    for (const auto& [sp, c] : per_species)
        if (c < per_species[rare]) rare = sp;
    std::size_t a0 = bb.front();
    for (std::size_t a : bb)
        if (species[a] == rare) {
            a0 = a;
            break;
        }
    const double tol2 = tol * tol;
    int count = 0;
    std::vector<std::uint8_t> used(x.size());
    for (const Mat3& g : cube_symmetries())
        for (std::size_t b : bb) {
            if (species[b] != rare) continue;
            const Vec3 t = x[b] - g * x[a0];
            std::fill(used.begin(), used.end(), 0);
            bool all = true;
            for (std::size_t a : bb) {
                const Vec3 y = g * x[a] + t;
                bool found = false;
                for (std::size_t c : bb)
                    if (!used[c] && species[c] == species[a] && minimum_image(y - x[c], L).squaredNorm() < tol2) {
                        used[c] = 1;
                        found = true;
                        break;
                    }
                if (!found) {
                    all = false;
                    break;
                }
            }
            count += all;
        }
    return count;
}

}  // namespace edwards
