// A LEVEL section, decoder half (spec A.8): the coefficients of the vertices one decimation
// step removed, each the (corrected) neighbourhood average of its link plus a coded residual.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "coding/coefficient_model.h"
#include "decimation/decimation_mesh.h"

namespace morphpack {

// Decodes the payload of the LEVEL section that refines `step` (its records in `rec`; `mesh`
// the replayed decimation) into the rows of q and res (V x K) of the vertices it re-inserts,
// with `model`, which carries over from the previous section. On failure those rows are as
// they were on entry (the section leaves the decoder as it was) and the result is a negative
// mpk_result with *message naming the section, the cause and the vertex.
int DecodeLevel(const uint8_t* payload, size_t size, bool static_tables, uint32_t step, const LevelRecord& rec,
                const DecimationMesh& mesh, uint32_t V, uint32_t K, CoefficientModel* model, int32_t* q,
                int32_t* res, std::string* message);

}  // namespace morphpack
