// The start states' memory in an exchange run: the bottom-rung samples of replicas that have not yet been
// to the top row, where basins change, still sit in (or descend from) the basin they started in.
#pragma once
#include "edwards/exchange/ExchangeRun.hpp"

namespace edwards {

/// `r` with, in every column, the bottom-rung samples (series and visit codes) removed whose replica had
/// not sat on the top row before the sample's round: sample t of the bottom of a column is kept if its
/// replica's first_top_round is in [0, equilibration_rounds + (t + 1) sample_every). Why: the rows below
/// the top do not change basins (their T_aux is too low to cross the barriers), so until a replica first
/// reaches the top it carries the basin of the start state it was given, which the quench measure chose,
/// not the exchange's; a fixed number of equilibration rounds does not remove it for a replica that stays
/// low. One such replica in 20 reruns of exchange_xe.toml (seed 17001, replica 129) held a state at
/// E = 0.0295 G d^3, e^-77 at the top T* against the ground state, for 37 bottom samples before its first
/// visit to the top, and took all the flat weight. Other rungs, the top-basin diagnostic and the run's
/// counters are left as they are; each state's count becomes its kept visits (a state seen only in removed
/// samples keeps its place with 0, and no flat weight); start_memory_samples[m] counts the samples
/// removed in column m. A
/// result without first_top_round (not made by run_exchange) is returned unchanged. A ladder of one row
/// removes nothing (every replica starts on the top row).
ExchangeResult without_start_memory(const ExchangeResult& r);

}  // namespace edwards
