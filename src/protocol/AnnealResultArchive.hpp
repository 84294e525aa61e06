// An anneal job's result as bytes, bitwise (internal to src/protocol): sent from the rank that ran it.
#pragma once
#include <string>

#include "edwards/box/PeriodicBox.hpp"
#include "edwards/protocol/Anneal.hpp"
#include "edwards/sampler/EdwardsSampler.hpp"

namespace edwards {

/// A replica's trunk: its series, end positions and wall time, and the sampler at the trunk's end
/// (where every branch starts).
std::string anneal_trunk_bytes(const AnnealReplicaResult& rr, const EdwardsSampler<PeriodicBox>& s);
/// Restores what anneal_trunk_bytes wrote into `rr` and into `s` (built as the job builds it).
void read_anneal_trunk(const std::string& bytes, AnnealReplicaResult& rr, EdwardsSampler<PeriodicBox>& s);

std::string anneal_branch_bytes(const AnnealBranchResult& br);
AnnealBranchResult anneal_branch_from_bytes(const std::string& bytes);

}  // namespace edwards
