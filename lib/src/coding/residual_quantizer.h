// Closed-loop quantization of the PCA coefficients, encoder side (spec A.8): the residual of
// a vertex is chosen against the decoder's own integer prediction, so q = prediction +
// residual is exactly what the decoder rebuilds and later predictions see those values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "coding/coefficient_model.h"

namespace morphpack {

class RangeEncoder;

class ResidualQuantizer {
 public:
  // x: V x K coefficients in units of the step (the least-squares fit); q receives the
  // quantized values (V x K). offset: the dead-zone rounding offset; rdo_lambda > 0 selects
  // rate-distortion quantization instead (EncoderOptions::rdo_lambda).
  ResidualQuantizer(const float* x, uint32_t K, double offset, double rdo_lambda, int32_t* q)
      : x_(x), K_(K), offset_(offset), lambda_(rdo_lambda), q_(q), target_(K), lo_(K), hi_(K) {}

  // Chooses the residual rv of vertex v against `prediction`, codes it with the model and
  // stores q[v] = prediction + rv. The bounds keep q inside A.8's range.
  void Code(CoefficientModel* m, RangeEncoder* enc, int kind, uint32_t v, const int64_t* prediction, int32_t* rv,
            const int32_t* const* refs, int ref_count);

 private:
  const float* x_;
  uint32_t K_;
  double offset_;
  double lambda_;
  int32_t* q_;
  std::vector<double> target_;
  std::vector<int64_t> lo_, hi_;
};

}  // namespace morphpack
