// Polish a bottom-rung sample to the balanced state it fluctuates about, classify it, catalogue it.
#include "edwards/exchange/StateAssigner.hpp"

#include "edwards/enumerate/CubeSymmetry.hpp"
#include "edwards/enumerate/Quench.hpp"

namespace edwards {

namespace {

/// The sample after `move` (a polish or a quench) brought it to balance: wrapped positions and analysis.
template <class Move>
PolishedSample settle(const Particles& p_in, const PeriodicBox& box, const HertzNormal& law, const ExchangeParams& prm,
                      Move&& move) {
    Particles p = p_in;
    const QuenchResult q = move(p);
    PolishedSample s;
    s.converged = q.converged;
    for (Vec3 x : p.x) {
        Eigen::Vector3i img = Eigen::Vector3i::Zero();
        box.wrap(x, img);
        s.x.push_back(x);
    }
    p.x = s.x;
    s.analysis = analyse_state(p, box, law, prm.zero_tol, prm.polish.skin);
    return s;
}

}  // namespace

PolishedSample polish_sample(const Particles& p, const PeriodicBox& box, const HertzNormal& law,
                             const ExchangeParams& prm) {
    return settle(p, box, law, prm, [&](Particles& q) { return polish_to_balance(q, box, law, prm.polish); });
}

PolishedSample quench_sample(const Particles& p, const PeriodicBox& box, const HertzNormal& law,
                             const ExchangeParams& prm) {
    return settle(p, box, law, prm, [&](Particles& q) { return quench_to_balance(q, box, law, prm.polish); });
}

StateAssigner::StateAssigner(const ExchangeParams& prm, double L, HertzNormal law)
    : m_prm(prm), m_L(L), m_law(law), m_catalogue(prm.energy_tol, prm.spectrum_tol) {}

StateAnalysis StateAssigner::analyse(const Particles& p) const {
    const PeriodicBox box(Vec3(m_L, m_L, m_L));
    return analyse_state(p, box, m_law, m_prm.zero_tol, m_prm.polish.skin);
}

std::int32_t StateAssigner::assign(const PolishedSample& s, const std::vector<double>& radius,
                                   const std::vector<int>& species) {
    if (!s.converged) return visit_unbalanced;
    const StateAnalysis& a = s.analysis;
    switch (a.kind) {
        case StateKind::saddle: return visit_saddle;
        case StateKind::floppy: return visit_floppy;
        case StateKind::unjammed: return visit_unjammed;
        case StateKind::rigid: break;
    }
    if (a.has_rattlers()) return visit_rattlers;
    const std::ptrdiff_t k = m_catalogue.find(a);
    if (k >= 0) {
        ++m_states[static_cast<std::size_t>(k)].count;
        return static_cast<std::int32_t>(k);
    }
    EnumeratedState e;
    e.analysis = a;
    e.x = s.x;
    e.radius = radius;
    e.species = species;
    e.automorphisms = automorphism_count(s.x, species, a.rattler, m_L, m_prm.symmetry_tol);
    e.count = 1;
    m_states.push_back(std::move(e));
    return static_cast<std::int32_t>(m_catalogue.add(a));
}

void StateAssigner::set_counts(const std::vector<std::size_t>& counts) {
    for (std::size_t k = 0; k < m_states.size() && k < counts.size(); ++k) m_states[k].count = counts[k];
}

}  // namespace edwards
