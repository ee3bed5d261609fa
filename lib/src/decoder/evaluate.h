// Evaluation of decoded positions (spec A.1.1), shared by the decoder's
// mpk_decoder_get_positions and the encoder's check of its error target (A.12.8): both run
// this one function, so the error the encoder verifies is the error of the positions the
// decoder returns, to the last bit of binary32.
#pragma once

#include <cstdint>

namespace morphpack {

// Frame `frame` of every vertex, in binary32: x[v] = mean_x(frame), then for k = 0 .. K-1 in
// turn x[v] += blend[k][v] * (step * B_k[x](frame)), likewise y and z. mean and basis are
// the dequantized vectors (A.5.3: 3F values each, basis vector k at k * 3F); blend is K x V,
// row k holding float(q_vk) of every vertex.
void EvaluateFrame(const float* mean, const float* basis, float step, const float* blend, uint32_t K, uint32_t V,
                   uint32_t F, uint32_t frame, float* x, float* y, float* z);

}  // namespace morphpack
