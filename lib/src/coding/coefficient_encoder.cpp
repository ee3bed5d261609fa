// The encoder half of the coefficient model (spec A.8.4): residuals of one vertex coded with
// the adaptive contexts, by plain or rate-distortion quantization.
#include "coding/coefficient_model.h"

#include <algorithm>
#include <cmath>

#include "entropy/range_encoder.h"

namespace morphpack {

void CoefficientModel::Encode(RangeEncoder* enc, int kind, const int32_t* residual,
                              const int32_t* const* refs, int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    IntegerContext* ctx = Context(kind, k, k ? residual[k - 1] : 0);
    EncodeInteger(enc, ctx, residual[k]);
    if (record_) record_->push_back({StaticContext(nb_class_[k]), residual[k]});
  }
}

void CoefficientModel::EncodeRdo(RangeEncoder* enc, int kind, const double* target, const int64_t* lo,
                                 const int64_t* hi, double lambda, int32_t* residual, const int32_t* const* refs,
                                 int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    IntegerContext* ctx = Context(kind, k, k ? residual[k - 1] : 0);
    const double t = target[k];
    const double m = std::floor(std::fabs(t) + 0.5);
    int64_t a = int64_t(t < 0 ? -m : m);
    a = std::max(lo[k], std::min(hi[k], a));
    int64_t best = a;
    if (a != 0 && lambda > 0) {
      const int64_t b = a > 0 ? a - 1 : a + 1;  // one step toward zero, within the bounds too
      if (b >= lo[k] && b <= hi[k]) {
        const double ja = (t - double(a)) * (t - double(a)) + lambda * IntegerCost(*ctx, int32_t(a));
        const double jb = (t - double(b)) * (t - double(b)) + lambda * IntegerCost(*ctx, int32_t(b));
        if (jb < ja) best = b;
      }
    }
    residual[k] = int32_t(best);
    EncodeInteger(enc, ctx, residual[k]);
    if (record_) record_->push_back({StaticContext(nb_class_[k]), residual[k]});
  }
}

}  // namespace morphpack
