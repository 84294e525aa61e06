// From an exchange run to the Edwards measure: per-T* averages over the bottom rung's rigid states (raw
// 1/|det' H| and flat-corrected), errors over the replicas, diagnostics, and the exact test against a count.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "edwards/enumerate/EnumerationResult.hpp"
#include "edwards/exchange/ExchangeRun.hpp"

namespace edwards {

struct ExchangeAnalysisParams {
    std::size_t n_bootstrap = 200;      ///< block-bootstrap resamples
    std::uint64_t seed = 11;
    /// Blocks of the bootstrap: the larger of ceil(block_tau_factor * tau_int) samples (tau_int the
    /// largest of the series that enter the averages, by blocking_analysis) and the samples per mean
    /// round trip (a basin's stay at the bottom), at most n / 8. The chi-squared test of the visit
    /// counts divides them by g = 2 tau_int of the occupation of the most visited states (>= 5%).
    double block_tau_factor = 4;
    /// The errors of the column averages E_raw and E_flat (ratios of sums over the bottom's rigid
    /// samples) treat each replica's samples at the bottom as one cluster: cluster_ratio_error (the delta
    /// method, numerator and denominator together) over the replicas that visited the bottom, when at
    /// least this many did; with fewer, the block bootstrap over time (blocks as above). Why replicas:
    /// they are the independent units of an exchange run (each has its own noise; a swap exchanges their
    /// temperatures, never their configurations), while time blocks of one rung are not independent. Over
    /// 20 reruns of exchange_quick.toml the flat contributions of its 8 time blocks are anticorrelated
    /// (mean correlation of two blocks -0.071 +- 0.023 and -0.057 +- 0.022 in the two columns), almost all
    /// of it between different replicas' samples: which replicas hold the bottom during a block varies
    /// from block to block more than their shares of the whole run do. The block bootstrap counted that
    /// variation: flat errors 1.47 and 1.31 times the spread of the reruns; over the replicas 1.20 and
    /// 1.12 (raw: 1.08, 0.86 before, 0.87, 0.96 now). Where a replica keeps its basin over several
    /// visits to the bottom, time blocks share it and underestimate instead (test_exchange_errors.cpp).
    std::size_t min_error_replicas = 8;
    long min_round_trips = 5;           ///< per replica, for the verdict "equilibrated"
    /// The exact test's family-wise false-alarm rate: a run of C columns makes 3C comparisons with the
    /// count (raw <E>, flat <E>, the visit frequencies' chi-squared), each at alpha / 3C (Bonferroni):
    /// |estimate - exact| <= z sigma with z = Phi^-1(1 - alpha / 6C), and p > alpha / 3C. With 2 sigma
    /// and p > 0.01 per comparison, as before, a calibrated run of 4 columns failed about a third of
    /// the time (1 - 0.954^8 0.99^4); z = 2.64 at C = 2, 2.86 at C = 4.
    double exact_alpha = 0.05;
    std::size_t curve_points = 9;       ///< MBAR curve points (0: none)
    /// Bootstrap resamples of the MBAR curve, the state weights and X_E (ExchangeInverse.hpp). Their
    /// units are the replicas, each with all its samples on every column's bottom rung, where at least
    /// min_error_replicas replicas visited the bottom rungs; else time blocks within each rung (the
    /// columns' blocks). Why: the columns' bottoms swap replicas, and a replica brings its basin from one
    /// column's bottom to the other's and back, so the rungs' time blocks are correlated with each other
    /// and the within-rung block bootstrap, which resamples them independently, misses that covariance.
    /// Over 20 reruns of exchange_quick.toml the curve's block-bootstrap errors were 0.70-0.76 (raw) and
    /// 0.89-0.93 (flat) of the spread between the reruns, over the replicas 0.84-0.93 and 1.12-1.16 (README
    /// "Error bars, calibrated against reruns"; test_exchange_mbar_errors.cpp). The state weights' errors
    /// stay low (0.61-0.85, from 0.47-0.60): a state is carried by only a few replicas.
    std::size_t curve_bootstrap = 100;
    /// A state's ln g error is sd(g) / g over every bootstrap replicate, the lost ones as g = 0, where at
    /// least this fraction of the replicates lose it (drew none of the replicas that visited it: about
    /// three or fewer holders, e^-3 = 5%); below, the spread of ln g over the rest, whose downward bias is
    /// then small. A fraction, so the rule does not depend on curve_bootstrap. Re-analysing the 20
    /// exchange_xe reruns offline, 0.05 and "any replicate" give the same calibration (0.95-1.16);
    /// exchange_quick's states that lose 0.5-2% of the replicates get 0.79 and 0.87 with 0.05, 1.06 and
    /// 0.77 with "any" (sd(g) / g is heavy-tailed there).
    double lost_state_fraction = 0.05;
    /// The verdict says a column's <E>_raw misses basins its top row found where their predicted shift
    /// (ColumnEstimate::top_unseen_shift) is at least this many of its errors.
    double unseen_shift_sigmas = 1;
    /// The verdict says a column's <E>_raw is off the value its basins predict (ColumnEstimate::
    /// E_raw_predicted) where they differ by more than z errors, z = Phi^-1(1 - alpha / 2C) for C
    /// columns: 5% false alarms per run if the errors are right, the prediction holds and its basins
    /// carry the weight; 2.24 at C = 2, 2.50 at C = 4. On exchange_xe's 20 reruns (README "Error bars")
    /// it flags each of the top column's 10 misses (3.5-9.3 errors below the count) and none of the other
    /// 70 columns (|z| <= 2.4).
    double prediction_alpha = 0.05;
};

/// What the bottom rung of one T* column reports (energies in G d_L^3).
struct ColumnEstimate {
    double T_star = 0;
    std::size_t samples = 0, rigid = 0, saddle = 0, floppy = 0, unjammed = 0, unbalanced = 0, rattlers = 0;
    std::size_t distinct_states = 0;  ///< rigid states visited in this column
    /// <E> over the rigid states visited: raw (the sampler's own measure, 1/|det' H| in the T_aux -> 0
    /// limit) and flat (each sample weighed by |det' H| of its state), with errors over the replicas
    /// (ExchangeAnalysisParams::min_error_replicas; a 95% interval is +- 1.96 errors for many replicas).
    double E_raw = NAN, E_raw_err = NAN, E_flat = NAN, E_flat_err = NAN;
    std::size_t error_replicas = 0;  ///< the replicas behind those errors (0: block bootstrap over time)
    double tau_int = NAN;       ///< of the bottom-rung E series [samples] (blocking)
    double n_effective = NAN;   ///< samples / (2 tau_int)
    std::size_t block = 1;      ///< bootstrap block length [samples] (MBAR curves; column errors with few replicas)
    /// The top rung's mobility: quenched top samples, the distinct rigid basins among them, and the
    /// fraction of consecutive top visits of one replica (the same replica at the top twice in a row of
    /// quenched samples) whose basins differ; 0 means the top does not change basins.
    std::size_t top_samples = 0, top_basins = 0;
    double top_change_fraction = NAN;
    /// The top row's basins that this column's bottom never weighed (no kept rigid sample there), each
    /// with the share of the bottom the raw measure would give it at this T* if it weighed as each
    /// labelled state does (the flat hypothesis, exact for the counts: (48 / |Aut|) e^{-E/T*} / |det' H|,
    /// normalised with the states the bottom did visit), and the shift of <E>_raw that share would bring,
    /// p (E - <E>_raw). A run cannot put a state it never weighed into its error; this is where it can
    /// at least tell that it missed one (exchange_xe's top column: README "Error bars").
    struct UnseenBasin {
        double E = NAN, ln_det_H = NAN, predicted_share = NAN, predicted_shift = NAN;
    };
    std::vector<UnseenBasin> top_unseen;
    double top_unseen_shift = 0;  ///< the sum of their predicted shifts [G d^3]
    /// <E>_raw as the basins this column found predict it: the canonical average at this T* of the raw
    /// measure's weights (48 / |Aut|) e^{-E/T*} / |det' H| (the flat hypothesis: exact for the counts)
    /// over the states its bottom weighed and the unseen top basins above (predicted_basins of them).
    /// Without a count this is the run's own check of its bottom's visit shares: a state that the
    /// bottom visited too rarely, or never, pulls E_raw off it, as would a raw measure that is not
    /// the flat one over 1/|det' H|. No error of its own: it is a function of the basins found.
    double E_raw_predicted = NAN;
    std::size_t predicted_basins = 0;
    double E_raw_predicted_z = NAN;  ///< (E_raw - E_raw_predicted) / E_raw_err
    bool prediction_ok = true;       ///< |z| within ExchangeAnalysis::prediction_sigma (or no z)
    /// The same check of <E>_flat: the canonical average at this T* of the flat weights (48 / |Aut|)
    /// e^{-E/T*} over the same basins. <E>_flat weighs each sample by |det' H| on top of the raw
    /// measure, so a stiff state its bottom visited too rarely moves it far more than <E>_raw, and the
    /// raw check does not see that (exchange_xe seed 2001 after its prediction target: <E>_raw -0.7,
    /// <E>_flat -5.0 errors from the count). Same threshold, ExchangeAnalysis::prediction_sigma.
    double E_flat_predicted = NAN;
    double E_flat_predicted_z = NAN;  ///< (E_flat - E_flat_predicted) / E_flat_err
    bool flat_prediction_ok = true;   ///< |z| within ExchangeAnalysis::prediction_sigma (or no z)
    // Against a reference count (NaN / 0 without one):
    double E_raw_exact = NAN, E_flat_exact = NAN;
    std::size_t unknown = 0;    ///< rigid samples in states the reference does not hold
    double chi2 = NAN, chi2_p = NAN;
    int chi2_dof = 0;
    bool raw_ok = false, flat_ok = false, frequencies_ok = false;
    /// Per reference state: its visits here and the predicted probability under the raw measure.
    std::vector<std::size_t> reference_visits;
    std::vector<double> reference_p_raw;
};

/// One point of the continuous curves: MBAR over the bottom rungs of every column (reduced potentials
/// u_k = E / T*_k + E_jammed / T_aux_k of each sample; target u = E / T* + E_jammed / (r_0 T*), r_0 the
/// bottom's T_aux / T*), rigid samples only (log g = -inf for the others), their state's E as the
/// observable, and for the flat curve log g = ln |det' H| of the state. Errors: bootstrap over the
/// replicas (ExchangeAnalysisParams::curve_bootstrap; ExchangeAnalysis::curve_error_replicas).
struct CurvePoint {
    double T_star = 0;
    double E_raw = NAN, E_raw_err = NAN, E_flat = NAN, E_flat_err = NAN;
    double effective_samples = NAN;  ///< Kish count of the raw target's weights
    double E_raw_exact = NAN, E_flat_exact = NAN;  ///< with a reference
};

/// The flat weight of one visited rigid state, recovered from the sampler: MBAR's |det' H|-weighted
/// occupation p_s(T*) of the state at the grid T* where it is largest, ln g_s = ln p_s + E_s / T* -
/// f(T*) - ((3N-3)/2) ln T* (f the MBAR free energy of the flat target: the normalisations of different
/// T* made consistent; the last term is the Gaussian volume (pi T_aux / c)^{(3N-3)/2}, T_aux = r_0 T*),
/// normalised so that the visited states' weights sum to 1. S(E) = ln sum over a bin of g_s follows.
/// ln_g_err: the bootstrap over the replicas, on ln g, or on g (sd(g) / g) for a state that at least
/// ExchangeAnalysisParams::lost_state_fraction of the bootstrap replicates lose (held by a few
/// replicas; the log's spread over the rest is then too small).
struct StateWeight {
    std::size_t state = 0;      ///< index into ExchangeResult::states
    double E = 0;               ///< [G d_L^3]
    double ln_g = NAN, ln_g_err = NAN;
    double ln_g_exact = NAN;    ///< ln(48/|Aut|) of the matching reference state, normalised the same way
};

struct ExchangeAnalysis {
    std::vector<ColumnEstimate> columns;
    std::vector<StateWeight> state_weights;  ///< per visited rigid state (needs >= 2 columns)
    std::vector<CurvePoint> curve;  ///< log-spaced over [T*_min, T*_max] (empty with one column)
    /// The replicas behind the errors of curve, state_weights and X_E (0: block bootstrap within each rung).
    std::size_t curve_error_replicas = 0;
    std::int64_t min_round_trips = 0;
    double mean_round_trips = 0;
    bool equilibrated = false;        ///< every replica made at least min_round_trips round trips
    bool any_round_trip = false;      ///< every replica made at least one (else no equilibrium number)
    double exchange_overhead = 0;     ///< (swap + bookkeeping seconds) / MD seconds
    double assign_fraction = 0;       ///< assignment seconds / wall seconds
    double atom_steps_per_second_per_rung = 0;
    double seconds_to_5_round_trips = NAN;  ///< wall seconds x 5 / min round trips
    bool has_reference = false;
    bool exact_distinguishable = false;  ///< |E_raw_exact - E_flat_exact| > 3 sigma in some column
    bool exact_passed = false;           ///< every column raw_ok, flat_ok and frequencies_ok
    /// The exact test's family-wise alpha (ExchangeAnalysisParams::exact_alpha) and the threshold of each
    /// comparison it gives: within exact_sigma errors, p above exact_p_min.
    double exact_alpha = NAN, exact_sigma = NAN, exact_p_min = NAN;
    /// The prediction check's family-wise alpha (ExchangeAnalysisParams::prediction_alpha) and the
    /// threshold of each column, in errors of <E>_raw.
    double prediction_alpha = NAN, prediction_sigma = NAN;
    std::string verdict;
};

/// The analysis of `r`; `reference` (may be null) is a state count of the same system, matched state by
/// state with the run's tolerances. Its exact values use the enumeration's weights: raw
/// (48 / |Aut s|) e^{-E_s/T*} / |det' H_s|, flat (48 / |Aut s|) e^{-E_s/T*}.
ExchangeAnalysis analyse_exchange(const ExchangeResult& r, const EnumerationResult* reference,
                                  const ExchangeAnalysisParams& prm);

}  // namespace edwards
