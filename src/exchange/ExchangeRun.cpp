// The replica-exchange driver: replicas on threads between rounds, swaps in order, samples, assignment,
// checkpoints.
#include "edwards/exchange/ExchangeRun.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include "edwards/core/Error.hpp"
#include "edwards/core/Distributed.hpp"
#include "edwards/core/Parallel.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"

namespace edwards {

namespace {

using Sampler = EdwardsSampler<PeriodicBox>;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
    return std::chrono::duration<double>(clock_type::now() - t0).count();
}

/// The noise stream of replica r: splitmix64 of (seed, r), apart from the swap numbers' keys.
std::uint64_t replica_seed(std::uint64_t seed, std::size_t r) {
    std::uint64_t z = (seed ^ 0x5eedface5eedfaceull) * 0x9E3779B97F4A7C15ull + (r + 1) * 0xD1B54A32D192ED03ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

SamplerParams sampler_params(const ExchangeParams& prm) {
    SamplerParams s;
    s.friction = prm.friction;
    s.dt_safety = prm.dt_safety;
    s.configurational_temperature = false;
    // Upper rungs sample exp(-E/T*) nearly canonically, and T* ~ E per mode is hot: overlaps beyond
    // the shear runs' safety limit are states of the measure here, not a failure (and so may a
    // balanced start's be, at phi = 0.80).
    s.overlap_limit = std::numeric_limits<double>::infinity();
    return s;
}

void check(const ExchangeParams& prm, std::size_t starts) {
    if (prm.ladder.rungs() == 0) throw InputError("run_exchange: the ladder has no rung");
    if (starts == 0) throw InputError("run_exchange: no start configuration");
    if (prm.steps_per_round < 1 || prm.rounds < 1 || prm.equilibration_rounds < 0 || prm.sample_every < 1)
        throw InputError(fmt::format("run_exchange: steps_per_round {} and rounds {} must be >= 1, "
                                     "equilibration_rounds {} >= 0, sample_every {} >= 1",
                                     prm.steps_per_round, prm.rounds, prm.equilibration_rounds, prm.sample_every));
    if (!(prm.dt_safety > 0 && prm.dt_safety < 1))
        throw InputError(fmt::format("run_exchange: dt_safety must be in (0, 1), got {}", prm.dt_safety));
}

/// The catalogue's states (positions and visit counts); the analysis is recomputed on load.
void save_catalogue(ArchiveWriter& a, const StateAssigner& c) {
    a.put(static_cast<std::int64_t>(c.size()));
    for (const auto& s : c.states()) {
        a.put(s.x);
        a.put(static_cast<std::int64_t>(s.count));
    }
}

/// Rebuilds a catalogue written by save_catalogue (every state must come back as itself); returns its size.
std::int64_t load_catalogue(ArchiveReader& a, const Particles& like, StateAssigner& c, std::int64_t max_states) {
    const std::string where = fmt::format("checkpoint '{}'", a.path().string());
    const std::int64_t n = a.get_int();
    if (n < 0 || n > max_states) throw InputError(fmt::format("{}: {} catalogued states is out of range", where, n));
    std::vector<std::size_t> counts;
    for (std::int64_t k = 0; k < n; ++k) {
        Particles p = like;
        p.x = a.get_vector<Vec3>();
        if (p.x.size() != like.size()) throw InputError(where + ": a state's positions do not match N");
        const std::int64_t count = a.get_int();
        PolishedSample s;
        s.converged = true;
        s.x = p.x;
        s.analysis = c.analyse(p);
        if (count < 1 || c.assign(s, like.radius, like.species) != static_cast<std::int32_t>(k))
            throw InputError(fmt::format("{}: stored state {} does not rebuild the catalogue", where, k));
        counts.push_back(static_cast<std::size_t>(count));
    }
    c.set_counts(counts);
    return n;
}

/// Everything that evolves, and its checkpoint.
struct ExchangeState {
    const ExchangeParams& prm;
    const PeriodicBox& box;
    HertzNormal law;
    std::vector<Sampler> samplers;
    ReplicaExchange exchange;
    StateAssigner assigner;      ///< the bottom rungs' balanced states
    StateAssigner top_assigner;  ///< the top rungs' quenched basins (the mobility diagnostic)
    ExchangeResult res;
    long round = 0;  ///< rounds done, equilibration included
    long total = 0;  ///< rounds to run, equilibration included: rounds, plus the extensions granted so far

    ExchangeState(const ExchangeParams& p, const PeriodicBox& b, HertzNormal l)
        : prm(p), box(b), law(l), exchange(p.ladder, p.seed, p.swap_sweeps), assigner(p, b.lengths().x(), l), top_assigner(p, b.lengths().x(), l) {}

    std::vector<double> energies(bool jammed) const {
        std::vector<double> v;
        for (const auto& s : samplers) v.push_back(jammed ? s.totals().jammed_energy : s.totals().energy);
        return v;
    }

    /// The most rounds the run may reach: equilibration, then rounds or the extensions' budget max_rounds.
    long budget() const { return prm.equilibration_rounds + std::max(prm.rounds, prm.max_rounds); }

    void save(ArchiveWriter& a) const {
        a.put(static_cast<std::int64_t>(round));
        a.put(static_cast<std::int64_t>(total));
        a.put(static_cast<std::int64_t>(res.extension_blocks));
        exchange.save(a);
        for (const auto& s : samplers) s.save(a);
        for (const auto& r : res.series) {
            a.put(r.E);
            a.put(r.E_jammed);
            a.put(std::vector<int>(r.replica.begin(), r.replica.end()));
        }
        for (const auto& v : res.visits) a.put(std::vector<int>(v.begin(), v.end()));
        save_catalogue(a, assigner);
        save_catalogue(a, top_assigner);
        for (std::size_t m = 0; m < res.top_basins.size(); ++m) {
            a.put(std::vector<int>(res.top_basins[m].begin(), res.top_basins[m].end()));
            a.put(std::vector<int>(res.top_replicas[m].begin(), res.top_replicas[m].end()));
        }
        a.put(res.md_seconds);
        a.put(res.exchange_seconds);
        a.put(res.assign_seconds);
        a.put(res.atom_steps);
    }

    void load(ArchiveReader& a, const Particles& like) {
        const std::string where = fmt::format("checkpoint '{}'", a.path().string());
        round = a.get_int();
        total = a.get_int();
        res.extension_blocks = a.get_int();
        if (total < prm.equilibration_rounds + prm.rounds || total > budget())
            throw InputError(fmt::format("{}: {} rounds to run is outside [{}, {}]", where, total,
                                         prm.equilibration_rounds + prm.rounds, budget()));
        if (round < 0 || round > total)
            throw InputError(fmt::format("{}: round {} is outside [0, {}]", where, round, total));
        if (res.extension_blocks < 0 || res.extension_blocks > total)
            throw InputError(fmt::format("{}: {} extension blocks is out of range", where, res.extension_blocks));
        exchange.load(a);
        for (auto& s : samplers) s.load(a);
        const long samples_max = (budget() - prm.equilibration_rounds) / prm.sample_every + 1;
        auto bounded = [&](std::size_t n) {
            if (n > static_cast<std::size_t>(samples_max))
                throw InputError(fmt::format("{}: {} samples, more than the run can take ({})", where, n, samples_max));
        };
        const auto R = static_cast<std::int32_t>(samplers.size());
        for (auto& r : res.series) {
            r.E = a.get_vector<double>();
            r.E_jammed = a.get_vector<double>();
            const auto rep = a.get_vector<int>();
            bounded(r.E.size());
            if (r.E_jammed.size() != r.E.size() || rep.size() != r.E.size())
                throw InputError(where + ": rung series of unequal lengths");
            for (int x : rep)
                if (x < 0 || x >= R) throw InputError(where + ": a replica index outside the ladder");
            r.replica.assign(rep.begin(), rep.end());
        }
        std::vector<std::vector<int>> visits;
        for (auto& v : res.visits) {
            const auto w = a.get_vector<int>();
            bounded(w.size());
            visits.push_back(w);
            v.assign(w.begin(), w.end());
        }
        const std::int64_t n_states = load_catalogue(a, like, assigner, samples_max * std::int64_t(res.visits.size()));
        for (const auto& v : visits)
            for (int x : v)
                if (x >= n_states || x < visit_rattlers) throw InputError(where + ": a visit code out of range");
        const std::int64_t n_top = load_catalogue(a, like, top_assigner, samples_max * std::int64_t(res.visits.size()));
        for (std::size_t m = 0; m < res.top_basins.size(); ++m) {
            const auto b = a.get_vector<int>(), rep = a.get_vector<int>();
            bounded(b.size());
            if (rep.size() != b.size()) throw InputError(where + ": top-basin series of unequal lengths");
            for (std::size_t t = 0; t < b.size(); ++t)
                if (b[t] >= n_top || b[t] < visit_rattlers || rep[t] < 0 || rep[t] >= R)
                    throw InputError(where + ": a top-basin code or replica out of range");
            res.top_basins[m].assign(b.begin(), b.end());
            res.top_replicas[m].assign(rep.begin(), rep.end());
        }
        res.md_seconds = a.get_double();
        res.exchange_seconds = a.get_double();
        res.assign_seconds = a.get_double();
        res.atom_steps = a.get_double();
    }
};

}  // namespace

namespace {

/// Each rung's dt from the stiffness of its U at the first start state (fixed for the run).
std::vector<double> rung_time_steps(const ExchangeParams& prm, const Particles& start, const PeriodicBox& box,
                                    const HertzNormal& law) {
    const SamplerParams sp = sampler_params(prm);
    Sampler probe(start, box, law, prm.c, prm.skin, sp, 0);
    std::vector<double> dt;
    for (std::size_t k = 0; k < prm.ladder.rungs(); ++k) {
        const TemperaturePoint pt = prm.ladder.point(k);
        const double w2 = probe.omega_max_squared(pt.T_aux / pt.T_star, 2.0 * prm.c, sp.power_iterations);
        if (!(w2 > 0)) throw PhysicsError("run_exchange: the start state has no contact (omega_max = 0)");
        dt.push_back(prm.dt_safety * 2.0 / std::sqrt(w2));
    }
    return dt;
}

/// The MD of every replica between two rounds (threads), then the swaps and the velocity rescaling.
void advance_round(ExchangeState& st) {
    const ExchangeParams& prm = st.prm;
    const ExchangeLadder& ladder = prm.ladder;
    ExchangeResult& res = st.res;
    const std::size_t R = ladder.rungs();
    auto t0 = clock_type::now();
    // Each replica's MD on its rank; then every rank holds every replica's state (Distributed.hpp), so
    // the swaps, samples and checkpoints that follow are computed alike on every rank.
    run_distributed(
        R, prm.threads,
        [&](std::size_t r) {
            const std::size_t k = st.exchange.rung_of(r);
            st.samplers[r].run_at(ladder.point(k), res.dt[k], prm.steps_per_round);
        },
        [&](std::size_t r) { return sealed_bytes("exchange replica", [&](ArchiveWriter& a) { st.samplers[r].save(a); }); },
        [&](std::size_t r, const std::string& b) {
            read_sealed(b, "exchange replica", [&](ArchiveReader& a) { st.samplers[r].load(a); });
        });
    res.md_seconds += seconds_since(t0);
    res.atom_steps += double(st.samplers[0].particles().size()) * double(prm.steps_per_round) * double(R);
    t0 = clock_type::now();
    std::vector<double> Ta_before;
    for (std::size_t r = 0; r < R; ++r) Ta_before.push_back(ladder.point(st.exchange.rung_of(r)).T_aux);
    st.exchange.exchange(st.energies(false), st.energies(true));
    for (std::size_t r = 0; r < R; ++r) {  // velocities to the new rung's T_aux (once per replica)
        const double Ta = ladder.point(st.exchange.rung_of(r)).T_aux;
        if (Ta != Ta_before[r]) st.samplers[r].scale_velocities(std::sqrt(Ta / Ta_before[r]));
    }
    ++st.round;
    res.exchange_seconds += seconds_since(t0);
}

/// A sample of every rung; the bottom rungs assigned to states, every top_quench_every-th sample the top
/// rungs quenched to their basins (polish and quench on threads, catalogue lookups in column order).
void take_sample(ExchangeState& st, const Particles& like, long sample, std::vector<PolishedSample>& polished) {
    const ExchangeParams& prm = st.prm;
    const ExchangeLadder& ladder = prm.ladder;
    ExchangeResult& res = st.res;
    auto t0 = clock_type::now();
    for (std::size_t k = 0; k < ladder.rungs(); ++k) {
        const std::size_t r = st.exchange.replica_at(k);
        res.series[k].E.push_back(st.samplers[r].totals().energy);
        res.series[k].E_jammed.push_back(st.samplers[r].totals().jammed_energy);
        res.series[k].replica.push_back(static_cast<std::int32_t>(r));
    }
    res.exchange_seconds += seconds_since(t0);
    t0 = clock_type::now();
    const std::size_t cols = ladder.columns();
    auto at_row = [&](std::size_t m, std::size_t row) -> const Particles& {
        return st.samplers[st.exchange.replica_at(ladder.rung(m, row))].particles();
    };
    run_parallel(cols, prm.threads, [&](std::size_t m) { polished[m] = polish_sample(at_row(m, 0), st.box, st.law, prm); });
    for (std::size_t m = 0; m < cols; ++m) res.visits[m].push_back(st.assigner.assign(polished[m], like.radius, like.species));
    if (prm.top_quench_every > 0 && sample % prm.top_quench_every == 0) {
        const std::size_t top = ladder.rows() - 1;
        run_parallel(cols, prm.threads,
                     [&](std::size_t m) { polished[m] = quench_sample(at_row(m, top), st.box, st.law, prm); });
        for (std::size_t m = 0; m < cols; ++m) {
            res.top_basins[m].push_back(st.top_assigner.assign(polished[m], like.radius, like.species));
            res.top_replicas[m].push_back(static_cast<std::int32_t>(st.exchange.replica_at(ladder.rung(m, top))));
        }
    }
    res.assign_seconds += seconds_since(t0);
}

/// Where the exchange checkpoints: DIR/checkpoint/exchange.ckpt, the fingerprint first.
struct ExchangeCheckpoint {
    const CheckpointOptions* opt = nullptr;
    std::filesystem::path path;
    explicit ExchangeCheckpoint(const CheckpointOptions* o) : opt(o) {
        if (o && o->enabled()) path = o->dir / "exchange.ckpt";
    }
    void save(const ExchangeState& st) const {
        if (path.empty()) return;
        ArchiveWriter a(job_checkpoint_kind);
        a.put(opt->fingerprint);
        st.save(a);
        a.save(path);
    }
    /// Resume into `st` if the run resumes and the archive exists; true if it did.
    bool load(ExchangeState& st, const Particles& like) const {
        if (path.empty() || !opt->resume || !std::filesystem::exists(path)) return false;
        ArchiveReader a(path, job_checkpoint_kind);
        if (a.get_string() != opt->fingerprint)
            throw InputError(fmt::format("checkpoint '{}' was written by another scene (or other --set/--seed "
                                         "options); resume with the scene and options that started the run",
                                         path.string()));
        st.load(a, like);
        if (!a.at_end()) throw InputError(fmt::format("checkpoint '{}': unexpected data at the end", path.string()));
        return true;
    }
    bool stop_requested() const { return opt && opt->stop && opt->stop->load(); }
    [[noreturn]] void interrupt(const ExchangeState& st) const {
        save(st);
        throw Interrupted(path.empty() ? std::string("stopped (no checkpoint directory)")
                                       : fmt::format("stopped; checkpoint in '{}'", opt->dir.string()));
    }
};

/// The result of the rounds run so far: the series with the catalogues, pair statistics and round trips.
ExchangeResult finished(const ExchangeState& st, clock_type::time_point t_start) {
    ExchangeResult res = st.res;
    res.rounds_done = st.round;
    res.states = st.assigner.states();
    res.top_states = st.top_assigner.states();
    res.pairs = st.exchange.pairs();
    res.round_trips = st.exchange.round_trips();
    res.first_top_round = st.exchange.first_top_rounds();
    res.wall_seconds = seconds_since(t_start);
    return res;
}

}  // namespace

ExchangeResult run_exchange(const ExchangeParams& prm, const std::vector<Particles>& starts, const PeriodicBox& box,
                            const HertzNormal& law, const std::function<void(long, long)>& progress,
                            const CheckpointOptions* checkpoint,
                            const std::function<long(const ExchangeResult&)>& more_rounds) {
    const auto t_start = clock_type::now();
    check(prm, starts.size());
    const ExchangeLadder& ladder = prm.ladder;
    const std::size_t R = ladder.rungs(), cols = ladder.columns();
    ExchangeState st(prm, box, law);
    ExchangeResult& res = st.res;
    res.params = prm;
    res.L = box.lengths().x();
    res.series.resize(R);
    res.visits.resize(cols);
    res.top_basins.resize(cols);
    res.top_replicas.resize(cols);
    res.dt = rung_time_steps(prm, starts[0], box, law);
    const SamplerParams sp = sampler_params(prm);
    for (std::size_t r = 0; r < R; ++r) {
        st.samplers.emplace_back(starts[r % starts.size()], box, law, prm.c, prm.skin, sp, replica_seed(prm.seed, r));
        st.samplers.back().thermalize(ladder.point(r).T_aux);
    }
    st.total = prm.equilibration_rounds + prm.rounds;
    const ExchangeCheckpoint ck(checkpoint);
    if (ck.load(st, starts[0])) res.rounds_resumed = st.round;

    auto last_checkpoint = clock_type::now();
    std::vector<PolishedSample> polished(cols);
    for (;;) {
        while (st.round < st.total) {
            if (any_rank(ck.stop_requested())) agreed([&] { ck.interrupt(st); });  // every rank, the same round
            advance_round(st);
            const long production = st.round - prm.equilibration_rounds;
            if (production > 0 && production % prm.sample_every == 0)
                take_sample(st, starts[0], production / prm.sample_every, polished);
            if (progress) progress(st.round, st.total);
            if (!ck.path.empty() && checkpoint->interval_seconds > 0 &&
                seconds_since(last_checkpoint) >= checkpoint->interval_seconds) {
                ck.save(st);
                last_checkpoint = clock_type::now();
            }
        }
        // The rounds so far, looked at: more of them (within the budget), or the end. The look sees the
        // same samples on every rank and after a resume, so it decides alike.
        if (!more_rounds || st.total >= st.budget()) break;
        const long more = std::min(more_rounds(finished(st, t_start)), st.budget() - st.total);
        if (more <= 0) break;
        st.total += more;
        ++res.extension_blocks;
        ck.save(st);
    }
    ck.save(st);
    return finished(st, t_start);
}

}  // namespace edwards
