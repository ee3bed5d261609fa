// A LEVEL section, encoder half (spec A.8): the residuals of the vertices one decimation step
// removed against their corrected neighbourhood averages; what level_decoder.h reads.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "coding/coefficient_model.h"
#include "coding/residual_quantizer.h"
#include "decimation/decimation_mesh.h"
#include "prediction/level_prediction.h"

namespace morphpack {

// The framed LEVEL section that refines `step` (its records in `rec`; `coarser` the adjacency
// of the mesh after `step` decimation steps). Each correction strength 0..kMaxLevelAlpha is
// tried and the smallest section kept (spec A.8.3); q, res (V x K) and *model are left as
// that try left them. histogram, when not null, counts every residual kept.
std::vector<uint8_t> EncodeLevel(uint32_t step, const LevelRecord& rec, const Adjacency& coarser, uint32_t V, uint32_t K,
                                 bool static_tables, ResidualQuantizer* quant, CoefficientModel* model, int32_t* q,
                                 int32_t* res, std::map<int32_t, uint64_t>* histogram);

}  // namespace morphpack
