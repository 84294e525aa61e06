// The shear protocol's checkpoints (internal to src/protocol): one archive per job (JobCheckpoint) with
// its finished record, its run between two samples, or its pre-shear's volume fraction.
#pragma once
#include <functional>
#include <string>

#include "JobCheckpoint.hpp"
#include "ShearJobs.hpp"

namespace edwards::shear_jobs {

/// What a shear archive holds after the fingerprint, written and read through JobCheckpoint (as its
/// "sampler"; the series JobCheckpoint appends stays empty): a tag, then the tag's records.
struct ShearArchived {
    std::function<void(ArchiveWriter&)> write;
    std::function<void(ArchiveReader&)> read;
    void save(ArchiveWriter& a) const { write(a); }
    void load(ArchiveReader& a) { read(a); }
};

/// The tag of the next record, which must be `expected` (InputError naming the file otherwise).
void expect_tag(ArchiveReader& a, const std::string& expected);

/// Job j's checkpoint name (`prefix`: the shear_states state's, or empty).
std::string job_checkpoint_name(const std::string& prefix, const Job& j);
/// Whether the run resumes and DIR/name.ckpt exists (the job will be loaded, not run).
bool will_load(const CheckpointOptions* ck, const std::string& name);

/// The job's archive, if the run resumes and has one: its finished record (into j.rec) or its run
/// between two samples (into j.run, built for `sc`). False when there is none.
bool load_job(const JobCheckpoint& c, const ShearConfig& sc, Job& j);
/// The finished record (the job is not run again).
void save_record(const JobCheckpoint& c, const ShearRecord& r);
/// The run between two samples (ShearRun::save).
void save_run(const JobCheckpoint& c, const ShearRun& run);
/// The stop request: the run saved, then Interrupted.
[[noreturn]] void interrupt_run(const JobCheckpoint& c, const ShearRun& run);

/// The volume fraction a job's pre-shear reached (common_phi), if the run resumes and has it.
bool load_phi(const JobCheckpoint& c, double& phi);
void save_phi(const JobCheckpoint& c, double phi);

}  // namespace edwards::shear_jobs
