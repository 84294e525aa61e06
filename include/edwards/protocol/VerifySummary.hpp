// The verification's result, typed: the shear stage, the X_E search, the path test and the verdict.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "edwards/enumerate/CanonicalFit.hpp"
#include "edwards/match/CompactivityEstimate.hpp"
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
    /// X_E / T_eff with its error (independent errors in quadrature), the sigmas apart and the verdict.
    static Comparison compare(double X, double X_err, double T_eff, double T_eff_err);
    /// No X_E, and why ("no X_E: <why>").
    static Comparison none(const std::string& why);

    std::string measure = "anneal";       ///< VerifyScene::measure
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

    /// measure = "count" or "exchange": X_E for each target ("quenched", "sheared") on each measure
    /// (count: flat, raw, basin; exchange: flat, raw), the X_E of the reference count when the
    /// exchange has one, the stage's own results (the enumerate or exchange protocol's JSON), and
    /// whether its diagnostics pass (count: at most 2% of the states unfound by Chao1; exchange:
    /// every replica made min_round_trips round trips), with the reason.
    std::vector<CompactivityEstimate> estimates, reference_estimates;
    /// Whether the quenched sheared states are canonically distributed over the counted states:
    /// per measure, the chi-squared test of their frequencies at that measure's X_E for the quenched
    /// target (the maximum-likelihood canonical fit); with a count only.
    struct CanonicalFit {
        std::string measure;
        double X = NAN;
        CanonicalFitTest test;
    };
    std::vector<CanonicalFit> canonical_fits;
    nlohmann::json states_results;
    bool diagnostics_pass = false;
    std::string diagnostics;
    /// What the X_E verdict must also say (a failed exact test of the sampler, bootstrap replicates
    /// without a root).
    std::vector<std::string> caveats;
    /// The estimate X_E is: the scene's target on the flat measure (null if absent).
    const CompactivityEstimate* main_estimate() const;
    /// measure = "count" or "exchange", after the stage: the comparison of main_estimate() with T_eff, or
    /// why there is none (diagnostics failed, no estimate, no root, no error). Where an X_E is given,
    /// the caveats (with one for bootstrap replicates without a root, above 5% of them) end its verdict.
    void conclude_states(double T_eff, double T_eff_err);

    bool quenched_target() const { return target == "quenched"; }
    /// results of summary.json (the shear's own under stages.shear).
    nlohmann::json to_json() const;
    /// run.h5: verify/search (T*, <E> and its error per evaluation).
    void write_h5(H5Output& h5) const;
    /// The printed table of the verification.
    std::string table() const;
    /// to_json() and table() for measure = "count" or "exchange".
    nlohmann::json states_json() const;
    std::string states_table() const;
    /// The tables' first rows: the header and the shear stage's T_eff, T_eff parametric, <E> sheared
    /// and quenched (`quench` says how the quenched states were made).
    std::string shear_rows(const std::string& quench) const;
};

}  // namespace edwards
