// Encoder stage 5: the error of what the decoder will return (spec A.12.8), measured as
// `morphpack eval` measures it, and the analytic estimates the search uses.
#include <algorithm>
#include <cmath>
#include <limits>

#include "decoder/evaluate.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

MeasuredError MeasureDecoded(const DynamicMesh& mesh, const Trial& t, const std::vector<int32_t>& q,
                             const std::vector<double>& weights) {
  const uint32_t V = mesh.vertex_count, F = mesh.frame_count, K = t.K;
  std::vector<float> mean_hat, basis_hat;
  DequantizeBasis(t.basis, &mean_hat, &basis_hat);
  std::vector<float> blend(size_t(K) * V);
  for (uint32_t v = 0; v < V; ++v) {
    for (uint32_t k = 0; k < K; ++k) blend[size_t(k) * V + v] = float(q[size_t(v) * K + k]);
  }
  std::vector<float> xyz(size_t(V) * 3);
  float* out[3] = {xyz.data(), xyz.data() + V, xyz.data() + 2 * size_t(V)};
  double num = 0, den = 0, max_sq = 0;
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a) lo[a] = hi[a] = mesh.positions[size_t(a)];
  for (uint32_t f = 0; f < F; ++f) {
    EvaluateFrame(mean_hat.data(), basis_hat.data(), float(t.step), blend.data(), K, V, F, f, out[0], out[1], out[2]);
    const float* p = mesh.frame(f);
    double centroid[3] = {0, 0, 0};
    double total = 0;
    for (uint32_t v = 0; v < V; ++v) {
      const double w = weights.empty() ? 1.0 : weights[v];
      for (int a = 0; a < 3; ++a) centroid[a] += w * p[3 * size_t(v) + size_t(a)];
      total += w;
    }
    for (double& c : centroid) c /= total;
    for (uint32_t v = 0; v < V; ++v) {
      const double w = weights.empty() ? 1.0 : weights[v];
      double sq = 0, spread = 0;
      for (int a = 0; a < 3; ++a) {
        const double x = p[3 * size_t(v) + size_t(a)];
        const double e = x - double(out[a][v]);
        const double c = x - centroid[a];
        sq += e * e;
        spread += c * c;
        lo[a] = std::min(lo[a], x);
        hi[a] = std::max(hi[a], x);
      }
      num += w * sq;
      den += w * spread;
      max_sq = std::max(max_sq, sq);
    }
  }
  double d2 = 0;
  for (int a = 0; a < 3; ++a) d2 += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  MeasuredError m;
  m.kg = num == 0 ? 0.0 : (den == 0 ? std::numeric_limits<double>::infinity() : 100.0 * std::sqrt(num) / std::sqrt(den));
  const double diag = std::sqrt(d2);
  m.max_error = max_sq == 0 ? 0.0 : (diag > 0 ? std::sqrt(max_sq) / diag : std::numeric_limits<double>::infinity());
  return m;
}

// Maximum vertex error of the decoded result (absolute), by reconstruction.
double MaxError(const Analysis& an, const Trial& t, const std::vector<int32_t>& q) {
  const uint32_t V = an.V, D = 3 * an.F, K = t.K;
  std::vector<float> mean_hat, basis_hat;
  DequantizeBasis(t.basis, &mean_hat, &basis_hat);
  Eigen::MatrixXf Bt(K, D);
  for (uint32_t k = 0; k < K; ++k) {
    for (uint32_t j = 0; j < D; ++j) Bt(k, j) = basis_hat[size_t(k) * D + j] * float(t.step);
  }
  double max_sq = 0;
  constexpr uint32_t kBlock = 512;
  Eigen::MatrixXf Qb;
  for (uint32_t r = 0; r < V; r += kBlock) {
    uint32_t n = std::min(kBlock, V - r);
    Qb.resize(n, K);
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t k = 0; k < K; ++k) Qb(i, k) = float(q[size_t(r + i) * K + k]);
    }
    Eigen::MatrixXf rec = Qb * Bt;
    for (uint32_t i = 0; i < n; ++i) {
      const float* x = an.X.row(r + i).data();
      for (uint32_t f = 0; f < an.F; ++f) {
        double sq = 0;
        for (uint32_t a = 0; a < 3; ++a) {
          uint32_t j = a * an.F + f;
          double e = double(x[j]) + an.pca.mean(j) - double(mean_hat[j]) - double(rec(i, j));
          sq += e * e;
        }
        max_sq = std::max(max_sq, sq);
      }
    }
  }
  return std::sqrt(max_sq);
}

double QuantizationError(const Trial& t, const std::vector<int32_t>& q) {
  const uint32_t K = t.K;
  const size_t V = q.size() / std::max<uint32_t>(K, 1);
  double sum = 0;
  std::vector<double> delta(K);
  for (size_t v = 0; v < V; ++v) {
    for (uint32_t k = 0; k < K; ++k) delta[k] = double(t.x[v * K + k]) - double(q[v * K + k]);
    for (uint32_t a = 0; a < K; ++a) {
      double row = 0;
      for (uint32_t b = 0; b < K; ++b) row += t.gram(a, b) * delta[b];
      sum += delta[a] * row;
    }
  }
  return sum * t.step * t.step;
}

}  // namespace internal
}  // namespace morphpack
