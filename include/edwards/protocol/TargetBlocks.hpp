// The block rule of every run that goes on until a target error: how far the error is from its target,
// and how much more to run (the shear in strain, the exchange in rounds).
#pragma once
#include <vector>

namespace edwards {

/// error / |value| (inf when the value is 0 or either is not finite).
double relative_error(double value, double error);

/// The amount of the next block (strain, rounds) after `done` of it, for results whose achieved/target
/// error ratios are `ratios` (the largest decides; <= 1 for all: 0, no block). With error ~ amount^-1/2
/// the missing amount is done (ratio^2 - 1); that projection is clamped to [first / 4, first], `first`
/// the first measurement's amount: the lower bound limits how often the rule looks at its own noisy
/// error (each look that may stop biases the achieved error low), the upper bound how far one
/// pessimistic error estimate commits the run. The caller clips it to the budget.
double next_block_strain(double done, const std::vector<double>& ratios, double first);

}  // namespace edwards
