// The (T*, T_aux) grid of a replica-exchange run: T* columns, T_aux rows geometric in T_aux / T*.
#pragma once
#include <cstddef>
#include <vector>

#include "edwards/sampler/Schedule.hpp"

namespace edwards {

/// Rung (column m, row k) samples exp(-E/T*_m - E_jammed/T_aux_mk) with T_aux_mk = ratio_k T*_m.
/// Row 0 is the bottom (smallest T_aux / T*, where samples are assigned to balanced states), the last
/// row the top (largest, where grains change basins). Rungs are numbered m * rows() + k.
struct ExchangeLadder {
    std::vector<double> T_star;  ///< ascending [G d_L^3]
    std::vector<double> ratio;   ///< T_aux / T*, ascending (row 0 = bottom)

    std::size_t columns() const { return T_star.size(); }
    std::size_t rows() const { return ratio.size(); }
    std::size_t rungs() const { return columns() * rows(); }
    std::size_t rung(std::size_t column, std::size_t row) const { return column * rows() + row; }
    std::size_t column_of(std::size_t rung) const { return rung / rows(); }
    std::size_t row_of(std::size_t rung) const { return rung % rows(); }
    TemperaturePoint point(std::size_t rung) const {
        const double ts = T_star[column_of(rung)];
        return {ts, ratio[row_of(rung)] * ts};
    }
};

/// `rows` ratios geometric from `bottom` to `top` (rows >= 2, 0 < bottom < top; rows = 1 gives {bottom}).
/// Throws InputError otherwise, and for T* not positive and strictly ascending.
ExchangeLadder geometric_ladder(std::vector<double> T_star, double bottom, double top, std::size_t rows);

/// The mean acceptance of a swap between two rows whose T_aux differ by the factor q > 1, in the
/// harmonic limit: near a balanced state E_jammed = c |F|^2 is quadratic in `modes` coordinates, so
/// E_jammed / T_aux is Gamma(modes/2) distributed; for many modes the swap exponent
/// x = (1/T_1 - 1/T_2)(Ej_1 - Ej_2) is Gaussian with mean -(modes/2)(q - 1)^2 / q and variance
/// (modes/2)(q - 1)^2 (1 + 1/q^2), and <min(1, e^x)> follows in closed form (within ~3% of the
/// Gamma result at 15 modes and q <= 2).
double harmonic_swap_acceptance(double q, std::size_t modes);

/// The fewest rows from `bottom` to `top` whose harmonic acceptance (above) is at least `target`
/// (in (0, 1)), with `modes` = 3 N - 3 backbone modes. A prediction: the measured acceptance is
/// reported, and above the harmonic range (large T_aux, where E dominates U) it differs. Refused
/// (InputError) for a target at or below the estimate's floor Phi(-sqrt(modes/2)) (0.11 at 3 modes,
/// N = 2; 0.042 at 6), which any two rows would meet.
std::size_t rows_for_acceptance(double bottom, double top, double target, std::size_t modes);

}  // namespace edwards
