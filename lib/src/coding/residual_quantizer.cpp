#include "coding/residual_quantizer.h"

#include <algorithm>
#include <cmath>

#include "bitstream/format.h"
#include "entropy/range_encoder.h"

namespace morphpack {

void ResidualQuantizer::Code(CoefficientModel* m, RangeEncoder* enc, int kind, uint32_t v, const int64_t* prediction,
                             int32_t* rv, const int32_t* const* refs, int ref_count) {
  const uint32_t K = K_;
  const float* xv = x_ + size_t(v) * K;
  int32_t* qv = q_ + size_t(v) * K;
  if (lambda_ <= 0) {
    // Dead-zone rounding: r -> sign(r) floor(|r| + offset).
    for (uint32_t k = 0; k < K; ++k) {
      double r = xv[k] - double(prediction[k]);
      double mag = std::floor(std::fabs(r) + offset_);
      int64_t ri = int64_t(r < 0 ? -mag : mag);
      int64_t value = prediction[k] + ri;
      // Keep the decoder's bound (spec A.8): clamp the rare overflowing prediction.
      value = std::max<int64_t>(-kMaxQuantized, std::min<int64_t>(kMaxQuantized, value));
      qv[k] = int32_t(value);
      rv[k] = int32_t(value - prediction[k]);
    }
    m->Encode(enc, kind, rv, refs, ref_count);
    return;
  }
  // Rate-distortion quantization: the model picks each residual as it codes it, within the
  // bounds that keep q = prediction + residual inside A.8's range.
  for (uint32_t k = 0; k < K; ++k) {
    target_[k] = xv[k] - double(prediction[k]);
    lo_[k] = -int64_t(kMaxQuantized) - prediction[k];
    hi_[k] = int64_t(kMaxQuantized) - prediction[k];
  }
  m->EncodeRdo(enc, kind, target_.data(), lo_.data(), hi_.data(), lambda_, rv, refs, ref_count);
  for (uint32_t k = 0; k < K; ++k) qv[k] = int32_t(prediction[k] + rv[k]);
}

}  // namespace morphpack
