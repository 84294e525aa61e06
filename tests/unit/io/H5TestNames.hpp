// The names the H5Output tests share: the writer, the reader, the scratch directory (one place, not two copies).
#pragma once
#include <filesystem>
#include <vector>

#include "H5Reader.hpp"
#include "edwards/io/H5Output.hpp"
#include "support/ScratchDir.hpp"

namespace fs = std::filesystem;
using edwards::H5Output;
using edwards::Mat3;
using edwards::Vec3;

using edwards::test::H5Reader;
using edwards::test::ScratchDir;
using edwards::test::entries;
using Shape = std::vector<hsize_t>;
