// The BASIS section's payload, encoder half (spec A.5, A.16.4): what basis_decoder.h reads.
#pragma once

#include <cstdint>
#include <vector>

#include "coding/basis_shared.h"

namespace morphpack {

// static_tables: the values part is coded as spec A.16 (bitstream 1.2, HEADER flag bit 1)
// instead of with the range coder of A.4; the same contexts either way (A.5.2).
std::vector<uint8_t> EncodeBasisPayload(const QuantizedBasis& basis, bool static_tables = false);

// Chooses the predictor order with the smallest sum of absolute residuals (encoder side).
uint8_t ChooseBasisOrder(const int32_t* values, uint32_t frame_count);

}  // namespace morphpack
