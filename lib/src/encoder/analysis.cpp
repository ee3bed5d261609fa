// Encoder stage 2: everything that depends on the input alone, computed once: the centred
// trajectories, their PCA (the paper's section 3.1), the bounding box, the decimation
// (section 4) and the GROUPING section of every level count.
#include <algorithm>
#include <cmath>
#include <string>

#include "bitstream/format.h"
#include "coding/grouping_encoder.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

Status Analyze(const DynamicMesh& mesh, const EncoderOptions& options, Analysis* out) {
  Analysis& an = *out;
  an.V = mesh.vertex_count;
  an.F = mesh.frame_count;
  an.container_bytes_per_basis = std::max(0.0, options.container_bytes_per_basis);
  an.rdo_lambda = std::max(0.0, options.rdo_lambda);
  an.static_tables = options.static_tables;
  const uint32_t V = an.V, F = an.F, D = 3 * F;
  Progress(options, 0.0, "pca");
  an.X.resize(V, D);
  for (uint32_t f = 0; f < F; ++f) {
    const float* p = mesh.frame(f);
    for (uint32_t v = 0; v < V; ++v) {
      for (uint32_t a = 0; a < 3; ++a) an.X(v, a * F + f) = p[3 * size_t(v) + a];
    }
  }
  {
    float lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = mesh.positions[size_t(a)];
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], mesh.positions[i]);
      hi[i % 3] = std::max(hi[i % 3], mesh.positions[i]);
    }
    double s = 0;
    for (int a = 0; a < 3; ++a) s += double(hi[a] - lo[a]) * double(hi[a] - lo[a]);
    an.bbox_diagonal = std::sqrt(s);
  }
  uint32_t max_basis = options.max_basis ? options.max_basis : std::min<uint32_t>(kMaxBasis, 512);
  if (options.rate_control == EncoderOptions::RateControl::kFixed) {
    if (options.basis_count == 0 || options.basis_count > std::min<uint32_t>(D, kMaxBasis)) {
      return Status::Error(StatusCode::kInvalidArgument, "basis count must be in 1.." + std::to_string(std::min<uint32_t>(D, kMaxBasis)));
    }
    max_basis = options.basis_count;
  }
  an.pca = ComputePca(&an.X, max_basis);
  // E(A) replaces each frame's coordinates by their centroid, which is the mean trajectory:
  // the KG denominator is the energy of the centred trajectories.
  an.kg_denominator = double(an.X.cast<double>().squaredNorm());
  const uint32_t kmax = uint32_t(an.pca.basis.cols());

  Progress(options, 0.2, "decimation");
  DecimationOptions dopt;
  dopt.queue_fraction = options.queue_fraction;
  dopt.min_angle = options.min_angle;
  dopt.max_steps = options.max_levels < 0 ? 12u : uint32_t(options.max_levels);
  if (dopt.max_steps > 0) {
    const uint32_t fd = std::min<uint32_t>(kmax, 32);
    Eigen::MatrixXf feat = an.X * an.pca.basis.leftCols(fd).cast<float>();  // V x fd, col-major
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> feat_rm = feat;
    std::vector<float> frame0(mesh.frame(0), mesh.frame(0) + size_t(V) * 3);
    an.decimation = Decimate(V, mesh.triangles, feat_rm.data(), fd, frame0.data(), dopt);
  }
  const uint32_t N = an.decimation.steps;
  an.triangles = &mesh.triangles;
  an.coarse_cache.resize(N + 1);
  an.adjacency_cache.resize(N + 1);
  an.grouping_sections.resize(N + 1);
  for (uint32_t n = 0; n <= N; ++n) an.grouping_sections[n] = EncodeGrouping(an.decimation, n);
  return Status::Ok();
}

}  // namespace internal
}  // namespace morphpack
