// Encoder stage 3: one trial of the search, a basis size K and a step: the mean and basis
// quantized (spec A.5) and the coefficients fitted to the decoded basis (closed loop).
#include <algorithm>
#include <cmath>
#include <limits>

#include "bitstream/format.h"
#include "coding/basis_encoder.h"
#include "encoder/stages.h"

namespace morphpack {
namespace internal {

namespace {
int32_t RoundToInt(double x) { return int32_t(std::llround(x)); }
}  // namespace

// Quantizes mean and basis (spec A.5) and fits and quantizes the coefficients against the
// decoded basis (closed loop: coefficients see exactly what the decoder will have).
bool RunTrial(const Analysis& an, uint32_t K, double step, double basis_scale, Trial* t) {
  const uint32_t V = an.V, D = 3 * an.F;
  // The decoder multiplies by the float step of the header: search over float steps only.
  step = double(float(step));
  if (!(step > 0) || !std::isfinite(step)) return false;
  t->K = K;
  t->step = step;
  t->valid = false;
  QuantizedBasis& qb = t->basis;
  qb.frame_count = an.F;
  qb.basis_count = K;
  qb.steps.assign(K + 1, 0.0f);
  qb.orders.assign(K + 1, 0);
  qb.values.assign(size_t(K + 1) * D, 0);
  auto quantize_vector = [&](size_t i, const double* values, double s) {
    double peak = 0;
    for (uint32_t j = 0; j < D; ++j) peak = std::max(peak, std::fabs(values[j]));
    // Keep quantized values within 2^22 so that every predictor residual fits the coder.
    s = std::max(s, peak / double(1 << 22));
    if (!(s > 0)) s = 1.0;
    float sf = float(s);
    if (!(sf > 0.0f) || !std::isfinite(sf)) sf = std::numeric_limits<float>::min();
    qb.steps[i] = sf;
    int32_t* q = qb.values.data() + i * D;
    for (uint32_t j = 0; j < D; ++j) q[j] = RoundToInt(values[j] / double(sf));
    qb.orders[i] = ChooseBasisOrder(q, an.F);
  };
  quantize_vector(0, an.pca.mean.data(), basis_scale * step / std::sqrt(double(V)));
  for (uint32_t k = 0; k < K; ++k) {
    double energy = std::max(an.pca.energy(k), 1e-300);
    quantize_vector(k + 1, an.pca.basis.col(k).data(), basis_scale * step / std::sqrt(energy));
  }
  std::vector<float> mean_hat, basis_hat;
  DequantizeBasis(qb, &mean_hat, &basis_hat);
  // B: D x K decoded basis; d = mean - decoded mean.
  Eigen::MatrixXf B(D, K);
  for (uint32_t k = 0; k < K; ++k) {
    for (uint32_t j = 0; j < D; ++j) B(j, k) = basis_hat[size_t(k) * D + j];
  }
  Eigen::VectorXf d(D);
  for (uint32_t j = 0; j < D; ++j) d(j) = float(an.pca.mean(j) - double(mean_hat[j]));
  Eigen::MatrixXd G = B.cast<double>().transpose() * B.cast<double>();
  // The decoded basis is near-orthonormal, so G is near the identity and its inverse is
  // well conditioned: one small K x K inverse replaces a solve with V right-hand sides.
  Eigen::LDLT<Eigen::MatrixXd> ldlt(G);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::MatrixXf Ginv = ldlt.solve(Eigen::MatrixXd::Identity(K, K)).cast<float>();
  // Coefficients: least squares against the decoded basis, C = (X + 1 d^T) B G^-1.
  Eigen::MatrixXf P = an.X * B;
  Eigen::RowVectorXf dB = d.transpose() * B;
  P.rowwise() += dB;
  P = P * Ginv;  // V x K: C* of every vertex, one row each
  const Eigen::MatrixXf& C = P;
  t->x.resize(size_t(V) * K);
  for (uint32_t v = 0; v < V; ++v) {
    for (uint32_t k = 0; k < K; ++k) {
      double x = double(C(v, k)) / step;
      if (!(std::fabs(x) < double(kMaxQuantized) * 0.5)) return false;
      t->x[size_t(v) * K + k] = float(x);
    }
  }
  t->gram = G;
  // Error of the unquantized fit, blockwise: || X + 1 d^T - C* B^T ||^2. The quantization
  // error adds to it exactly as (x - q)^T G (x - q) step^2 per vertex, since the fit's
  // residual is orthogonal to the basis.
  double energy = 0;
  constexpr uint32_t kBlock = 512;
  Eigen::MatrixXf Cb;
  Eigen::MatrixXf Bt = B.transpose();  // K x D
  for (uint32_t r = 0; r < V; r += kBlock) {
    uint32_t n = std::min(kBlock, V - r);
    Cb.resize(n, K);
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t k = 0; k < K; ++k) Cb(i, k) = C(r + i, k);
    }
    Eigen::MatrixXf rec = Cb * Bt;  // n x D
    for (uint32_t i = 0; i < n; ++i) {
      const float* x = an.X.row(r + i).data();
      for (uint32_t j = 0; j < D; ++j) {
        double e = double(x[j]) + double(d(j)) - double(rec(i, j));
        energy += e * e;
      }
    }
  }
  t->base_error = energy;
  t->valid = true;
  return true;
}

}  // namespace internal
}  // namespace morphpack
