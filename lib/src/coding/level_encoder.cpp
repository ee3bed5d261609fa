#include "coding/level_encoder.h"

#include <algorithm>
#include <memory>

#include "bitstream/section_encoder.h"
#include "entropy/range_encoder.h"
#include "entropy/static_encoder.h"

namespace morphpack {

std::vector<uint8_t> EncodeLevel(uint32_t step, const LevelRecord& rec, const Adjacency& coarser, uint32_t V, uint32_t K,
                                 bool static_tables, ResidualQuantizer* quant, CoefficientModel* model, int32_t* q,
                                 int32_t* res, std::map<int32_t, uint64_t>* histogram) {
  const int kind = step == 1 ? kResidualFinest : kResidualLevel;
  // A try writes only the rows of this level's vertices, so those rows are all that is saved.
  LevelLaplacians laplacians(coarser, q, K, V, rec.links.size());
  std::vector<uint8_t> best_payload;
  std::vector<int32_t> best_rows_q, best_rows_res;
  std::unique_ptr<CoefficientModel> best_model;
  std::vector<StaticSymbol> recorded;
  std::vector<int64_t> pred(K);
  std::vector<const int32_t*> refs;
  const size_t row_count = rec.vertices.size();
  for (int alpha = 0; alpha <= kMaxLevelAlpha; ++alpha) {
    auto model_try = std::make_unique<CoefficientModel>(*model);
    std::vector<uint8_t> payload(1, uint8_t(alpha));
    std::vector<uint8_t> coded;
    RangeEncoder enc(&coded);
    if (static_tables) {
      recorded.clear();
      model_try->Record(&recorded);
    }
    for (size_t i = 0; i < row_count; ++i) {
      const uint32_t v = rec.vertices[i];
      const uint32_t* link = rec.links.data() + rec.link_offsets[i];
      const uint32_t m = rec.link_offsets[i + 1] - rec.link_offsets[i];
      PredictLevel(link, m, q, K, &laplacians, alpha, pred.data());
      int32_t* rv = res + size_t(v) * K;
      refs.resize(m);
      for (uint32_t j = 0; j < m; ++j) refs[j] = res + size_t(link[j]) * K;
      quant->Code(model_try.get(), &enc, kind, v, pred.data(), rv, refs.data(), int(m));
    }
    enc.Finish();
    model_try->Record(nullptr);
    if (static_tables) coded = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
    payload.insert(payload.end(), coded.begin(), coded.end());
    if (best_payload.empty() || payload.size() < best_payload.size()) {
      best_payload = std::move(payload);
      best_model = std::move(model_try);
      best_rows_q.resize(row_count * K);
      best_rows_res.resize(row_count * K);
      for (size_t i = 0; i < row_count; ++i) {
        const size_t v = rec.vertices[i];
        std::copy_n(q + v * K, K, best_rows_q.data() + i * K);
        std::copy_n(res + v * K, K, best_rows_res.data() + i * K);
      }
    }
  }
  // Same-level vertices never predict one another (they are independent), so writing the
  // best try's rows back restores exactly the state that try left.
  for (size_t i = 0; i < row_count; ++i) {
    const size_t v = rec.vertices[i];
    std::copy_n(best_rows_q.data() + i * K, K, q + v * K);
    std::copy_n(best_rows_res.data() + i * K, K, res + v * K);
  }
  *model = *best_model;
  if (histogram) {
    for (uint32_t v : rec.vertices) {
      for (uint32_t k = 0; k < K; ++k) (*histogram)[res[size_t(v) * K + k]]++;
    }
  }
  return FrameSection(kSectionLevel, uint8_t(step), best_payload);
}

}  // namespace morphpack
