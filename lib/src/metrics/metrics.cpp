// Error measures between an original and a decoded dynamic mesh: KG error, maximum vertex
// error, bounding-box diagonal, and Draco's connectivity cost (see morphpack/metrics.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "morphpack/metrics.hpp"

#ifdef MORPHPACK_HAVE_DRACO
#include <draco/compression/config/compression_shared.h>
#include <draco/compression/encode.h>
#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#endif

namespace morphpack {

namespace detail {
// In surface_distance.cpp: per-frame symmetric RMS surface distance averaged over frames, or
// -1 when built without CGAL or when a surface has no area. Counts are already checked.
double RmsSurfaceDistance(const DynamicMesh& original, const DynamicMesh& decoded);
}  // namespace detail

namespace {

bool ShapeOk(const DynamicMesh& m) {
  return m.positions.size() == size_t(m.vertex_count) * m.frame_count * 3;
}

Status CheckPair(const DynamicMesh& a, const DynamicMesh& b) {
  if (a.vertex_count != b.vertex_count) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "vertex counts differ: original has " + std::to_string(a.vertex_count) +
                             ", decoded has " + std::to_string(b.vertex_count));
  }
  if (a.frame_count != b.frame_count) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "frame counts differ: original has " + std::to_string(a.frame_count) +
                             ", decoded has " + std::to_string(b.frame_count));
  }
  for (const DynamicMesh* m : {&a, &b}) {
    if (!ShapeOk(*m)) {
      return Status::Error(StatusCode::kInvalidArgument,
                           std::string(m == &a ? "original" : "decoded") + " mesh has " +
                               std::to_string(m->positions.size()) +
                               " position values, expected vertex_count * frame_count * 3 = " +
                               std::to_string(size_t(m->vertex_count) * m->frame_count * 3));
    }
  }
  if (a.vertex_count == 0 || a.frame_count == 0) {
    return Status::Error(StatusCode::kInvalidArgument, "nothing to compare: no vertices or frames");
  }
  return Status::Ok();
}

}  // namespace

double KGError(const DynamicMesh& original, const DynamicMesh& decoded) {
  if (!CheckPair(original, decoded).ok()) return std::numeric_limits<double>::quiet_NaN();
  const uint32_t nv = original.vertex_count;
  double num = 0.0, den = 0.0;
  for (uint32_t f = 0; f < original.frame_count; ++f) {
    const float* a = original.frame(f);
    const float* b = decoded.frame(f);
    double mean[3] = {0, 0, 0};
    for (uint32_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) mean[k] += a[3 * v + k];
    }
    for (double& m : mean) m /= nv;
    for (uint32_t v = 0; v < nv; ++v) {
      for (int k = 0; k < 3; ++k) {
        const double d = double(a[3 * v + k]) - double(b[3 * v + k]);
        const double c = double(a[3 * v + k]) - mean[k];
        num += d * d;
        den += c * c;
      }
    }
  }
  if (num == 0.0) return 0.0;
  if (den == 0.0) return std::numeric_limits<double>::infinity();
  return 100.0 * std::sqrt(num) / std::sqrt(den);
}

double BoundingBoxDiagonal(const DynamicMesh& mesh) {
  const size_t n = std::min(mesh.positions.size(), size_t(mesh.vertex_count) * mesh.frame_count * 3);
  if (n < 3) return 0.0;
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) lo[k] = hi[k] = mesh.positions[k];
  for (size_t i = 0; i + 2 < n; i += 3) {
    for (int k = 0; k < 3; ++k) {
      const double x = mesh.positions[i + k];
      lo[k] = std::min(lo[k], x);
      hi[k] = std::max(hi[k], x);
    }
  }
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) d2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
  return std::sqrt(d2);
}

Status CompareSequences(const DynamicMesh& original, const DynamicMesh& decoded, ErrorReport* out,
                        bool with_surface) {
  if (!out) return Status::Error(StatusCode::kInvalidArgument, "CompareSequences: out is null");
  Status s = CheckPair(original, decoded);
  if (!s.ok()) return s;
  ErrorReport r;
  r.kg_error = KGError(original, decoded);
  r.bbox_diagonal = BoundingBoxDiagonal(original);
  double max_d2 = 0.0;
  const size_t n = original.positions.size();
  for (size_t i = 0; i < n; i += 3) {
    double d2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double d = double(original.positions[i + k]) - double(decoded.positions[i + k]);
      d2 += d * d;
    }
    max_d2 = std::max(max_d2, d2);
  }
  r.max_error_abs = std::sqrt(max_d2);
  if (r.bbox_diagonal > 0.0) {
    r.max_error = r.max_error_abs / r.bbox_diagonal;
  } else {
    r.max_error = r.max_error_abs == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  }
  r.rms_surface = with_surface ? detail::RmsSurfaceDistance(original, decoded) : -1.0;
  *out = r;
  return Status::Ok();
}

long DracoConnectivityBytes(const std::vector<uint32_t>& triangles, uint32_t vertex_count) {
#ifdef MORPHPACK_HAVE_DRACO
  // The triangle list with a POSITION attribute of all-zero positions (1-bit quantization):
  // the attribute costs a few constant bytes, the rest is edgebreaker connectivity. Speed 0/0
  // is Draco's compression level 10 (valence edgebreaker). Returns -1 on invalid input or an
  // encoder failure as well; 0 for an empty triangle list. About 69 of the bytes are the
  // fixed cost (header, attribute description, the constant positions): a single triangle
  // encodes to 69 bytes.
  if (triangles.empty()) return 0;
  if (triangles.size() % 3 != 0 || vertex_count == 0) return -1;
  for (uint32_t i : triangles) {
    if (i >= vertex_count) return -1;
  }
  draco::Mesh mesh;
  mesh.set_num_points(vertex_count);
  for (size_t t = 0; t < triangles.size(); t += 3) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(triangles[t + k]);
    mesh.AddFace(face);
  }
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
          sizeof(float) * 3, 0);
  const int att_id = mesh.AddAttribute(ga, /*identity_mapping=*/true, vertex_count);
  if (att_id < 0) return -1;
  draco::PointAttribute* att = mesh.attribute(att_id);
  const float zero[3] = {0.f, 0.f, 0.f};
  for (uint32_t v = 0; v < vertex_count; ++v) {
    att->SetAttributeValue(draco::AttributeValueIndex(v), zero);
  }
  draco::Encoder encoder;
  encoder.SetSpeedOptions(0, 0);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 1);
  draco::EncoderBuffer buffer;
  const draco::Status st = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!st.ok()) return -1;
  return static_cast<long>(buffer.size());
#else
  (void)triangles;
  (void)vertex_count;
  return -1;
#endif
}

}  // namespace morphpack
