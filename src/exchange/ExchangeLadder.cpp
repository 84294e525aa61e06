// Geometric T_aux / T* rows and the harmonic estimate of their swap acceptance.
#include "edwards/exchange/ExchangeLadder.hpp"

#include <fmt/format.h>

#include <gsl/gsl_sf_erf.h>

#include <cmath>

#include "edwards/core/Error.hpp"

namespace edwards {

ExchangeLadder geometric_ladder(std::vector<double> T_star, double bottom, double top, std::size_t rows) {
    if (T_star.empty()) throw InputError("geometric_ladder: at least one T* is needed");
    for (std::size_t m = 0; m < T_star.size(); ++m)
        if (!(T_star[m] > 0 && std::isfinite(T_star[m])) || (m > 0 && !(T_star[m] > T_star[m - 1])))
            throw InputError(fmt::format("geometric_ladder: T* must be positive and strictly ascending, got {} at {}",
                                         T_star[m], m));
    if (rows < 1) throw InputError("geometric_ladder: at least one row is needed");
    if (!(bottom > 0 && std::isfinite(bottom)) || (rows > 1 && !(top > bottom && std::isfinite(top))))
        throw InputError(fmt::format("geometric_ladder: need 0 < bottom < top, got bottom {} and top {}", bottom, top));
    ExchangeLadder l;
    l.T_star = std::move(T_star);
    for (std::size_t k = 0; k < rows; ++k)
        l.ratio.push_back(rows == 1 ? bottom
                                    : bottom * std::pow(top / bottom, double(k) / double(rows - 1)));
    return l;
}

double harmonic_swap_acceptance(double q, std::size_t modes) {
    const double h = 0.5 * double(modes) * (q - 1) * (q - 1);
    const double mean = -h / q, sd = std::sqrt(h * (1 + 1 / (q * q)));
    if (!(sd > 0)) return 1.0;
    auto Phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
    auto log_Phi = [](double x) { return std::log(0.5) + gsl_sf_log_erfc(-x / std::sqrt(2.0)); };
    // <min(1, e^x)> for x ~ N(mean, sd^2). The second term is e^{mean + sd^2/2} Phi(-(mean + sd^2)/sd),
    // taken in logarithms: for q >~ 10 its first factor overflows while the second underflows, and the
    // product came out inf (a ladder of 6 rows with no swap accepted "reached" the target).
    return Phi(mean / sd) + std::exp(mean + sd * sd / 2 + log_Phi(-(mean + sd * sd) / sd));
}

std::size_t rows_for_acceptance(double bottom, double top, double target, std::size_t modes) {
    if (!(target > 0 && target < 1))
        throw InputError(fmt::format("rows_for_acceptance: the target acceptance must be in (0, 1), got {}", target));
    if (!(bottom > 0 && top > bottom)) throw InputError("rows_for_acceptance: need 0 < bottom < top");
    // The Gaussian form falls with q only to Phi(-sqrt(modes/2)) (harmonic_swap_acceptance); a target at
    // or below that floor would be met by 2 rows over any range.
    const double floor = 0.5 * std::erfc(std::sqrt(double(modes)) / 2);
    if (target <= floor)
        throw InputError(fmt::format("rows_for_acceptance: a target acceptance of {} is at or below {:.3g}, the "
                                     "floor of the harmonic estimate at {} modes; give the rows instead",
                                     target, floor, modes));
    for (std::size_t rows = 2; rows < 100000; ++rows) {
        const double q = std::pow(top / bottom, 1.0 / double(rows - 1));
        if (harmonic_swap_acceptance(q, modes) >= target) return rows;
    }
    throw InputError("rows_for_acceptance: no ladder below 100000 rows reaches the target");
}

}  // namespace edwards
