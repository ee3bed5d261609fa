// Writing a file so that a failure never leaves a partial file: the bytes go to PATH.tmp,
// which is renamed over PATH only when complete (README "Bad input": nothing half-written).
#pragma once

#include <string>

#include "morphpack/types.hpp"

namespace morphpack {

Status WriteFileAtomically(const std::string& path, const std::string& data);

}  // namespace morphpack
