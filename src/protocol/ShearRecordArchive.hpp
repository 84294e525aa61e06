// A shear run's record as bytes, bitwise (internal to src/protocol): sent from the rank that ran it.
#pragma once
#include <string>

#include "edwards/protocol/Shear.hpp"

namespace edwards {

std::string shear_record_bytes(const ShearRecord& r);
ShearRecord shear_record_from_bytes(const std::string& bytes);

}  // namespace edwards
