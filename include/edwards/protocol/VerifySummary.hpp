// The verification's result, typed: the shear stage, the X_E search, the path test and the verdict.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/match/InverseSearch.hpp"
#include "edwards/protocol/ShearSummary.hpp"

namespace edwards {

class H5Output;

/// Energies and temperatures in G d_L^3.
struct VerifySummary {
    /// What the annealed end energies must match: the mean, its error and the distribution's width.
    struct EnergyTarget {
        double mean = 0, error = 0, std = 0;
    };
    /// The seed's path test: the end energy of the anneal with T* = T_eff, placed in the target distribution.
    struct PathTest {
        double mean = 0, error = 0, z = NAN, percentile = NAN;
    };
    /// X_E / T_eff, its error, and how many sigma X_E and T_eff are apart (NaN without an X_E).
    struct Comparison {
        double ratio = NAN, ratio_err = NAN, sigma = NAN;
        std::string verdict;
    };

    ShearSummary shear;                   ///< T_eff and the sheared (and quenched) energies
    std::string target;                   ///< "sheared" or "quenched" (VerifyScene::target)
    EnergyTarget energy_target;
    InverseSearchResult search;
    PathTest path1;
    Comparison comparison;
    double anneal_phi = 0;                ///< the volume fraction annealed at (0: the packing at the pressure)
    nlohmann::json anneal_packing;        ///< the packing the anneals start from, as measured
    std::vector<nlohmann::json> search_history;  ///< every evaluation's T* and end energies
    long annealing_steps = 0;
    double wall_seconds = 0;

    bool quenched_target() const { return target == "quenched"; }
    /// results of summary.json (the shear's own under stages.shear).
    nlohmann::json to_json() const;
    /// run.h5: verify/search (T*, <E> and its error per evaluation).
    void write_h5(H5Output& h5) const;
    /// The printed table of the verification.
    std::string table() const;
};

}  // namespace edwards
