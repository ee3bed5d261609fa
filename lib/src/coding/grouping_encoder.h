// The GROUPING section, encoder half (spec A.6.4): the decimation's decisions, one bit per
// removable vertex of every step, range coded; what grouping_decoder.h replays.
#pragma once

#include <cstdint>
#include <vector>

#include "decimation/decimation_encoder.h"

namespace morphpack {

// The framed GROUPING section of the first n steps of `dec`.
std::vector<uint8_t> EncodeGrouping(const DecimationResult& dec, uint32_t n);

}  // namespace morphpack
