// The GROUPING section's context model (spec A.6.4), shared by grouping_encoder.h and
// grouping_decoder.h.
#pragma once

#include <cstddef>
#include <cstdint>

namespace morphpack {

// Grouping coding context of an eligible vertex at a step (spec A.6.4).
inline int GroupingContext(uint32_t step, size_t cycle_size) {
  uint32_t s = step - 1 < 3 ? step - 1 : 3;
  size_t d = cycle_size - 3 < 3 ? cycle_size - 3 : 3;
  return int(s * 4 + d);
}
constexpr int kGroupingContexts = 16;

}  // namespace morphpack
