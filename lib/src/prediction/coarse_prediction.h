// Parallelogram prediction over the coarse mesh (paper equation 1, spec A.7.2), shared by
// encoder and decoder; the order and references come from decimation/coarse_traversal.h.
#pragma once

#include <cstdint>
#include <vector>

#include "decimation/coarse_traversal.h"

namespace morphpack {

// Prediction of a coarse vertex's K quantized coefficients from already decoded vertices
// (spec A.7.2), written to out. q is the V x K matrix, vertex-major.
void PredictCoarse(const CoarseStep& step, const uint32_t* refs, const int32_t* q, uint32_t K, int64_t* out);
// Residual vectors that give the context of a coarse vertex (its prediction's references).
void CoarseRefs(const CoarseStep& step, const uint32_t* refs, const int32_t* residuals, uint32_t K,
                std::vector<const int32_t*>* out);

}  // namespace morphpack
