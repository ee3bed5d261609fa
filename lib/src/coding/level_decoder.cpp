#include "coding/level_decoder.h"

#include <algorithm>
#include <vector>

#include "bitstream/format.h"
#include "coding/residual_reader.h"
#include "prediction/level_prediction.h"

namespace morphpack {

int DecodeLevel(const uint8_t* payload, size_t size, bool static_tables, uint32_t step, const LevelRecord& rec,
                const DecimationMesh& mesh, uint32_t V, uint32_t K, CoefficientModel* model, int32_t* q,
                int32_t* res, std::string* message) {
  const std::string where = "LEVEL " + std::to_string(step) + ": ";
  if (size < 1) {
    *message = where + "no predictor byte";
    return MPK_ERROR_TRUNCATED;
  }
  const int alpha = payload[0];
  if (alpha > kMaxLevelAlpha) {
    *message = where + "correction " + std::to_string(alpha) + " above 4";
    return MPK_ERROR_CORRUPT;
  }
  // The mesh this level is re-inserted into: the one after `step` decimation steps.
  Adjacency coarser;
  if (alpha != 0) coarser = BuildAdjacency(V, mesh.TrianglesAtStep(step));
  // Decoded in place. The section writes only the rows of the vertices it re-inserts, so
  // those rows are what a failure restores.
  std::vector<int32_t> saved_q, saved_res;
  saved_q.reserve(rec.vertices.size() * K);
  saved_res.reserve(rec.vertices.size() * K);
  for (uint32_t v : rec.vertices) {
    saved_q.insert(saved_q.end(), q + size_t(v) * K, q + size_t(v + 1) * K);
    saved_res.insert(saved_res.end(), res + size_t(v) * K, res + size_t(v + 1) * K);
  }
  // Restores the rows on every way out but success, an exception (out of memory) included.
  struct RowGuard {
    const std::vector<uint32_t>& vertices;
    const std::vector<int32_t>& saved_q;
    const std::vector<int32_t>& saved_res;
    int32_t* q;
    int32_t* res;
    uint32_t K;
    bool committed = false;
    ~RowGuard() {
      if (committed) return;
      for (size_t i = 0; i < vertices.size(); ++i) {
        std::copy_n(saved_q.data() + i * K, K, q + size_t(vertices[i]) * K);
        std::copy_n(saved_res.data() + i * K, K, res + size_t(vertices[i]) * K);
      }
    }
  } guard{rec.vertices, saved_q, saved_res, q, res, K};
  LevelLaplacians laplacians(coarser, q, K, V, rec.links.size());
  ResidualReader reader(static_tables, payload + 1, size - 1);
  std::string why;
  if (const int e = reader.Init(&why)) {
    *message = where + why;
    return e;
  }
  std::vector<int64_t> pred(K);
  std::vector<const int32_t*> refs;
  const int kind = step == 1 ? kResidualFinest : kResidualLevel;
  for (size_t i = 0; i < rec.vertices.size(); ++i) {
    const uint32_t v = rec.vertices[i];
    const uint32_t* link = rec.links.data() + rec.link_offsets[i];
    const uint32_t n = rec.link_offsets[i + 1] - rec.link_offsets[i];
    PredictLevel(link, n, q, K, &laplacians, alpha, pred.data());
    refs.resize(n);
    for (uint32_t j = 0; j < n; ++j) refs[j] = res + size_t(link[j]) * K;
    int32_t* r = res + size_t(v) * K;
    if (!reader.Read(model, kind, r, refs.data(), int(n))) {
      const int e = reader.Error(&why);
      *message = where + why + " at vertex " + std::to_string(v);
      return e;
    }
    int32_t* out = q + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) {
      int64_t value = pred[k] + r[k];
      if (value > kMaxQuantized || value < -kMaxQuantized) {
        *message = where + "coefficient out of range at vertex " + std::to_string(v);
        return MPK_ERROR_CORRUPT;
      }
      out[k] = int32_t(value);
    }
  }
  if (const int e = reader.Finish(&why)) {
    *message = where + why;
    return e;
  }
  guard.committed = true;
  return MPK_OK;
}

}  // namespace morphpack
