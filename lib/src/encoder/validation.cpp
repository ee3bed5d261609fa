// Encoder stage 1: the input mesh and the options are usable (spec A.9's limits included).
#include <cmath>
#include <string>

#include "bitstream/format.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

Status ValidateMesh(const DynamicMesh& m) {
  if (m.vertex_count == 0) return Status::Error(StatusCode::kInvalidArgument, "mesh has no vertices");
  if (m.frame_count == 0) return Status::Error(StatusCode::kInvalidArgument, "mesh has no frames");
  if (m.triangles.size() % 3 != 0) {
    return Status::Error(StatusCode::kInvalidArgument, "triangle index count is not a multiple of 3");
  }
  if (m.triangles.empty()) return Status::Error(StatusCode::kUnsupported, "mesh has no triangles");
  if (m.positions.size() != size_t(m.vertex_count) * m.frame_count * 3) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "positions hold " + std::to_string(m.positions.size()) + " floats, expected V*F*3 = " +
                             std::to_string(size_t(m.vertex_count) * m.frame_count * 3));
  }
  if (m.vertex_count > kMaxVertices || m.triangle_count() > kMaxTriangles || m.frame_count > kMaxFrames) {
    return Status::Error(StatusCode::kUnsupported, "mesh exceeds the bitstream limits of spec A.9");
  }
  if (uint64_t(m.vertex_count) > 3ull * m.triangle_count() + 3) {
    return Status::Error(StatusCode::kUnsupported, "more vertices than the triangles can reference (spec A.9)");
  }
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    if (m.triangles[i] >= m.vertex_count) {
      return Status::Error(StatusCode::kInvalidArgument, "triangle " + std::to_string(i / 3) + " has vertex index " +
                                                              std::to_string(m.triangles[i]) + " >= vertex count " +
                                                              std::to_string(m.vertex_count));
    }
  }
  for (size_t i = 0; i < m.positions.size(); ++i) {
    if (!std::isfinite(m.positions[i])) {
      size_t f = i / (size_t(m.vertex_count) * 3), v = (i / 3) % m.vertex_count;
      return Status::Error(StatusCode::kInvalidArgument,
                           "position of vertex " + std::to_string(v) + " in frame " + std::to_string(f) + " is not finite");
    }
  }
  return Status::Ok();
}

Status ValidateOptions(const DynamicMesh& mesh, const EncoderOptions& options) {
  if (options.rate_control == EncoderOptions::RateControl::kTargetKG && !(options.target_kg > 0)) {
    return Status::Error(StatusCode::kInvalidArgument, "target KG error must be positive");
  }
  if (options.rate_control == EncoderOptions::RateControl::kMaxError && !(options.max_error > 0)) {
    return Status::Error(StatusCode::kInvalidArgument, "maximum error must be positive");
  }
  if (!options.vertex_weights.empty()) {
    double total = 0;
    bool ok = options.vertex_weights.size() == mesh.vertex_count;
    for (double w : options.vertex_weights) {
      ok = ok && std::isfinite(w) && w >= 0;
      total += w;
    }
    if (!ok || !(total > 0)) {
      return Status::Error(StatusCode::kInvalidArgument,
                           "vertex weights: one finite, non-negative weight per vertex (" +
                               std::to_string(mesh.vertex_count) + "), not all zero");
    }
  }
  if (options.max_levels > int(kMaxLevels)) {
    return Status::Error(StatusCode::kInvalidArgument, "at most " + std::to_string(kMaxLevels) + " levels");
  }
  const double offset = options.rounding_offset;
  if (!(offset > 0.0 && offset <= 0.5)) {
    return Status::Error(StatusCode::kInvalidArgument, "rounding offset must be in (0, 0.5]");
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace morphpack
