#include "coding/coarse_decoder.h"

#include <vector>

#include "bitstream/format.h"
#include "coding/residual_reader.h"
#include "prediction/coarse_prediction.h"

namespace morphpack {

int DecodeCoarse(const uint8_t* payload, size_t size, bool static_tables, const CoarseOrder& order, uint32_t K,
                 CoefficientModel* model, int32_t* q, int32_t* res, std::string* message) {
  ResidualReader reader(static_tables, payload, size);
  std::string why;
  if (const int e = reader.Init(&why)) {
    *message = "COARSE: " + why;
    return e;
  }
  std::vector<int64_t> pred(K);
  std::vector<const int32_t*> refs;
  for (const CoarseStep& step : order.steps) {
    const uint32_t* ref_ids = order.Refs(step);
    PredictCoarse(step, ref_ids, q, K, pred.data());
    CoarseRefs(step, ref_ids, res, K, &refs);
    int32_t* r = res + size_t(step.vertex) * K;
    if (!reader.Read(model, kResidualCoarse, r, refs.data(), int(refs.size()))) {
      const int e = reader.Error(&why);
      *message = "COARSE: " + why + " at vertex " + std::to_string(step.vertex);
      return e;
    }
    int32_t* out = q + size_t(step.vertex) * K;
    for (uint32_t k = 0; k < K; ++k) {
      int64_t v = pred[k] + r[k];
      if (v > kMaxQuantized || v < -kMaxQuantized) {
        *message = "COARSE: coefficient out of range at vertex " + std::to_string(step.vertex);
        return MPK_ERROR_CORRUPT;
      }
      out[k] = int32_t(v);
    }
  }
  if (const int e = reader.Finish(&why)) {
    *message = "COARSE: " + why;
    return e;
  }
  return MPK_OK;
}

}  // namespace morphpack
