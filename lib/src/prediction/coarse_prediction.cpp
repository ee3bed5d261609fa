#include "prediction/coarse_prediction.h"

#include "bitstream/format.h"
#include "prediction/rounding.h"

namespace morphpack {

void PredictCoarse(const CoarseStep& step, const uint32_t* refs, const int32_t* q, uint32_t K, int64_t* out) {
  auto row = [&](uint32_t i) { return q + size_t(refs[i]) * K; };
  switch (step.predictor) {
    case CoarsePredictor::kFirst:
      for (uint32_t k = 0; k < K; ++k) out[k] = step.ref_count ? row(0)[k] : 0;
      break;
    case CoarsePredictor::kDelta:
      for (uint32_t k = 0; k < K; ++k) out[k] = row(0)[k];
      break;
    case CoarsePredictor::kAverage:
      for (uint32_t k = 0; k < K; ++k) out[k] = FloorDiv(int64_t(row(0)[k]) + row(1)[k] + 1, 2);
      break;
    case CoarsePredictor::kParallelogram: {
      // m parallelograms a + b - c, averaged with the rounding of spec A.8.3. Sums over
      // contiguous rows first (the decoder's hot loop), then the rounding.
      const uint32_t m = step.ref_count / 3;
      if (m <= 16 && K <= kMaxBasis) {
        // |q| <= 2^24 (A.8.2), so each a + b - c is below 3 * 2^24 in magnitude and 16 of
        // them below 2^30: the sums are exact in 32 bits, which vectorise without the
        // 64-bit sign extensions (the usual case: a vertex has a handful of gates). The
        // scratch is on the stack (4 KiB, K <= kMaxBasis in every valid stream): no
        // allocation per vertex, no per-thread state (which the WebAssembly build lacks).
        int32_t acc[kMaxBasis];
        for (uint32_t k = 0; k < K; ++k) acc[k] = 0;
        for (uint32_t i = 0; i < m; ++i) {
          const int32_t* a = row(3 * i);
          const int32_t* b = row(3 * i + 1);
          const int32_t* c = row(3 * i + 2);
          for (uint32_t k = 0; k < K; ++k) acc[k] += a[k] + b[k] - c[k];
        }
        if (m > 1) {
          for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(acc[k], m);
        } else {
          for (uint32_t k = 0; k < K; ++k) out[k] = acc[k];
        }
        break;
      }
      for (uint32_t k = 0; k < K; ++k) out[k] = 0;
      for (uint32_t i = 0; i < m; ++i) {
        const int32_t* a = row(3 * i);
        const int32_t* b = row(3 * i + 1);
        const int32_t* c = row(3 * i + 2);
        for (uint32_t k = 0; k < K; ++k) out[k] += int64_t(a[k]) + b[k] - c[k];
      }
      if (m > 1) {
        for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(out[k], m);
      }
      break;
    }
  }
}

void CoarseRefs(const CoarseStep& step, const uint32_t* refs, const int32_t* residuals, uint32_t K,
                std::vector<const int32_t*>* out) {
  out->clear();
  for (uint32_t i = 0; i < step.ref_count; ++i) out->push_back(residuals + size_t(refs[i]) * K);
}

}  // namespace morphpack
