// Encoder stage 4: the COARSE and LEVEL sections of a trial (spec A.7, A.8), through the
// section encoders of coding/.
#include <map>
#include <vector>

#include "coding/coarse_encoder.h"
#include "coding/coefficient_model.h"
#include "coding/level_encoder.h"
#include "coding/residual_quantizer.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

// Codes the quantized coefficients for n levels (spec A.7, A.8). Residuals are exact
// integer differences from the decoder's own predictions, so nothing drifts.
//
// Quantization happens here, in coding order (closed loop): the residual of x - prediction
// is rounded with the dead-zone offset, so q = prediction + residual is what the decoder
// rebuilds, and later predictions see exactly those values.
CoefficientSections EncodeCoefficients(const Analysis& an, const Trial& t, uint32_t n, double offset,
                                       bool want_histogram, std::vector<int32_t>* q_out) {
  const uint32_t K = t.K;
  CoefficientSections out;
  std::vector<int32_t>& q = *q_out;
  q.assign(t.x.size(), 0);
  std::vector<int32_t> res(t.x.size(), 0);
  ResidualQuantizer quant(t.x.data(), K, offset, an.rdo_lambda, q.data());
  // One context model runs through COARSE and every LEVEL section in stream order (spec
  // A.8.4): small levels do not pay to learn their statistics again.
  CoefficientModel model(CoefficientClasses(t.basis.steps));
  std::map<int32_t, uint64_t>* histogram = want_histogram ? &out.histogram : nullptr;
  out.coarse = EncodeCoarse(an.Coarse(n), K, an.static_tables, &quant, &model, q.data(), res.data(), histogram);
  out.levels.resize(n);
  for (uint32_t step = n; step >= 1; --step) {
    out.levels[step - 1] = EncodeLevel(step, an.decimation.levels[step - 1], an.AdjacencyAfter(step), an.V, K,
                                       an.static_tables, &quant, &model, q.data(), res.data(), histogram);
  }
  return out;
}

}  // namespace internal
}  // namespace morphpack
