#include "conformance/stream_writer.hpp"

#include <memory>

#include "bitstream/section_encoder.h"
#include "coding/basis_encoder.h"
#include "coding/coefficient_model.h"
#include "coding/connectivity_encoder.h"
#include "coding/grouping_shared.h"
#include "entropy/range_encoder.h"
#include "entropy/static_encoder.h"
#include "prediction/coarse_prediction.h"
#include "prediction/level_prediction.h"

namespace morphpack {

std::vector<uint8_t> PackSections(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                                  const std::vector<std::vector<uint8_t>>& sections, bool connectivity) {
  ByteWriter w;
  for (char c : {'M', 'P', 'K', 'C'}) w.U8(uint8_t(c));
  w.U32(connectivity ? 2 : 1);
  w.U32(vertex_count);
  w.U32(uint32_t(triangles.size() / 3));
  w.U32(uint32_t(sections.size()));
  for (const auto& s : sections) w.U32(uint32_t(s.size()));
  if (!connectivity) {
    for (uint32_t i : triangles) w.U32(i);
  }
  for (const auto& s : sections) w.Append(s);
  return std::move(w.bytes);
}

Status WriteStream(const StreamPlan& plan, WrittenStream* out) {
  const uint32_t V = plan.vertex_count, K = plan.basis_count;
  if (plan.q.size() != size_t(V) * K || plan.triangles.size() % 3 != 0 ||
      plan.basis.steps.size() != size_t(K) + 1 || plan.basis.values.size() != (size_t(K) + 1) * 3 * plan.frame_count) {
    return Status::Error(StatusCode::kInvalidArgument, "stream plan: inconsistent sizes");
  }
  *out = WrittenStream();
  const uint32_t T = uint32_t(plan.triangles.size() / 3);
  std::vector<uint8_t> connectivity_payload;
  out->triangles = plan.triangles;
  out->q = plan.q;
  out->new_from_old.resize(V);
  for (uint32_t v = 0; v < V; ++v) out->new_from_old[v] = v;
  if (plan.connectivity) {
    ConnectivityEncoding enc;
    Status st = EncodeConnectivity(V, plan.triangles, &enc);
    if (!st.ok()) return st;
    connectivity_payload = enc.bytes;
    out->triangles = enc.triangles;
    out->new_from_old = enc.new_from_old;
    for (uint32_t v = 0; v < V; ++v) {
      std::copy_n(plan.q.data() + size_t(v) * K, K, out->q.data() + size_t(enc.new_from_old[v]) * K);
    }
  }
  const std::vector<int32_t>& q = out->q;

  // GROUPING: the canonical replay of A.6.3, one bit per candidate.
  DecimationMesh mesh(V, out->triangles.data(), T);
  std::vector<LevelRecord> levels;
  std::vector<uint8_t> grouping;
  {
    RangeEncoder enc(&grouping);
    BitModel models[kGroupingContexts];
    for (uint32_t s = 1; s <= plan.max_levels; ++s) {
      // A trial on a copy first: a step that would remove nothing is not written.
      DecimationMesh trial = mesh;
      LevelRecord probe;
      probe.link_offsets.push_back(0);
      RunDecimationStep(&trial, s, [&](uint32_t v, const RemovalPlan& p) -> int {
        return (!plan.remove || plan.remove(s, v, p)) ? 1 : 0;
      }, &probe);
      if (probe.vertices.empty()) break;
      LevelRecord rec;
      rec.link_offsets.push_back(0);
      RunDecimationStep(&mesh, s, [&](uint32_t v, const RemovalPlan& p) -> int {
        const int bit = (!plan.remove || plan.remove(s, v, p)) ? 1 : 0;
        enc.Encode(&models[GroupingContext(s, p.cycle.size())], bit);
        return bit;
      }, &rec);
      levels.push_back(std::move(rec));
    }
    enc.Finish();
  }
  const uint32_t n = uint32_t(levels.size());
  out->level_count = n;

  StreamHeader h;
  h.flags = uint16_t((plan.connectivity ? kFlagConnectivity : 0) | (plan.static_tables ? kFlagStaticTables : 0));
  h.version_minor = MinorVersionFor(h.flags);
  h.vertex_count = V;
  h.triangle_count = T;
  h.frame_count = plan.frame_count;
  h.basis_count = K;
  h.level_count = n;
  h.step = plan.step;
  uint64_t removed = 0;
  for (const LevelRecord& r : levels) {
    h.level_vertex_counts.push_back(uint32_t(r.vertices.size()));
    removed += r.vertices.size();
  }
  if (removed >= V) return Status::Error(StatusCode::kInvalidArgument, "stream plan: no coarse vertex left");
  out->sections.push_back(WriteHeaderSection(h));
  if (plan.connectivity) out->sections.push_back(FrameSection(kSectionConnectivity, 0, connectivity_payload));
  QuantizedBasis basis = plan.basis;
  basis.frame_count = plan.frame_count;
  basis.basis_count = K;
  out->sections.push_back(FrameSection(kSectionBasis, 0, EncodeBasisPayload(basis, plan.static_tables)));
  out->sections.push_back(FrameSection(kSectionGrouping, 0, grouping));

  // COARSE and LEVEL: residual = final q - prediction from final q (every reference is final
  // when its section is decoded, A.7.2 and A.8.3), so the decoder rebuilds q exactly.
  std::vector<int32_t> res(q.size(), 0);
  CoefficientModel model(CoefficientClasses(basis.steps));
  std::vector<int64_t> pred(K);
  std::vector<const int32_t*> refs;
  auto residuals = [&](uint32_t v) {
    int32_t* r = res.data() + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) r[k] = int32_t(int64_t(q[size_t(v) * K + k]) - pred[k]);
    return r;
  };
  std::vector<StaticSymbol> recorded;
  {
    const CoarseOrder order = TraverseCoarse(mesh);
    std::vector<uint8_t> payload;
    RangeEncoder enc(&payload);
    recorded.clear();
    if (plan.static_tables) model.Record(&recorded);
    for (const CoarseStep& s : order.steps) {
      const uint32_t* ids = order.Refs(s);
      PredictCoarse(s, ids, q.data(), K, pred.data());
      CoarseRefs(s, ids, res.data(), K, &refs);
      int32_t* r = residuals(s.vertex);
      model.Encode(&enc, kResidualCoarse, r, refs.data(), int(refs.size()));
    }
    enc.Finish();
    model.Record(nullptr);
    if (plan.static_tables) payload = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
    out->sections.push_back(FrameSection(kSectionCoarse, 0, payload));
  }
  for (uint32_t s = n; s >= 1; --s) {
    const LevelRecord& rec = levels[s - 1];
    const int alpha = s - 1 < plan.alpha.size() ? plan.alpha[s - 1] : 0;
    const Adjacency coarser = BuildAdjacency(V, mesh.TrianglesAtStep(s));
    LevelLaplacians laplacians(coarser, q.data(), K, V, rec.links.size());
    std::vector<uint8_t> payload(1, uint8_t(alpha)), coded;
    RangeEncoder enc(&coded);
    recorded.clear();
    if (plan.static_tables) model.Record(&recorded);
    const int kind = s == 1 ? kResidualFinest : kResidualLevel;
    for (size_t i = 0; i < rec.vertices.size(); ++i) {
      const uint32_t* link = rec.links.data() + rec.link_offsets[i];
      const uint32_t m = rec.link_offsets[i + 1] - rec.link_offsets[i];
      PredictLevel(link, m, q.data(), K, &laplacians, alpha, pred.data());
      refs.resize(m);
      for (uint32_t j = 0; j < m; ++j) refs[j] = res.data() + size_t(link[j]) * K;
      int32_t* r = residuals(rec.vertices[i]);
      model.Encode(&enc, kind, r, refs.data(), int(m));
    }
    enc.Finish();
    model.Record(nullptr);
    if (plan.static_tables) coded = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
    payload.insert(payload.end(), coded.begin(), coded.end());
    out->sections.push_back(FrameSection(kSectionLevel, uint8_t(s), payload));
  }
  out->container = PackSections(V, out->triangles, out->sections, plan.connectivity);
  return Status::Ok();
}

}  // namespace morphpack
