// Entropy protocol: counts at several N, their S(E) per particle side by side, and the sampler's S(E) beside
// the count at its N.
#include "edwards/protocol/EntropyProtocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "edwards/protocol/CountStage.hpp"
#include "edwards/enumerate/EntropyDensity.hpp"
#include "edwards/io/Summary.hpp"

namespace edwards {

namespace {

/// `bins` equal bins over [E_min, E_max] of the states.
std::vector<double> equal_edges(const std::vector<double>& E, std::size_t bins) {
    const auto [lo, hi] = std::minmax_element(E.begin(), E.end());
    const double a = *lo, b = *hi > *lo ? *hi : *lo * (1 + 1e-12) + 1e-300;
    std::vector<double> edges;
    for (std::size_t k = 0; k <= bins; ++k) edges.push_back(a + (b - a) * double(k) / double(bins));
    return edges;
}

nlohmann::json binned_json(const BinnedEntropy& b) {
    return {{"edges", b.edges}, {"e", b.e_center}, {"states", b.states}, {"Sigma", b.sigma}, {"S", finite_or_null(b.S)},
            {"s", finite_or_null(b.s)}};
}

struct CountAtN {
    EnumerateSummary summary;
    BinnedEntropy binned;
};

CountAtN count_at(const EntropyScene& cfg, std::size_t n, bool quiet) {
    EnumerationConfig c = cfg.count;
    c.n = n;
    CountAtN out{summarise_enumeration(count_states(c, fmt::format("count N={}", n), quiet), cfg.ensemble), {}};
    std::vector<double> E, w;
    for (const auto& s : out.summary.result.states) E.push_back(s.analysis.E), w.push_back(1.0 / s.automorphisms);
    if (!E.empty()) out.binned = binned_entropy(E, w, equal_edges(E, cfg.bins), n);
    return out;
}

/// The sampler's visited states with their MBAR flat weights, on the count's bins at its N.
nlohmann::json sampler_beside(const EntropyScene& cfg, const CountAtN& count, RunContext& ctx, std::string& text) {
    const ExchangeOutcome o = run_exchange_stage(*cfg.exchange, ctx);
    std::vector<double> E, g;
    for (const StateWeight& w : o.analysis.state_weights)
        if (std::isfinite(w.ln_g)) E.push_back(w.E), g.push_back(std::exp(w.ln_g));
    nlohmann::json j = {{"n", cfg.exchange->system.n}, {"visited_states", E.size()},
                        {"counted_states", count.summary.result.states.size()},
                        {"verdict", o.analysis.verdict}, {"equilibrated", o.analysis.equilibrated}};
    if (E.empty() || count.binned.edges.empty()) {
        text += fmt::format("sampler at N = {}: no state weights ({})\n", cfg.exchange->system.n, o.analysis.verdict);
        return j;
    }
    const BinnedEntropy b = binned_entropy(E, g, count.binned.edges, cfg.exchange->system.n);
    const EntropyAlignment al = align_entropy(b, count.binned);
    j["binned"] = binned_json(b);
    j["offset"] = finite_or_null(al.offset);
    j["residual"] = finite_or_null(al.residual);
    j["rms_residual"] = finite_or_null(al.rms);
    j["bins_in_common"] = al.bins;
    j["exchange"] = exchange_stage_json(o);
    text += fmt::format("sampler at N = {} ({} of {} counted states visited; {}):\n", cfg.exchange->system.n, E.size(),
                        count.summary.result.states.size(), o.analysis.equilibrated ? "equilibrated" : "NOT equilibrated");
    text += fmt::format("  {:>12} {:>10} {:>10} {:>10}\n", "e [G d^3]", "S count", "S sampler", "difference");
    for (std::size_t k = 0; k < b.S.size(); ++k)
        text += fmt::format("  {:>12.5g} {:>10.4g} {:>10.4g} {:>10.3g}\n", b.e_center[k], count.binned.S[k],
                            b.S[k] + al.offset, al.residual[k]);
    text += fmt::format("  S_sampler + {:.4g} against S_count over {} bins: rms difference {:.3g}\n", al.offset,
                        al.bins, al.rms);
    return j;
}

}  // namespace

nlohmann::json run_entropy_protocol(const EntropyScene& cfg, RunContext& ctx) {
    nlohmann::json counts = nlohmann::json::array();
    std::string text = fmt::format("entropy: counts at N = {} (phi = {}, {} random starts each); s = ln(Sigma / de) / N "
                                   "at e = E / N\n",
                                   fmt::join(cfg.n, ", "), cfg.count.phi, cfg.count.quenches);
    std::vector<CountAtN> all;
    for (std::size_t n : cfg.n) {
        all.push_back(count_at(cfg, n, ctx.quiet));
        const CountAtN& c = all.back();
        const RichnessEstimate& rich = c.summary.richness;
        nlohmann::json j = c.summary.json();
        j.erase("states");
        j.erase("discovery_curve");
        j["binned"] = binned_json(c.binned);
        counts.push_back(j);
        text += fmt::format("N = {:>3}: {} states (Chao1 {:.1f} [{:.1f}, {:.1f}]), E/N in [{:.5g}, {:.5g}] G d^3\n", n,
                            rich.observed, rich.chao1, rich.chao1_lo, rich.chao1_hi,
                            c.binned.edges.empty() ? NAN : c.binned.edges.front() / double(n),
                            c.binned.edges.empty() ? NAN : c.binned.edges.back() / double(n));
        text += "   e: ";
        for (double e : c.binned.e_center) text += fmt::format(" {:>9.4g}", e);
        text += "\n   s: ";
        for (double s : c.binned.s) text += fmt::format(" {:>9.4g}", s);
        text += "\n";
    }
    nlohmann::json results = {{"phi", cfg.count.phi}, {"quenches", cfg.count.quenches}, {"counts", counts}};
    if (cfg.exchange) {
        const auto it = std::find(cfg.n.begin(), cfg.n.end(), cfg.exchange->system.n);
        results["sampler"] = sampler_beside(cfg, all[std::size_t(it - cfg.n.begin())], ctx, text);
    }
    std::fputs(text.c_str(), stdout);
    results["table"] = text;
    return results;
}

}  // namespace edwards
