// The COARSE section, decoder half (spec A.7, A.8): the coefficients of the coarsest mesh's
// vertices, each its parallelogram prediction plus a coded residual.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "coding/coefficient_model.h"
#include "decimation/coarse_traversal.h"

namespace morphpack {

// Decodes the payload over `order` into the rows of q and res (V x K each, zero on entry) of
// the coarse vertices, with `model` (fresh, from CoefficientClasses). Returns 0 or a negative
// mpk_result, with *message naming the section, the cause and the vertex.
int DecodeCoarse(const uint8_t* payload, size_t size, bool static_tables, const CoarseOrder& order, uint32_t K,
                 CoefficientModel* model, int32_t* q, int32_t* res, std::string* message);

}  // namespace morphpack
