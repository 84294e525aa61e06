// Checkpoints of a protocol run: settings, the run's fingerprint, the checkpoint directory's checks and lock.
#pragma once
#include <atomic>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace edwards {

/// A protocol stage checkpoints its jobs (one archive per job, written atomically) into `dir`.
/// A run with `resume` continues every job from its archive (a job without one starts afresh);
/// the result is bitwise that of an uninterrupted run. `fingerprint` (checkpoint_fingerprint)
/// is stored in every archive and must match on resume.
struct CheckpointOptions {
    std::filesystem::path dir;       ///< empty: no checkpoints
    double interval_seconds = 300;   ///< wall time between checkpoints of a running job
    bool resume = false;
    const std::atomic<bool>* stop = nullptr;  ///< when set: checkpoint every job and throw Interrupted
    std::string fingerprint;
    bool enabled() const { return !dir.empty(); }
};

/// The archive kind of a protocol job checkpoint (its first record after the kind is the fingerprint).
inline constexpr const char* job_checkpoint_kind = "anneal-job";

/// What a resume must match: the resolved scene without the keys that cannot change results
/// (Scene::results_fingerprint: thread counts, the checkpoint interval, marked where they are
/// read), plus the engine version and git hash (bitwise continuation needs the same arithmetic,
/// so the same build).
nlohmann::json checkpoint_fingerprint(const nlohmann::json& results_fingerprint);

/// The keys where two scene fingerprints differ ("a.b (then, now)"; at most 5 named), for the errors
/// that refuse a resume or a state from another run.
std::string differing_keys(const nlohmann::json& then, const nlohmann::json& now);

/// The previous checkpoint kept beside a job checkpoint: NAME.ckpt.prev (the archive NAME.ckpt held
/// before its last save; see keep_previous_file).
std::filesystem::path previous_checkpoint(const std::filesystem::path& ckpt);

/// The refusal of the damaged job checkpoint `ckpt` (`why`: the reader's message, naming the file and
/// the record). When previous_checkpoint(ckpt) passes its checksum and belongs to this run
/// (`fingerprint`), the message names it and says how to resume from it; otherwise it says why not.
std::string damaged_checkpoint_message(const std::filesystem::path& ckpt, const std::string& why,
                                       const std::string& fingerprint);

/// Before anything runs: DIR/checkpoint/scene.json (written when the run started) must equal
/// `fingerprint`, and every *.ckpt below DIR/checkpoint must be a readable job checkpoint of it.
/// InputError names the file and the differing keys; for a damaged checkpoint, also the previous
/// good one where it exists (damaged_checkpoint_message). verify's evaluation cache
/// (evaluations.json) must be an array of entries a resume can replay (T_star > 0, E_end finite
/// numbers, steps >= 0); InputError names the entry and the key.
void check_checkpoint_dir(const std::filesystem::path& ck_dir, const nlohmann::json& fingerprint);

/// True if `ck_dir` holds at least one job checkpoint (*.ckpt, at any depth) or a verify evaluation cache.
bool has_job_checkpoints(const std::filesystem::path& ck_dir);

/// An exclusive lock on DIR/checkpoint/lock for the life of the object: a second run on the same
/// directory is refused (InputError) instead of both writing it.
class CheckpointLock {
public:
    explicit CheckpointLock(const std::filesystem::path& ck_dir);
    ~CheckpointLock();
    CheckpointLock(const CheckpointLock&) = delete;
    CheckpointLock& operator=(const CheckpointLock&) = delete;

private:
    int m_fd = -1;
};

}  // namespace edwards
