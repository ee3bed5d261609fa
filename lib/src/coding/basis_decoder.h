// The BASIS section's payload, decoder half (spec A.5, A.16.4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "coding/basis_shared.h"

namespace morphpack {

// static_tables: the values part is coded as spec A.16 (bitstream 1.2, HEADER flag bit 1)
// instead of with the range coder of A.4; the same contexts either way (A.5.2).
// Returns 0 or a negative mpk_result; basis->frame_count and basis_count must be set.
int DecodeBasisPayload(const uint8_t* data, size_t size, QuantizedBasis* basis, std::string* message,
                       bool static_tables = false);

}  // namespace morphpack
