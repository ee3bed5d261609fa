#include "coding/grouping_encoder.h"

#include "bitstream/section_encoder.h"
#include "coding/grouping_shared.h"
#include "entropy/range_encoder.h"

namespace morphpack {

std::vector<uint8_t> EncodeGrouping(const DecimationResult& dec, uint32_t n) {
  std::vector<uint8_t> payload;
  RangeEncoder enc(&payload);
  BitModel models[kGroupingContexts];
  for (uint32_t s = 0; s < n; ++s) {
    for (const auto& d : dec.decisions[s]) enc.Encode(&models[d.first], d.second);
  }
  enc.Finish();
  return FrameSection(kSectionGrouping, 0, payload);
}

}  // namespace morphpack
