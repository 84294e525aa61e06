// A shear run's record as bytes, bitwise (internal to src/protocol): sent from the rank that ran it, and
// kept in the shear checkpoints.
#pragma once
#include <string>

#include "edwards/io/Archive.hpp"
#include "edwards/protocol/Shear.hpp"

namespace edwards {

std::string shear_record_bytes(const ShearRecord& r);
ShearRecord shear_record_from_bytes(const std::string& bytes);
/// Every field of `r` into `a` (as in shear_record_bytes), and back.
void save_shear_record(ArchiveWriter& a, const ShearRecord& r);
void load_shear_record(ArchiveReader& a, ShearRecord& r);

}  // namespace edwards
