// The checkpoint directory of a run: fingerprint, checks before a resume, lock (see Checkpoint.hpp).
#include "edwards/protocol/Checkpoint.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>

#include <fmt/format.h>

#include "edwards/core/Error.hpp"
#include "edwards/core/Version.hpp"
#include "edwards/io/Archive.hpp"

namespace edwards {

nlohmann::json checkpoint_fingerprint(const nlohmann::json& results_fingerprint) {
    return {{"scene", results_fingerprint}, {"engine", {{"version", version}, {"git_hash", git_hash}}}};
}

std::string differing_keys(const nlohmann::json& then, const nlohmann::json& now) {
    const nlohmann::json a = then.flatten(), b = now.flatten();
    std::string keys;
    int shown = 0;
    auto add = [&](const std::string& k) {
        std::string key = k.substr(1);
        std::replace(key.begin(), key.end(), '/', '.');
        if (a.contains(k) && b.contains(k))
            key += fmt::format(" ({} then, {} now)", a.at(k).dump(), b.at(k).dump());
        if (shown++ < 5) keys += (keys.empty() ? "" : ", ") + key;
    };
    for (auto it = a.begin(); it != a.end(); ++it)
        if (!b.contains(it.key()) || b.at(it.key()) != it.value()) add(it.key());
    for (auto it = b.begin(); it != b.end(); ++it)
        if (!a.contains(it.key())) add(it.key());
    return keys;
}

namespace {

/// verify's evaluation cache (DIR/checkpoint/evaluations.json, written atomically by VerifyProtocol):
/// an array of {T_star > 0, E_end: finite numbers, steps >= 0, packing: object or null}. It carries no
/// checksum, so a flipped digit goes unseen; what is checked is that a resume can read every entry.
void check_evaluation_cache(const std::filesystem::path& file) {
    std::ifstream in(file);
    const nlohmann::json cache = nlohmann::json::parse(in, nullptr, false);
    auto refuse = [&](const std::string& what) {
        throw InputError(fmt::format("--resume: evaluation cache '{}': {}; restore it or start the run afresh "
                                     "with --overwrite (nothing was written)",
                                     file.string(), what));
    };
    if (cache.is_discarded()) refuse("not valid JSON");
    if (!cache.is_array()) refuse("not a JSON array of evaluations");
    for (std::size_t i = 0; i < cache.size(); ++i) {
        const nlohmann::json& e = cache[i];
        const auto number = [&](const nlohmann::json& v) { return v.is_number() && std::isfinite(v.get<double>()); };
        if (!e.is_object()) refuse(fmt::format("evaluation {} is not an object", i));
        if (!e.contains("T_star") || !number(e["T_star"]) || !(e["T_star"].get<double>() > 0))
            refuse(fmt::format("evaluation {}: T_star must be a positive number", i));
        if (!e.contains("E_end") || !e["E_end"].is_array() || e["E_end"].empty() ||
            !std::all_of(e["E_end"].begin(), e["E_end"].end(), number))
            refuse(fmt::format("evaluation {}: E_end must be a non-empty array of finite numbers", i));
        if (!e.contains("steps") || !e["steps"].is_number_integer() || e["steps"].get<std::int64_t>() < 0)
            refuse(fmt::format("evaluation {}: steps must be an integer >= 0", i));
        if (e.contains("packing") && !e["packing"].is_object() && !e["packing"].is_null())
            refuse(fmt::format("evaluation {}: packing must be an object or null", i));
    }
}

}  // namespace

std::filesystem::path previous_checkpoint(const std::filesystem::path& ckpt) {
    return ckpt.string() + ".prev";
}

std::string damaged_checkpoint_message(const std::filesystem::path& ckpt, const std::string& why,
                                       const std::string& fingerprint) {
    const std::filesystem::path prev = previous_checkpoint(ckpt);
    std::string verdict;
    if (!std::filesystem::exists(prev)) {
        verdict = fmt::format("there is no previous checkpoint ('{}' is absent)", prev.filename().string());
    } else {
        try {
            ArchiveReader a(prev, job_checkpoint_kind);
            if (a.get_string() == fingerprint)
                return fmt::format(
                    "--resume: {}. The previous checkpoint of that job, '{}', passes its checksum and belongs "
                    "to this run: to resume from it (the steps since it are recomputed; the results are "
                    "unchanged), replace the damaged one with it, mv '{}' '{}', and resume again (nothing "
                    "was written)",
                    why, prev.string(), prev.string(), ckpt.string());
            verdict = fmt::format("the previous checkpoint '{}' belongs to another scene or build",
                                  prev.filename().string());
        } catch (const InputError& e) {
            verdict = fmt::format("the previous checkpoint is damaged too ({})", e.what());
        }
    }
    return fmt::format("--resume: {}; {}; restore the file or start the run afresh with --overwrite (nothing "
                       "was written)",
                       why, verdict);
}

bool has_job_checkpoints(const std::filesystem::path& ck_dir) {
    if (!std::filesystem::is_directory(ck_dir)) return false;
    for (const auto& e : std::filesystem::recursive_directory_iterator(ck_dir))
        if (e.path().extension() == ".ckpt" || e.path().filename() == "evaluations.json") return true;
    return false;
}

void check_checkpoint_dir(const std::filesystem::path& ck_dir, const nlohmann::json& fingerprint) {
    const std::filesystem::path started = ck_dir / "scene.json";
    std::ifstream in(started);
    if (!in)
        throw InputError(fmt::format("--resume: '{}' is missing: the checkpoint cannot be matched to a scene",
                                     started.string()));
    nlohmann::json then;
    try {
        then = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("--resume: '{}' is not valid JSON: {}", started.string(), e.what()));
    }
    if (then != fingerprint)
        throw InputError(fmt::format(
            "--resume: the scene or engine differs from the one that started the run ('{}'; keys: {}); "
            "resume with the same scene file, --set/--seed options and build (nothing was written)",
            started.string(), differing_keys(then, fingerprint)));
    const std::string expected = fingerprint.dump();
    if (std::filesystem::exists(ck_dir / "evaluations.json")) check_evaluation_cache(ck_dir / "evaluations.json");
    for (const auto& e : std::filesystem::recursive_directory_iterator(ck_dir)) {
        if (e.path().extension() != ".ckpt") continue;
        std::string belongs_to;
        try {
            ArchiveReader a(e.path(), job_checkpoint_kind);
            belongs_to = a.get_string();
        } catch (const InputError& damaged) {
            throw InputError(damaged_checkpoint_message(e.path(), damaged.what(), expected));
        }
        if (belongs_to != expected)
            throw InputError(fmt::format("--resume: checkpoint '{}' belongs to another scene or build than "
                                         "'{}' (nothing was written)",
                                         e.path().string(), started.string()));
    }
}

CheckpointLock::CheckpointLock(const std::filesystem::path& ck_dir) {
    const std::filesystem::path p = ck_dir / "lock";
    m_fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (m_fd < 0) throw InputError(fmt::format("cannot create the lock file '{}'", p.string()));
    if (::flock(m_fd, LOCK_EX | LOCK_NB) != 0) {
        ::close(m_fd);
        m_fd = -1;
        throw InputError(fmt::format("'{}' is locked: another edwards run is using '{}' (nothing was written)",
                                     p.string(), ck_dir.parent_path().string()));
    }
}

CheckpointLock::~CheckpointLock() {
    if (m_fd >= 0) ::close(m_fd);
}

}  // namespace edwards
