#include "coding/coarse_encoder.h"

#include "bitstream/section_encoder.h"
#include "entropy/range_encoder.h"
#include "entropy/static_encoder.h"
#include "prediction/coarse_prediction.h"

namespace morphpack {

std::vector<uint8_t> EncodeCoarse(const CoarseOrder& order, uint32_t K, bool static_tables, ResidualQuantizer* quant,
                                  CoefficientModel* model, const int32_t* q, int32_t* res,
                                  std::map<int32_t, uint64_t>* histogram) {
  // Static tables (spec A.16): the adaptive model still codes (its costs steer the
  // rate-distortion choices, and the search measures nothing else differently); what it
  // codes is recorded and coded again as the section.
  std::vector<StaticSymbol> recorded;
  std::vector<uint8_t> payload;
  RangeEncoder enc(&payload);
  if (static_tables) model->Record(&recorded);
  std::vector<int64_t> pred(K);
  std::vector<const int32_t*> refs;
  for (const CoarseStep& s : order.steps) {
    const uint32_t* ref_ids = order.Refs(s);
    PredictCoarse(s, ref_ids, q, K, pred.data());
    int32_t* rv = res + size_t(s.vertex) * K;
    // The references are other vertices' residuals: known before this vertex's choice.
    CoarseRefs(s, ref_ids, res, K, &refs);
    quant->Code(model, &enc, kResidualCoarse, s.vertex, pred.data(), rv, refs.data(), int(refs.size()));
    if (histogram) {
      for (uint32_t k = 0; k < K; ++k) (*histogram)[rv[k]]++;
    }
  }
  enc.Finish();
  model->Record(nullptr);
  if (static_tables) payload = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
  return FrameSection(kSectionCoarse, 0, payload);
}

}  // namespace morphpack
