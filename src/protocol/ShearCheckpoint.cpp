// The shear protocol's job checkpoints (see ShearCheckpoint.hpp).
#include "ShearCheckpoint.hpp"

#include <memory>
#include <vector>

#include <fmt/format.h>

#include "ShearRecordArchive.hpp"

namespace edwards::shear_jobs {

namespace {

const std::vector<SamplerSample> no_series;

}  // namespace

void expect_tag(ArchiveReader& a, const std::string& expected) {
    const std::string tag = a.get_string();
    if (tag != expected)
        throw InputError(fmt::format("checkpoint '{}': a '{}' record where a '{}' one was expected", a.path().string(),
                                     tag, expected));
}

std::string job_checkpoint_name(const std::string& prefix, const Job& j) {
    return fmt::format("{}shear_{}_I{}_r{}", prefix, j.model, j.I, j.replica);
}

bool will_load(const CheckpointOptions* ck, const std::string& name) {
    return ck && ck->enabled() && ck->resume && std::filesystem::exists(ck->dir / (name + ".ckpt"));
}

bool load_job(const JobCheckpoint& c, const ShearConfig& sc, Job& j) {
    std::vector<SamplerSample> series;
    ShearArchived in{nullptr, [&](ArchiveReader& a) {
                         const std::string tag = a.get_string();
                         if (tag == "shear-record") {
                             load_shear_record(a, j.rec);
                         } else if (tag == "shear-run") {
                             j.run = std::make_unique<ShearRun>(sc, a);
                         } else {
                             throw InputError(fmt::format("checkpoint '{}': a '{}' record where a shear job was expected",
                                                          a.path().string(), tag));
                         }
                     }};
    return c.load(in, series);
}

void save_record(const JobCheckpoint& c, const ShearRecord& r) {
    c.save(ShearArchived{[&](ArchiveWriter& a) {
                             a.put(std::string("shear-record"));
                             save_shear_record(a, r);
                         },
                         nullptr},
           no_series);
}

namespace {
/// The run between two samples, tagged (read back by load_job).
ShearArchived run_archive(const ShearRun& run) {
    return {[&run](ArchiveWriter& a) {
                a.put(std::string("shear-run"));
                run.save(a);
            },
            nullptr};
}
}  // namespace

void save_run(const JobCheckpoint& c, const ShearRun& run) { c.save(run_archive(run), no_series); }

void interrupt_run(const JobCheckpoint& c, const ShearRun& run) { c.interrupt(run_archive(run), no_series); }

bool load_phi(const JobCheckpoint& c, double& phi) {
    std::vector<SamplerSample> series;
    ShearArchived in{nullptr, [&](ArchiveReader& a) {
                         expect_tag(a, "shear-preshear-phi");
                         phi = a.get_double();
                     }};
    return c.load(in, series);
}

void save_phi(const JobCheckpoint& c, double phi) {
    c.save(ShearArchived{[&](ArchiveWriter& a) {
                             a.put(std::string("shear-preshear-phi"));
                             a.put(phi);
                         },
                         nullptr},
           no_series);
}

}  // namespace edwards::shear_jobs
