// A damaged job checkpoint is refused naming its previous archive (NAME.ckpt.prev) when that one is good.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/io/AtomicFile.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
/// A job checkpoint of the run `fingerprint` holding one extra record `payload`.
void write_job_checkpoint(const fs::path& p, const std::string& fingerprint, double payload) {
    ArchiveWriter a(job_checkpoint_kind);
    a.put(fingerprint);
    a.put(payload);
    a.save(p);
}

/// A second save as JobCheckpoint::save does it: the archive in place becomes the previous one.
void save_again(const fs::path& p, const std::string& fingerprint) {
    keep_previous_file(p, previous_checkpoint(p));
    write_job_checkpoint(p, fingerprint, 2.0);
}

/// Flip one bit in the middle of `p` (in place, as a bad disk would).
void flip_a_bit(const fs::path& p) {
    std::string bytes = test::slurp(p);
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x04);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

/// The message check_checkpoint_dir refuses `dir` with ("" if it accepts it).
std::string refusal(const fs::path& dir, const nlohmann::json& fp) {
    try {
        check_checkpoint_dir(dir, fp);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST_CASE("A damaged job checkpoint is refused naming its previous one when that passes its checks") {
    test::ScratchDir tmp("ckpt_prev");
    const nlohmann::json fp = checkpoint_fingerprint({{"seed", 3}});
    write_file_atomic(tmp.path / "scene.json", fp.dump(2));
    const fs::path ck = tmp.path / "trunk_r0.ckpt", prev = previous_checkpoint(ck);
    CHECK(prev == tmp.path / "trunk_r0.ckpt.prev");

    write_job_checkpoint(ck, fp.dump(), 1.0);
    CHECK(refusal(tmp.path, fp).empty());

    SECTION("no previous checkpoint: the refusal says so") {
        flip_a_bit(ck);
        const std::string why = refusal(tmp.path, fp);
        CHECK_THAT(why, Contains("trunk_r0.ckpt': damaged") && Contains("no previous checkpoint") &&
                            Contains("'trunk_r0.ckpt.prev' is absent"));
    }
    SECTION("a good previous checkpoint: named, with the command that resumes from it") {
        save_again(ck, fp.dump());
        CHECK(refusal(tmp.path, fp).empty());  // a .prev is not itself a checkpoint to check
        flip_a_bit(ck);
        const std::string why = refusal(tmp.path, fp);
        CHECK_THAT(why, Contains("trunk_r0.ckpt': damaged") && Contains("passes its checksum") &&
                            Contains("mv '" + prev.string() + "' '" + ck.string() + "'"));
        fs::rename(prev, ck);  // as told: the directory is accepted again
        CHECK(refusal(tmp.path, fp).empty());
    }
    SECTION("a damaged previous checkpoint is not offered") {
        save_again(ck, fp.dump());
        flip_a_bit(prev);
        flip_a_bit(ck);
        const std::string why = refusal(tmp.path, fp);
        CHECK_THAT(why, Contains("damaged too") && Contains("trunk_r0.ckpt.prev': damaged"));
        CHECK_THAT(why, !Contains("mv '"));
    }
    SECTION("a previous checkpoint of another run is not offered") {
        write_job_checkpoint(prev, checkpoint_fingerprint({{"seed", 4}}).dump(), 1.0);
        flip_a_bit(ck);
        const std::string why = refusal(tmp.path, fp);
        CHECK_THAT(why, Contains("belongs to another scene or build") && !Contains("mv '"));
    }
    SECTION("a truncated checkpoint is damage too") {
        save_again(ck, fp.dump());
        const std::string bytes = test::slurp(ck);
        std::ofstream(ck, std::ios::binary | std::ios::trunc) << bytes.substr(0, bytes.size() - 3);
        CHECK_THAT(refusal(tmp.path, fp), Contains("truncated") && Contains("passes its checksum"));
    }
}
