// Static-table residual coding, encoder half (spec A.16): what static_decoder.h reads.
#pragma once

#include <cstdint>
#include <vector>

#include "entropy/static_tables.h"

namespace morphpack {

// The payload of A.16.1 for `symbols` in decode order, contexts 0 .. context_count-1.
// Values must satisfy |v| < 2^29.
std::vector<uint8_t> EncodeStatic(const std::vector<StaticSymbol>& symbols, uint32_t context_count);

}  // namespace morphpack
