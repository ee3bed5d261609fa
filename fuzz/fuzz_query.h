// Shared by the decoder fuzz targets: runs every query of the C API on a decoder, into
// buffers of exactly the size the stream's header declares (so that ASan reports any write
// or read past them), and checks the answers for internal consistency.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "morphpack/morphpack.h"

namespace morphpack_fuzz {

inline void Check(bool ok) {
  if (!ok) std::abort();
}

// Queries everything a loader would after a successful decode (or a partial one: queries
// before COARSE must answer MPK_ERROR_ORDER, not crash).
inline void QueryAll(const mpk_decoder* d) {
  mpk_info info{};
  Check(mpk_decoder_get_info(d, &info) == MPK_OK);
  (void)mpk_decoder_last_message(d);
  const uint32_t done = mpk_decoder_sections_done(d);
  const uint32_t refined = mpk_decoder_levels_refined(d);
  // A stream with a CONNECTIVITY section (HEADER flag bit 0, spec A.15) has it right after
  // the HEADER: one section more before BASIS, GROUPING and COARSE.
  Check(info.has_connectivity <= 1);
  const uint32_t extra = info.has_connectivity;
  Check(done >= 1 && done <= 4 + extra + info.level_count);
  Check(refined <= info.level_count);
  const size_t V = info.vertex_count, F = info.frame_count, K = info.basis_count;

  // The full-resolution triangle list: known from the start, or once CONNECTIVITY is in.
  {
    size_t count = 0;
    if (extra && done < 2) {
      Check(mpk_decoder_get_indices(d, nullptr, 0, &count) == MPK_ERROR_ORDER);
    } else {
      Check(mpk_decoder_get_indices(d, nullptr, 0, &count) == MPK_OK);
      Check(count == info.triangle_count);
      std::vector<uint32_t> idx(count * 3);
      size_t count2 = 0;
      Check(mpk_decoder_get_indices(d, idx.data(), count, &count2) == MPK_OK);
      Check(count2 == count);
      for (uint32_t i : idx) Check(i < V);
      if (count > 0) Check(mpk_decoder_get_indices(d, idx.data(), count - 1, &count2) == MPK_ERROR_ARGUMENT);
    }
  }

  if (done >= 2 + extra) {
    std::vector<float> mean(3 * F), basis(K * 3 * F);
    Check(mpk_decoder_get_basis(d, mean.data(), basis.data()) == MPK_OK);
  } else {
    float dummy = 0;
    Check(mpk_decoder_get_basis(d, &dummy, &dummy) == MPK_ERROR_ORDER);
  }

  if (done < 4 + extra) {
    size_t count = 0;
    float f = 0;
    int32_t q = 0;
    Check(mpk_decoder_get_triangles(d, nullptr, 0, &count) == MPK_ERROR_ORDER);
    Check(mpk_decoder_get_positions(d, 0, &f, 3) == MPK_ERROR_ORDER);
    Check(mpk_decoder_get_coefficients(d, &f, K) == MPK_ERROR_ORDER);
    Check(mpk_decoder_get_quantized(d, &q, 1) == MPK_ERROR_ORDER);
    return;
  }

  std::vector<float> pos(V * 3);
  Check(mpk_decoder_get_positions(d, 0, pos.data(), 3) == MPK_OK);
  Check(mpk_decoder_get_positions(d, uint32_t(F - 1), pos.data(), 3) == MPK_OK);
  Check(mpk_decoder_get_positions(d, uint32_t(F), pos.data(), 3) == MPK_ERROR_ARGUMENT);
  Check(mpk_decoder_get_positions(d, 0, pos.data(), 2) == MPK_ERROR_ARGUMENT);

  size_t count = 0;
  Check(mpk_decoder_get_triangles(d, nullptr, 0, &count) == MPK_OK);
  // The current level of detail never has more triangles than the full mesh.
  Check(count <= info.triangle_count);
  std::vector<uint32_t> tris(count * 3);
  size_t count2 = 0;
  Check(mpk_decoder_get_triangles(d, tris.data(), count, &count2) == MPK_OK);
  Check(count2 == count);
  for (uint32_t i : tris) Check(i < V);
  if (count > 0) {
    Check(mpk_decoder_get_triangles(d, tris.data(), count - 1, &count2) == MPK_ERROR_ARGUMENT);
  }

  if (K > 0) {
    std::vector<float> coef(V * K);
    Check(mpk_decoder_get_coefficients(d, coef.data(), K) == MPK_OK);
    Check(mpk_decoder_get_coefficients(d, coef.data(), K - 1) == MPK_ERROR_ARGUMENT);
  }
  std::vector<int32_t> q(V * K + 1);
  Check(mpk_decoder_get_quantized(d, q.data(), V * K) == MPK_OK);
  if (V * K > 0) Check(mpk_decoder_get_quantized(d, q.data(), V * K - 1) == MPK_ERROR_ARGUMENT);
  for (size_t i = 0; i < V * K; ++i) Check(q[i] >= -(1 << 24) && q[i] <= (1 << 24));
}

}  // namespace morphpack_fuzz
