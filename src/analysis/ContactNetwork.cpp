// Iterative rattler removal on the contact network.
#include "edwards/analysis/ContactNetwork.hpp"

#include <utility>

namespace edwards {

ContactStatistics contact_statistics(const Particles& p, const NeighborList& list, int min_contacts) {
    const std::size_t n = p.size();
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    for (std::size_t i = 0; i < n; ++i)
        for (auto q = list.start()[i]; q < list.start()[i + 1]; ++q) {
            const auto j = list.partner()[q];
            const Vec3 dr = p.x[i] - p.x[j] - list.images().shift(list.image_index()[q]);
            const double s = p.radius[i] + p.radius[j];
            if (dr.squaredNorm() < s * s) edges.emplace_back(static_cast<std::uint32_t>(i), j);
        }
    ContactStatistics st;
    st.contacts.assign(n, 0);
    for (auto [i, j] : edges) {
        ++st.contacts[i];
        ++st.contacts[j];
    }
    st.rattler.assign(n, 0);
    std::vector<int> live = st.contacts;
    bool changed = true;
    while (changed) {
        changed = false;
        for (std::size_t i = 0; i < n; ++i)
            if (!st.rattler[i] && live[i] < min_contacts) {
                st.rattler[i] = 1;
                changed = true;
            }
        if (!changed) break;
        std::fill(live.begin(), live.end(), 0);
        for (auto [i, j] : edges)
            if (!st.rattler[i] && !st.rattler[j]) {
                ++live[i];
                ++live[j];
            }
    }
    std::size_t nr = 0, backbone_contacts = 0;
    for (std::size_t i = 0; i < n; ++i) nr += st.rattler[i];
    for (auto [i, j] : edges) backbone_contacts += (!st.rattler[i] && !st.rattler[j]);
    st.Z = n ? 2.0 * edges.size() / n : 0;
    st.rattler_fraction = n ? double(nr) / n : 0;
    st.Z_without_rattlers = (n > nr) ? 2.0 * backbone_contacts / double(n - nr) : 0;
    return st;
}

}  // namespace edwards
