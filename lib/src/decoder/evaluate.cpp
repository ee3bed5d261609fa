#include "decoder/evaluate.h"

#include <algorithm>
#include <cstddef>

namespace morphpack {

void EvaluateFrame(const float* mean, const float* basis, float step, const float* blend, uint32_t K, uint32_t V,
                   uint32_t F, uint32_t frame, float* x, float* y, float* z) {
  const size_t D = size_t(3) * F;
  std::fill(x, x + V, mean[frame]);
  std::fill(y, y + V, mean[F + frame]);
  std::fill(z, z + V, mean[2 * size_t(F) + frame]);
  // Basis vector k outer and vertices inner: contiguous rows of blend, three streams out.
  for (uint32_t k = 0; k < K; ++k) {
    const float* b = basis + size_t(k) * D;
    const float sx = b[frame] * step, sy = b[F + frame] * step, sz = b[2 * size_t(F) + frame] * step;
    const float* c = blend + size_t(k) * V;
    for (uint32_t v = 0; v < V; ++v) {
      x[v] += c[v] * sx;
      y[v] += c[v] * sy;
      z[v] += c[v] * sz;
    }
  }
}

}  // namespace morphpack
