// The jobs of the shear protocol (internal to src/protocol): one (model, rate, replica) each, the
// estimators over a (model, rate)'s replicas, and the measurement to a target error (ShearTargetLoop.cpp).
#pragma once
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "edwards/analysis/Response.hpp"
#include "edwards/protocol/Checkpoint.hpp"
#include "edwards/protocol/Shear.hpp"
#include "edwards/protocol/ShearProtocol.hpp"
#include "edwards/protocol/ShearTarget.hpp"

namespace edwards::shear_jobs {

struct Job {
    std::string model;
    double I = 0;
    int replica = 0;
    ShearRecord rec;          ///< once its measurement is over
    double preshear_phi = 0;  ///< the volume fraction its pre-shear reached (common_phi)
    std::unique_ptr<ShearRun> run;  ///< while it may still be extended (ShearScene::target)
    const ShearRecord& record() const { return run ? run->record() : rec; }
};

/// The shear rate of inertial number I: I sqrt(P_I) with d = rho = 1, P_I the reduced
/// ShearScene::rate_pressure_Pa, or the shear's pressure P without one.
double shear_rate_of(const ShearScene& cfg, double I, double P);

/// Every (model, rate, replica) job sheared, on cfg.threads. With common_phi every job's pre-shear
/// runs alone first (the stage its full run repeats bitwise), and every job of a (model, rate) then
/// shears at the mean volume fraction of its group. With a target (ShearScene::target) each job keeps
/// its ShearRun for the extensions. With checkpoints (`ck` enabled) every job and pre-shear is
/// resumed or checkpointed (ShearCheckpoint.hpp), under names starting with `prefix`.
std::vector<Job> run_jobs(const ShearScene& cfg, bool common_phi, bool quiet, const CheckpointOptions* ck,
                          const std::string& prefix);

/// The jobs of one (model, rate).
std::vector<const Job*> group(const std::vector<Job>& jobs, const std::string& model, double I);
/// Whether tracer `id` of `r` is forced like the first set (those make the overall estimate).
bool is_forced_like_first(const ShearScene& cfg, double P, const ShearRecord& r, std::size_t id);
/// The overall response estimate of one (model, rate), its T_eff and T_eff_err: the estimate the
/// summary reports. `max_lag` [samples]: the fit's largest lag (0: the estimator's default).
ResponseEstimate overall_estimate(const ShearScene& cfg, double P, const std::vector<const Job*>& js,
                                  std::size_t max_lag);
/// One series per replica of the jobs, in replica order (for replica_blocking).
std::vector<std::vector<double>> per_replica(const std::vector<const Job*>& js, std::vector<double> ShearRecord::*series);
/// One series of every replica, pooled in replica order.
std::vector<double> pooled(const std::vector<const Job*>& js, std::vector<double> ShearRecord::*series);

/// ShearScene::target: every (model, rate) extended block by block (all open groups' replicas in
/// parallel, on cfg.threads) until its targets are met or its budget runs out; then each job's record
/// is moved out of its run. The outcomes (cost, strain, blocks, why it stopped, the pinned lag) by
/// (model, rate); their errors are filled from the summary's estimates (with_errors).
/// With checkpoints, every run is checkpointed after each block (and within it, as run_jobs does),
/// and the loop's own state (each group's blocks and outcome so far, the block in progress) before
/// each block, so that a resume continues the loop where it stopped.
std::map<std::pair<std::string, double>, ShearTargetOutcome> extend_to_target(const ShearScene& cfg, double P,
                                                                             std::vector<Job>& jobs, bool quiet,
                                                                             const CheckpointOptions* ck,
                                                                             const std::string& prefix);

}  // namespace edwards::shear_jobs
