// The COARSE section, encoder half (spec A.7, A.8): the coarse vertices' residuals against
// their parallelogram predictions, in traversal order; what coarse_decoder.h reads.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "coding/coefficient_model.h"
#include "coding/residual_quantizer.h"
#include "decimation/coarse_traversal.h"

namespace morphpack {

// The framed COARSE section. Quantizes and codes every vertex of `order` through `quant`
// (which writes q, V x K) with `model`, writing their residuals to res (V x K). With static
// tables (A.16) the values the adaptive model codes are coded again as static tables.
// histogram, when not null, counts every residual.
std::vector<uint8_t> EncodeCoarse(const CoarseOrder& order, uint32_t K, bool static_tables, ResidualQuantizer* quant,
                                  CoefficientModel* model, const int32_t* q, int32_t* res,
                                  std::map<int32_t, uint64_t>* histogram);

}  // namespace morphpack
