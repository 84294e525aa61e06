// X_E from an exchange run: the root of the MBAR curve <E>(T*) = E_target on each measure, bootstrapped.
#include "edwards/exchange/ExchangeInverse.hpp"

#include <cmath>

#include "ExchangeMbar.hpp"
#include "edwards/analysis/MbarBootstrap.hpp"

namespace edwards {

std::vector<CompactivityEstimate> invert_exchange(const ExchangeResult& r, const ExchangeAnalysis& a,
                                                  const ExchangeAnalysisParams& prm,
                                                  const std::vector<EnergyTarget>& targets) {
    const ExchangeLadder& l = r.params.ladder;
    std::vector<CompactivityEstimate> out;
    for (const EnergyTarget& t : targets)
        for (const char* m : {"flat", "raw"}) {
            CompactivityEstimate e;
            e.target = t.name;
            e.measure = m;
            e.E_target = t.E;
            e.E_target_err = t.E_err;
            e.X_min = l.T_star.front();
            e.X_max = l.T_star.back();
            out.push_back(e);
        }
    if (l.columns() < 2) {
        for (auto& e : out) e.outcome = "needs at least two T* columns";
        return out;
    }
    const BottomSamples b = bottom_samples(r);
    const Mbar mbar = bottom_mbar(r, b);
    const double r0 = l.ratio.front();
    auto curve = [&](const Mbar& m, const CompactivityEstimate& e) {
        const std::vector<double>& log_g = e.measure == "flat" ? b.lg_flat : b.lg_raw;
        return std::function<double(double)>(
            [&m, &b, &log_g, r0](double T) { return m.expectation(target_potential(b, T, r0), b.Es, log_g); });
    };
    auto roots = [&](const Mbar& m) {
        std::vector<double> x;
        for (const CompactivityEstimate& e : out) x.push_back(bracketed_root(curve(m, e), e.E_target, e.X_min, e.X_max));
        return x;
    };
    const BootstrapVectorResult res = mbar_bootstrap(
        mbar, roots, bottom_bootstrap(a.columns, b, prm.min_error_replicas, prm.curve_bootstrap, prm.seed + 2));
    for (std::size_t i = 0; i < out.size(); ++i) {
        CompactivityEstimate& e = out[i];
        e.replicates = res.replicates.size();
        for (const auto& rep : res.replicates)
            if (!std::isfinite(rep[i])) ++e.failed_replicates;
        finish_estimate(e, curve(mbar, e), res.estimate[i], res.error[i]);
    }
    return out;
}

}  // namespace edwards
