// The encoder: Encode runs the stages of stages.h in order and writes the sections (spec
// A.2); with connectivity_in_stream it first renumbers the mesh by the connectivity coder.
#include "morphpack/encoder.hpp"

#include <chrono>
#include <string>

#include "bitstream/format.h"
#include "bitstream/section_decoder.h"
#include "bitstream/section_encoder.h"
#include "coding/basis_encoder.h"
#include "coding/connectivity_encoder.h"
#include "encoder/stages.h"
#include "morphpack/morphpack.h"

namespace morphpack {

using namespace internal;

size_t EncodeStats::total_bytes() const {
  size_t t = header_bytes + connectivity_bytes + basis_bytes + grouping_bytes + coarse_bytes;
  for (size_t b : level_bytes) t += b;
  return t;
}

namespace {

Status EncodeCore(const DynamicMesh& mesh, const EncoderOptions& options, EncodeResult* result) {
  auto t_start = std::chrono::steady_clock::now();
  Status st = ValidateMesh(mesh);
  if (!st.ok()) return st;
  st = ValidateOptions(mesh, options);
  if (!st.ok()) return st;
  Analysis an;
  st = Analyze(mesh, options, &an);
  if (!st.ok()) return st;
  Trial best;
  uint32_t n = 0;
  CoefficientSections cs;
  std::vector<int32_t> q;
  MeasuredError measured;
  st = RateControl(mesh, options, an, &best, &n, &cs, &q, &measured);
  if (!st.ok()) return st;
  const uint32_t V = an.V, F = an.F;
  StreamHeader h;
  h.vertex_count = V;
  h.triangle_count = mesh.triangle_count();
  h.frame_count = F;
  h.basis_count = best.K;
  h.level_count = n;
  h.step = float(best.step);
  if (an.static_tables) h.flags |= kFlagStaticTables;
  for (uint32_t s = 1; s <= n; ++s) h.level_vertex_counts.push_back(uint32_t(an.decimation.levels[s - 1].vertices.size()));
  result->sections.clear();
  result->sections.push_back({SectionKind::kHeader, 0, WriteHeaderSection(h)});
  result->sections.push_back(
      {SectionKind::kBasis, 0, FrameSection(kSectionBasis, 0, EncodeBasisPayload(best.basis, an.static_tables))});
  result->sections.push_back({SectionKind::kGrouping, 0, an.grouping_sections[n]});
  result->sections.push_back({SectionKind::kCoarse, 0, cs.coarse});
  for (uint32_t s = n; s >= 1; --s) result->sections.push_back({SectionKind::kLevel, s, cs.levels[s - 1]});

  EncodeStats& stats = result->stats;
  stats = EncodeStats{};
  stats.basis_count = best.K;
  stats.level_count = n;
  stats.step = double(h.step);
  stats.kg_error = measured.kg;
  stats.bbox_diagonal = an.bbox_diagonal;
  stats.max_error = measured.max_error;
  stats.level_vertex_counts = h.level_vertex_counts;
  stats.coarse_vertex_count = uint32_t(an.Coarse(n).size());
  stats.header_bytes = result->sections[0].bytes.size();
  stats.basis_bytes = result->sections[1].bytes.size();
  stats.grouping_bytes = result->sections[2].bytes.size();
  stats.coarse_bytes = result->sections[3].bytes.size();
  for (uint32_t s = 1; s <= n; ++s) stats.level_bytes.push_back(cs.levels[s - 1].size());
  uint64_t count = 0;
  for (const auto& kv : cs.histogram) count += kv.second;
  for (const auto& kv : cs.histogram) {
    double p = double(kv.second) / double(count);
    stats.residual_entropy_bits -= double(kv.second) * std::log2(p);
  }
  stats.residual_coded_bits = 8.0 * double(cs.total() - kSectionFramingBytes * (n + 1));
  stats.encode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  Progress(options, 1.0, "done");
  return Status::Ok();
}

}  // namespace

Status Encode(const DynamicMesh& mesh, const EncoderOptions& options, EncodeResult* result) {
  if (!options.connectivity_in_stream) {
    Status st = EncodeCore(mesh, options, result);
    if (st.ok()) {
      result->vertex_order.clear();
      result->triangles = mesh.triangles;
    }
    return st;
  }
  auto t_start = std::chrono::steady_clock::now();
  Status st = ValidateMesh(mesh);
  if (!st.ok()) return st;
  // The connectivity coder numbers vertices in its traversal order (spec A.15); everything
  // after it works on the renumbered mesh, so the decoder never needs the input order.
  ConnectivityEncoding ce;
  st = EncodeConnectivity(mesh.vertex_count, mesh.triangles, &ce);
  if (!st.ok()) return st;
  DynamicMesh renumbered = RenumberVertices(mesh, ce.new_from_old);
  renumbered.triangles = ce.triangles;  // the decoder's order of the same triangles
  EncoderOptions renumbered_options = options;
  if (options.vertex_weights.size() == mesh.vertex_count) {
    for (uint32_t v = 0; v < mesh.vertex_count; ++v) {
      renumbered_options.vertex_weights[ce.new_from_old[v]] = options.vertex_weights[v];
    }
  }
  st = EncodeCore(renumbered, renumbered_options, result);
  if (!st.ok()) return st;
  StreamHeader h;
  std::string msg;
  if (ReadHeaderSection(result->sections[0].bytes.data(), result->sections[0].bytes.size(), &h, &msg) != MPK_OK) {
    return Status::Error(StatusCode::kInternal, "re-reading the HEADER failed: " + msg);
  }
  h.flags |= kFlagConnectivity;
  result->sections[0].bytes = WriteHeaderSection(h);
  result->sections.insert(result->sections.begin() + 1,
                          EncodedSection{SectionKind::kConnectivity, 0, FrameSection(kSectionConnectivity, 0, ce.bytes)});
  result->stats.connectivity_bytes = result->sections[1].bytes.size();
  result->stats.encode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  result->vertex_order = std::move(ce.new_from_old);
  result->triangles = std::move(ce.triangles);
  return Status::Ok();
}

DynamicMesh RenumberVertices(const DynamicMesh& mesh, const std::vector<uint32_t>& new_from_old) {
  DynamicMesh out;
  out.vertex_count = mesh.vertex_count;
  out.frame_count = mesh.frame_count;
  out.positions.resize(mesh.positions.size());
  for (uint32_t f = 0; f < mesh.frame_count; ++f) {
    const float* src = mesh.frame(f);
    float* dst = out.frame(f);
    for (uint32_t v = 0; v < mesh.vertex_count; ++v) {
      for (int a = 0; a < 3; ++a) dst[3 * size_t(new_from_old[v]) + size_t(a)] = src[3 * size_t(v) + size_t(a)];
    }
  }
  out.triangles.reserve(mesh.triangles.size());
  for (uint32_t i : mesh.triangles) out.triangles.push_back(new_from_old[i]);
  return out;
}

Status StreamVertexOrder(const DynamicMesh& mesh, std::vector<uint32_t>* new_from_old,
                         std::vector<uint32_t>* triangles) {
  ConnectivityEncoding ce;
  Status st = EncodeConnectivity(mesh.vertex_count, mesh.triangles, &ce);
  if (!st.ok()) return st;
  *new_from_old = std::move(ce.new_from_old);
  *triangles = std::move(ce.triangles);
  return Status::Ok();
}

}  // namespace morphpack
