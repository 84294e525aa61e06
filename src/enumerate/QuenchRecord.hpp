// One quench of the enumeration (internal to src/enumerate): its FIRE/Newton report, the analysis of
// the state it reached and the state itself, and its bytes between ranks, bitwise.
#pragma once
#include <string>

#include "edwards/core/Particles.hpp"
#include "edwards/enumerate/QuenchResult.hpp"
#include "edwards/enumerate/StateAnalysis.hpp"

namespace edwards {

struct QuenchRecord {
    QuenchResult quench;
    StateAnalysis analysis;
    Particles p;
};

/// Every field of `r` as sealed bytes (Archive.hpp), read back by quench_record_from_bytes.
std::string quench_record_bytes(const QuenchRecord& r);
/// The record of quench_record_bytes; InputError for damaged bytes or bytes of another kind.
QuenchRecord quench_record_from_bytes(const std::string& bytes);

}  // namespace edwards
