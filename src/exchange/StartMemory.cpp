// The bottom-rung samples of replicas not yet through the top row, removed (StartMemory.hpp).
#include "edwards/exchange/StartMemory.hpp"

#include <fmt/format.h>

#include "edwards/core/Error.hpp"

namespace edwards {

ExchangeResult without_start_memory(const ExchangeResult& r) {
    ExchangeResult out = r;
    const ExchangeLadder& ladder = r.params.ladder;
    out.start_memory_samples.assign(ladder.columns(), 0);
    if (r.first_top_round.empty()) return out;
    if (r.first_top_round.size() != ladder.rungs())
        throw InputError(fmt::format("without_start_memory: {} first-top rounds for {} replicas",
                                     r.first_top_round.size(), ladder.rungs()));
    for (std::size_t m = 0; m < ladder.columns(); ++m) {
        const RungSeries& in = r.series[ladder.rung(m, 0)];
        RungSeries& kept = out.series[ladder.rung(m, 0)];
        std::vector<std::int32_t>& visits = out.visits[m];
        if (in.replica.size() != in.E.size() || r.visits[m].size() != in.E.size())
            throw InputError(fmt::format("without_start_memory: column {} has {} samples, {} replicas, {} visits", m,
                                         in.E.size(), in.replica.size(), r.visits[m].size()));
        kept = RungSeries{};
        visits.clear();
        for (std::size_t t = 0; t < in.E.size(); ++t) {
            const std::int64_t round = r.params.equilibration_rounds + std::int64_t(t + 1) * r.params.sample_every;
            const std::int64_t first = r.first_top_round.at(std::size_t(in.replica[t]));
            if (first < 0 || first >= round) {
                ++out.start_memory_samples[m];
                continue;
            }
            kept.E.push_back(in.E[t]);
            kept.E_jammed.push_back(in.E_jammed[t]);
            kept.replica.push_back(in.replica[t]);
            visits.push_back(r.visits[m][t]);
        }
    }
    // A state's visits are those kept (a state seen only before its replica's first top visit has none).
    for (auto& st : out.states) st.count = 0;
    for (const auto& column : out.visits)
        for (std::int32_t v : column)
            if (v >= 0 && std::size_t(v) < out.states.size()) ++out.states[std::size_t(v)].count;
    return out;
}

}  // namespace edwards
