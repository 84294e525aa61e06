// A protocol job's checkpoint (internal to src/protocol): the scene fingerprint, the sampler with its
// path cursor, and the series so far, in one atomic archive per job.
#pragma once
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "edwards/sampler/SamplerTypes.hpp"
#include "edwards/sampler/Schedule.hpp"

namespace edwards {

/// The sampler's series, bitwise (every field of every sample).
void save_series(ArchiveWriter& a, const std::vector<SamplerSample>& v);
std::vector<SamplerSample> load_series(ArchiveReader& a);

/// One job's checkpoint: the scene fingerprint, the sampler (with its cursor) and the series so far.
class JobCheckpoint {
public:
    JobCheckpoint(const CheckpointOptions* opt, std::string name) : m_opt(opt), m_name(std::move(name)) {
        if (enabled()) m_path = opt->dir / (m_name + ".ckpt");
    }
    bool enabled() const { return m_opt && m_opt->enabled(); }
    /// Resume from the archive if the run resumes and the job has one.
    template <class Sampler>
    bool load(Sampler& s, std::vector<SamplerSample>& series) const {
        if (!enabled() || !m_opt->resume || !std::filesystem::exists(m_path)) return false;
        try {
            ArchiveReader a(m_path, job_checkpoint_kind);
            if (a.get_string() != m_opt->fingerprint)
                throw WrongScene(fmt::format(
                    "checkpoint '{}' was written by another scene (or other --set/--seed options); resume "
                    "with the scene and options that started the run",
                    m_path.string()));
            s.load(a);  // range-checked against the system: InputError names the record
            series = load_series(a);
            if (!a.at_end())
                throw InputError(fmt::format("checkpoint '{}': unexpected data after the series", m_path.string()));
        } catch (const WrongScene&) {
            throw;
        } catch (const InputError& damaged) {
            throw InputError(damaged_checkpoint_message(m_path, damaged.what(), m_opt->fingerprint));
        }
        return true;
    }
    template <class Sampler>
    void save(const Sampler& s, const std::vector<SamplerSample>& series) const {
        if (!enabled()) return;
        auto write = [&](ArchiveWriter& a) {
            a.put(m_opt->fingerprint);
            s.save(a);
            save_series(a, series);
        };
        ArchiveWriter sizing = ArchiveWriter::sizing(job_checkpoint_kind);
        write(sizing);  // the size first, so that the archive's buffer is allocated once
        ArchiveWriter a(job_checkpoint_kind);
        a.reserve(sizing.size());
        write(a);
        keep_previous_file(m_path, previous_checkpoint(m_path));  // a damaged NAME.ckpt has a fallback
        a.save(m_path);
    }
    RunControl control(const std::function<void()>& save_now) const {
        RunControl c;
        if (!m_opt) return c;
        c.stop = m_opt->stop;
        if (enabled()) {
            c.checkpoint = save_now;
            c.checkpoint_seconds = m_opt->interval_seconds;
        }
        return c;
    }
    /// The stop request is set: checkpoint and throw Interrupted.
    template <class Sampler>
    [[noreturn]] void interrupt(const Sampler& s, const std::vector<SamplerSample>& series) const {
        save(s, series);
        throw Interrupted(enabled() ? fmt::format("stopped; checkpoint in '{}'", m_opt->dir.string())
                                    : std::string("stopped (no checkpoint directory)"));
    }
    bool stop_requested() const { return m_opt && m_opt->stop && m_opt->stop->load(); }

    /// The whole job: resume from the archive, or (no archive) call `fresh()` and start the path;
    /// run `path` to its end with periodic checkpoints, reporting steps to `progress`; save the end
    /// state. A stop request checkpoints and throws Interrupted.
    template <class Sampler, class Fresh>
    void run_path(Sampler& s, const Schedule& path, std::vector<SamplerSample>& series,
                  const std::function<void(long)>& progress, Fresh&& fresh) const {
        if (!load(s, series)) {
            if (stop_requested()) throw Interrupted("stopped before a job started");
            fresh();
            s.start_path();
        }
        progress(s.cursor().step);
        bool done = false;
        try {
            done = s.advance(path, series, progress, control([&] { save(s, series); }));
        } catch (const PhysicsError& e) {  // say where on the path (the state is not saved: it is bad)
            const long k = s.cursor().step;
            const TemperaturePoint at = path.value(std::min(k, path.total_steps() - 1));
            throw PhysicsError(fmt::format(
                "anneal job '{}', in step {} of {} (T* = {:.4g}, T_aux = {:.4g} G d^3){}: {}", m_name, k + 1,
                path.total_steps(), at.T_star, at.T_aux,
                enabled() ? "; the job's last good checkpoint, if any, is kept" : "", e.what()));
        }
        if (!done) interrupt(s, series);
        save(s, series);
    }

private:
    /// A checkpoint of another scene: refused as such, not as damage (its previous one is no better).
    struct WrongScene : InputError {
        using InputError::InputError;
    };

    const CheckpointOptions* m_opt;
    std::string m_name;
    std::filesystem::path m_path;
};


}  // namespace edwards
