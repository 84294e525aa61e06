// One distinct mechanically stable state of an enumeration: its analysis, positions, symmetry and frequency.
#pragma once
#include <cstddef>
#include <vector>

#include "edwards/core/Vec3.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"

namespace edwards {

struct EnumeratedState {
    StateAnalysis analysis;      ///< of the first quench that found it
    std::vector<Vec3> x;         ///< its positions, wrapped into [0, L)^3 [d_L]
    std::vector<double> radius;  ///< [d_L]
    std::vector<int> species;    ///< 0 large, 1 small
    int automorphisms = 1;       ///< |Aut s| (CubeSymmetry.hpp)
    std::size_t count = 0;       ///< quenches that ended in it (the basin measure is count / K)
    std::size_t first_quench = 0;
    double max_dE_rel = 0;       ///< largest relative energy deviation of a later find from this one
    double max_dlambda_rel = 0;  ///< largest spectrum deviation of a later find (relative to lambda_max)
    double max_residual = 0;     ///< largest final residual over its finds

    /// Flat weight of the energy-spectrum class: 48 / |Aut s| labelled translation orbits.
    double flat_weight() const { return 48.0 / automorphisms; }
};

}  // namespace edwards
