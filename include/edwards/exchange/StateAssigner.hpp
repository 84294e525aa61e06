// Bottom-rung samples to balanced states: Newton on F, classification, a catalogue of the states visited.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/contact/HertzNormal.hpp"
#include "edwards/core/Particles.hpp"
#include "edwards/enumerate/EnumeratedState.hpp"
#include "edwards/enumerate/StateCatalogue.hpp"
#include "edwards/exchange/ExchangeParams.hpp"

namespace edwards {

/// What a sample was assigned to: a rigid state's catalogue index (>= 0), or one of these codes.
enum VisitCode : std::int32_t {
    visit_saddle = -1,    ///< balanced, with a negative backbone mode
    visit_floppy = -2,    ///< balanced, with a zero mode besides the translations
    visit_unjammed = -3,  ///< no backbone
    visit_unbalanced = -4,  ///< Newton did not reach the force tolerance (not near a balanced state)
    visit_rattlers = -5,  ///< rigid with rattlers: their cage volume, not a Gaussian, enters the T_aux -> 0 weight
};

/// The polished state of one sample (computed independently of the catalogue, so in parallel).
struct PolishedSample {
    StateAnalysis analysis;
    std::vector<Vec3> x;  ///< polished positions, wrapped [d_L]
    bool converged = false;
};

/// Newton on F from the sample (polish_to_balance), wrap, analyse_state.
PolishedSample polish_sample(const Particles& p, const PeriodicBox& box, const HertzNormal& law,
                             const ExchangeParams& prm);

/// A sample quenched to its basin's minimum (quench_to_balance: FIRE on E, rattlers out, Newton), then
/// analysed: the basin an energy descent reaches (for the top rung's mobility diagnostic).
PolishedSample quench_sample(const Particles& p, const PeriodicBox& box, const HertzNormal& law,
                             const ExchangeParams& prm);

/// The rigid, rattler-free states the bottom rungs visited, in order of first visit, with their
/// analysis, positions, |Aut| and visit counts (over all columns).
class StateAssigner {
public:
    StateAssigner(const ExchangeParams& prm, double L, HertzNormal law);
    /// The visit code of a polished sample (a new rigid state is added, its |Aut| computed).
    std::int32_t assign(const PolishedSample& s, const std::vector<double>& radius, const std::vector<int>& species);
    const std::vector<EnumeratedState>& states() const { return m_states; }
    std::size_t size() const { return m_states.size(); }
    /// The index of a reference state (e.g. from an enumeration) in this catalogue's sense, or -1.
    std::ptrdiff_t find(const StateAnalysis& a) const { return m_catalogue.find(a); }
    /// analyse_state of positions in this catalogue's box, with its zero tolerance.
    StateAnalysis analyse(const Particles& p) const;
    /// Overwrites the visit counts (a catalogue rebuilt from a checkpoint); one per state.
    void set_counts(const std::vector<std::size_t>& counts);

private:
    const ExchangeParams& m_prm;
    double m_L;
    HertzNormal m_law;
    StateCatalogue m_catalogue;
    std::vector<EnumeratedState> m_states;
};

}  // namespace edwards
