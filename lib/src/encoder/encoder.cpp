// The encoder: trajectory PCA, decimation, quantization, predictive coding and the
// rate-distortion search (spec A.1 gives the data flow; the paper's section 3 the scheme).
#include "morphpack/encoder.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>

#include "common/basis_coder.h"
#include "common/bitstream.h"
#include "common/coefficient_coder.h"
#include "common/connectivity_coder.h"
#include "common/evaluate.h"
#include "common/range_coder.h"
#include "common/topology.h"
#include "encoder/decimation.h"
#include "encoder/pca.h"
#include "morphpack/morphpack.h"

namespace morphpack {

size_t EncodeStats::total_bytes() const {
  size_t t = header_bytes + connectivity_bytes + basis_bytes + grouping_bytes + coarse_bytes;
  for (size_t b : level_bytes) t += b;
  return t;
}

namespace {

// Everything that depends on the input alone, computed once.
struct Analysis {
  uint32_t V = 0, F = 0;
  double rdo_lambda = 0.0;  // EncoderOptions::rdo_lambda
  TrajectoryMatrix X;  // centred trajectories, V x 3F
  PcaResult pca;
  double kg_denominator = 0;  // ||A - E(A)||^2: E(A) is the mean trajectory (per-frame centroid)
  double bbox_diagonal = 0;
  DecimationResult decimation;
  // Per level count n: the coarse traversal of the mesh after n steps.
  // Per level count n, built when first needed (a replay of n steps): the coarse traversal
  // of the mesh after n steps, and that mesh's adjacency. Lazily, because the search
  // usually visits two or three counts, and each costs memory of the order of the mesh.
  const std::vector<uint32_t>* triangles = nullptr;
  mutable std::vector<std::unique_ptr<CoarseOrder>> coarse_cache;
  mutable std::vector<std::unique_ptr<Adjacency>> adjacency_cache;
  void Build(uint32_t n) const {
    DecimationMesh m(V, triangles->data(), triangles->size() / 3);
    ReplayDecimation(&m, decimation, n);
    if (!coarse_cache[n]) coarse_cache[n] = std::make_unique<CoarseOrder>(TraverseCoarse(m));
    if (!adjacency_cache[n]) adjacency_cache[n] = std::make_unique<Adjacency>(BuildAdjacency(V, m.TrianglesAtStep(n)));
  }
  const CoarseOrder& Coarse(uint32_t n) const {
    if (!coarse_cache[n]) Build(n);
    return *coarse_cache[n];
  }
  const Adjacency& AdjacencyAfter(uint32_t steps) const {
    if (!adjacency_cache[steps]) Build(steps);
    return *adjacency_cache[steps];
  }
  std::vector<std::vector<uint8_t>> grouping_sections;  // per n, framed
  double container_bytes_per_basis = 0;
  bool static_tables = false;  // EncoderOptions::static_tables (spec A.16)
};

// One point of the search: a basis size and step with its quantized data and error.
struct Trial {
  uint32_t K = 0;
  double step = 0;
  QuantizedBasis basis;
  std::vector<float> x;      // V x K least-squares coefficients in units of the step
                             // (float: the encoder's memory stays near the input's size)
  Eigen::MatrixXd gram;      // B^T B of the decoded basis, in position units squared
  double base_error = 0;     // ||X + 1 d^T - C* B^T||^2: what no coefficient precision removes
  bool valid = false;
};

// A trial quantized and coded for one level count.
struct Coded {
  uint32_t levels = 0;
  std::vector<int32_t> q;    // V x K
  double error_energy = 0;   // base + quantization error
  double max_error = 0;      // absolute, when measured
  size_t bytes = 0;          // whole stream
};

void Progress(const EncoderOptions& o, double f, const char* phase) {
  if (o.progress) o.progress(f, phase, o.progress_user);
}

int32_t RoundToInt(double x) { return int32_t(std::llround(x)); }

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

// The error of the positions the decoder returns for trial t with coefficients q, measured
// the way `morphpack eval` measures it (spec A.12.8): the positions come from EvaluateFrame,
// the function mpk_decoder_get_positions runs, and are compared with the input's own
// positions (KG: consensus definition, the per-frame centroid of the input, in percent;
// maximum: the largest vertex distance over the input's bounding-box diagonal). The rate
// control's figures are analytic, in binary64; the decoder's binary32 evaluation can add a
// few parts per million to them (fuzz/README.md, F6), so the stream is checked against this.
struct MeasuredError {
  double kg = 0;         // percent
  double max_error = 0;  // relative to the bounding-box diagonal
};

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

struct CoefficientSections {
  std::vector<uint8_t> coarse;             // framed
  std::vector<std::vector<uint8_t>> levels;  // framed, index s-1
  double coded_bits = 0;
  std::map<int32_t, uint64_t> histogram;
  size_t total() const {
    size_t t = coarse.size();
    for (const auto& l : levels) t += l.size();
    return t;
  }
};

// Codes the quantized coefficients for n levels (spec A.7, A.8). Residuals are exact
// integer differences from the decoder's own predictions, so nothing drifts.
//
// Quantization happens here, in coding order (closed loop): the residual of x - prediction
// is rounded with the dead-zone offset, so q = prediction + residual is what the decoder
// rebuilds, and later predictions see exactly those values.
CoefficientSections EncodeCoefficients(const Analysis& an, const Trial& t, uint32_t n, double offset,
                                       bool want_histogram, std::vector<int32_t>* q_out) {
  const uint32_t K = t.K;
  CoefficientSections out;
  std::vector<int32_t>& q = *q_out;
  q.assign(t.x.size(), 0);
  std::vector<int32_t> res(t.x.size(), 0);
  auto quantize = [&](uint32_t v, const int64_t* prediction, int32_t* rv) {
    const float* xv = t.x.data() + size_t(v) * K;
    int32_t* qv = q.data() + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) {
      double r = xv[k] - double(prediction[k]);
      double m = std::floor(std::fabs(r) + offset);
      int64_t ri = int64_t(r < 0 ? -m : m);
      int64_t value = prediction[k] + ri;
      // Keep the decoder's bound (spec A.8): clamp the rare overflowing prediction.
      value = std::max<int64_t>(-kMaxQuantized, std::min<int64_t>(kMaxQuantized, value));
      qv[k] = int32_t(value);
      rv[k] = int32_t(value - prediction[k]);
    }
  };
  std::vector<int64_t> pred(K);
  std::vector<int32_t> r(K);
  // Rate-distortion quantization (EncoderOptions::rdo_lambda): the model picks each residual
  // as it codes it, within the bounds that keep q = prediction + residual inside A.8's range.
  std::vector<double> target(K);
  std::vector<int64_t> lo(K), hi(K);
  auto code = [&](CoefficientModel* m, RangeEncoder* enc, int kind, uint32_t v, int32_t* rv,
                  const int32_t* const* refs, int ref_count) {
    if (an.rdo_lambda <= 0) {
      quantize(v, pred.data(), rv);
      m->Encode(enc, kind, rv, refs, ref_count);
      return;
    }
    const float* xv = t.x.data() + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) {
      target[k] = xv[k] - double(pred[k]);
      lo[k] = -int64_t(kMaxQuantized) - pred[k];
      hi[k] = int64_t(kMaxQuantized) - pred[k];
    }
    m->EncodeRdo(enc, kind, target.data(), lo.data(), hi.data(), an.rdo_lambda, rv, refs, ref_count);
    int32_t* qv = q.data() + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) qv[k] = int32_t(pred[k] + rv[k]);
  };
  // One context model runs through COARSE and every LEVEL section in stream order (spec
  // A.8.4): small levels do not pay to learn their statistics again.
  CoefficientModel model(CoefficientClasses(t.basis.steps));
  // Static tables (spec A.16): the adaptive model still codes (its costs steer the
  // rate-distortion choices, and the search measures nothing else differently); what it
  // codes is recorded and coded again as the section.
  std::vector<StaticSymbol> recorded;
  {
    std::vector<uint8_t> payload;
    RangeEncoder enc(&payload);
    if (an.static_tables) {
      recorded.clear();
      model.Record(&recorded);
    }
    std::vector<const int32_t*> refs;
    const CoarseOrder& order = an.Coarse(n);
    for (const CoarseStep& s : order.steps) {
      const uint32_t* ref_ids = order.Refs(s);
      PredictCoarse(s, ref_ids, q.data(), K, pred.data());
      int32_t* rv = res.data() + size_t(s.vertex) * K;
      // The references are other vertices' residuals: known before this vertex's choice.
      CoarseRefs(s, ref_ids, res.data(), K, &refs);
      code(&model, &enc, kResidualCoarse, s.vertex, rv, refs.data(), int(refs.size()));
      if (want_histogram) {
        for (uint32_t k = 0; k < K; ++k) out.histogram[rv[k]]++;
      }
    }
    enc.Finish();
    model.Record(nullptr);
    if (an.static_tables) payload = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
    out.coarse = FrameSection(kSectionCoarse, 0, payload);
  }
  out.levels.resize(n);
  std::vector<const int32_t*> refs;
  for (uint32_t step = n; step >= 1; --step) {
    const LevelRecord& rec = an.decimation.levels[step - 1];
    const int kind = step == 1 ? kResidualFinest : kResidualLevel;
    // Each correction strength is tried; the smallest section is kept (spec A.8.3). A try
    // writes only the rows of this level's vertices, so those rows are all that is saved.
    LevelLaplacians laplacians(an.AdjacencyAfter(step), q.data(), K, an.V, rec.links.size());
    std::vector<uint8_t> best_payload;
    std::vector<int32_t> best_rows_q, best_rows_res;
    std::unique_ptr<CoefficientModel> best_model;
    const size_t row_count = rec.vertices.size();
    for (int alpha = 0; alpha <= kMaxLevelAlpha; ++alpha) {
      auto model_try = std::make_unique<CoefficientModel>(model);
      std::vector<uint8_t> payload(1, uint8_t(alpha));
      std::vector<uint8_t> coded;
      RangeEncoder enc(&coded);
      if (an.static_tables) {
        recorded.clear();
        model_try->Record(&recorded);
      }
      for (size_t i = 0; i < row_count; ++i) {
        const uint32_t v = rec.vertices[i];
        const uint32_t* link = rec.links.data() + rec.link_offsets[i];
        const uint32_t m = rec.link_offsets[i + 1] - rec.link_offsets[i];
        PredictLevel(link, m, q.data(), K, &laplacians, alpha, pred.data());
        int32_t* rv = res.data() + size_t(v) * K;
        refs.resize(m);
        for (uint32_t j = 0; j < m; ++j) refs[j] = res.data() + size_t(link[j]) * K;
        code(model_try.get(), &enc, kind, v, rv, refs.data(), int(m));
      }
      enc.Finish();
      model_try->Record(nullptr);
      if (an.static_tables) coded = EncodeStatic(recorded, CoefficientModel::kStaticContexts);
      payload.insert(payload.end(), coded.begin(), coded.end());
      if (best_payload.empty() || payload.size() < best_payload.size()) {
        best_payload = std::move(payload);
        best_model = std::move(model_try);
        best_rows_q.resize(row_count * K);
        best_rows_res.resize(row_count * K);
        for (size_t i = 0; i < row_count; ++i) {
          const size_t v = rec.vertices[i];
          std::copy_n(q.data() + v * K, K, best_rows_q.data() + i * K);
          std::copy_n(res.data() + v * K, K, best_rows_res.data() + i * K);
        }
      }
    }
    // Same-level vertices never predict one another (they are independent), so writing the
    // best try's rows back restores exactly the state that try left.
    for (size_t i = 0; i < row_count; ++i) {
      const size_t v = rec.vertices[i];
      std::copy_n(best_rows_q.data() + i * K, K, q.data() + v * K);
      std::copy_n(best_rows_res.data() + i * K, K, res.data() + v * K);
    }
    model = *best_model;
    if (want_histogram) {
      for (uint32_t v : rec.vertices) {
        for (uint32_t k = 0; k < K; ++k) out.histogram[res[size_t(v) * K + k]]++;
      }
    }
    out.levels[step - 1] = FrameSection(kSectionLevel, uint8_t(step), best_payload);
  }
  return out;
}

std::vector<uint8_t> EncodeGrouping(const DecimationResult& dec, uint32_t n) {
  std::vector<uint8_t> payload;
  RangeEncoder enc(&payload);
  BitModel models[kGroupingContexts];
  for (uint32_t s = 0; s < n; ++s) {
    for (const auto& d : dec.decisions[s]) enc.Encode(&models[d.first], d.second);
  }
  enc.Finish();
  return FrameSection(kSectionGrouping, 0, payload);
}

size_t HeaderBytes(uint32_t n) { return 34 + 4 * size_t(n); }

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

// Codes a trial for level counts in [n_lo, n_hi] and keeps the smallest stream. The size is
// close to unimodal in the level count, so a local search from `start` suffices: it walks in
// the direction that shrinks the stream and stops at the first count that does not.
Coded CodeTrial(const Analysis& an, const Trial& t, uint32_t n_lo, uint32_t n_hi, double offset, bool want_max,
                uint32_t start) {
  size_t basis = FrameSection(kSectionBasis, 0, EncodeBasisPayload(t.basis, an.static_tables)).size() +
                 size_t(an.container_bytes_per_basis * double(t.K));
  std::vector<size_t> sizes(n_hi + 1, 0);
  // Only the best count's coefficients are kept (each candidate's are V x K integers).
  std::vector<int32_t> best_q, q;
  size_t best_size = std::numeric_limits<size_t>::max();
  auto size_of = [&](uint32_t n) {
    if (sizes[n] == 0) {
      sizes[n] = HeaderBytes(n) + basis + an.grouping_sections[n].size() +
                 EncodeCoefficients(an, t, n, offset, false, &q).total();
      if (sizes[n] < best_size) {
        best_size = sizes[n];
        best_q.swap(q);
      }
    }
    return sizes[n];
  };
  uint32_t best = std::min(std::max(start, n_lo), n_hi);
  size_of(best);
  for (int dir : {+1, -1}) {
    uint32_t n = best;
    while ((dir > 0 && n < n_hi) || (dir < 0 && n > n_lo)) {
      n = uint32_t(int(n) + dir);
      if (size_of(n) < sizes[best]) {
        best = n;
      } else {
        break;
      }
    }
  }
  Coded c;
  c.levels = best;
  c.bytes = sizes[best];
  c.q = std::move(best_q);
  c.error_energy = t.base_error + QuantizationError(t, c.q);
  if (want_max) c.max_error = MaxError(an, t, c.q);
  return c;
}

Status Validate(const DynamicMesh& m) {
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

}  // namespace

static Status EncodeCore(const DynamicMesh& mesh, const EncoderOptions& options, EncodeResult* result) {
  auto t_start = std::chrono::steady_clock::now();
  Status st = Validate(mesh);
  if (!st.ok()) return st;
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
  Analysis an;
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
  // -1: the encoder picks the level count; N: exactly min(N, what decimation produced).
  const uint32_t n_lo = options.max_levels < 0 ? 0 : N;
  const double offset = options.rounding_offset;
  if (!(offset > 0.0 && offset <= 0.5)) {
    return Status::Error(StatusCode::kInvalidArgument, "rounding offset must be in (0, 0.5]");
  }

  Progress(options, 0.35, "rate-distortion search");
  Trial best;
  Coded best_coded;
  best_coded.bytes = std::numeric_limits<size_t>::max();
  if (options.rate_control == EncoderOptions::RateControl::kFixed) {
    double step = options.step > 0 ? options.step : an.bbox_diagonal / 4096.0;
    if (!RunTrial(an, options.basis_count, step, options.basis_step_scale, &best)) {
      return Status::Error(StatusCode::kInvalidArgument, "step too small for the coefficient range");
    }
    best_coded = CodeTrial(an, best, n_lo, N, offset, true, N);
  } else {
    const bool by_max = options.rate_control == EncoderOptions::RateControl::kMaxError;
    const double target = by_max ? options.max_error * an.bbox_diagonal
                                 : (options.target_kg / 100.0) * (options.target_kg / 100.0) * an.kg_denominator;
    auto metric = [&](const Coded& c) { return by_max ? c.max_error : c.error_energy; };
    // Truncation error of K vectors: the energy PCA leaves out.
    std::vector<double> tail(kmax + 1, 0.0);
    double captured = 0;
    for (uint32_t k = 0; k <= kmax; ++k) {
      tail[k] = std::max(0.0, an.kg_denominator - captured);
      if (k < kmax) captured += an.pca.energy(k);
    }
    // For a given K, the largest step whose coded result meets the target (the error grows
    // with the step): a secant search on the error model tail + a step^2, kept bracketed.
    // The step search codes with one level count (the best so far): the error hardly
    // depends on it. The level count is then chosen for the step found, and the step
    // shrunk if that choice moved the error over the target.
    uint32_t n_guess = n_lo == N ? N : 0;
    auto solve_step = [&](uint32_t K, Trial* out_trial, Coded* out_coded) -> bool {
      double budget = by_max ? target : target - tail[K];
      if (!(budget > 0)) return false;
      double step = by_max ? target * 0.5 : std::sqrt(12.0 * budget / (1.5 * double(V) * double(K)));
      if (best.valid && !by_max) {
        // Warm start from the best K so far: the step scales with the error budget per coefficient.
        double prev_budget = target - tail[best.K];
        if (prev_budget > 0) step = best.step * std::sqrt((budget / double(K)) / (prev_budget / double(best.K)));
      } else if (best.valid) {
        step = best.step;
      }
      double lo = 0, hi = 0;  // lo: a step that meets the target; hi: one that does not
      bool have = false;
      for (int it = 0; it < 14; ++it) {
        Trial t;
        if (!RunTrial(an, K, step, options.basis_step_scale, &t)) {
          lo = step;  // coefficients overflow the quantizer range: go up
          step *= 2;
          continue;
        }
        Coded c = CodeTrial(an, t, n_guess, n_guess, offset, by_max, n_guess);
        double e = metric(c);
        if (e <= target) {
          lo = step;
          if (!have || step > out_trial->step) {
            *out_trial = std::move(t);
            *out_coded = std::move(c);
          }
          have = true;
          if (e >= 0.98 * target) break;
        } else {
          hi = step;
        }
        double base = by_max ? 0.0 : std::min(tail[K], 0.9 * e);
        double ratio = (target - base) / std::max(e - base, 1e-300);
        double next = step * std::sqrt(std::max(ratio, 1e-6)) * 0.997;
        if (by_max) next = step * std::max(std::min(target / std::max(e, 1e-300), 4.0), 0.25) * 0.99;
        if (hi > 0 && next >= hi) next = lo > 0 ? std::sqrt(lo * hi) : hi * 0.7;
        if (lo > 0 && next <= lo) next = hi > 0 ? std::sqrt(lo * hi) : lo * 1.3;
        step = next;
      }
      if (!have) return false;
      if (n_lo == N) return true;
      // Level count for this step; keep it only while the target still holds.
      for (int shrink = 0; shrink < 8; ++shrink) {
        Coded c = CodeTrial(an, *out_trial, n_lo, N, offset, by_max, n_guess);
        if (metric(c) <= target) {
          if (c.bytes < out_coded->bytes || out_coded->levels != c.levels) *out_coded = std::move(c);
          return true;
        }
        Trial t;
        if (!RunTrial(an, K, out_trial->step * 0.995, options.basis_step_scale, &t)) break;
        *out_trial = std::move(t);
      }
      *out_coded = CodeTrial(an, *out_trial, n_guess, n_guess, offset, by_max, n_guess);
      return metric(*out_coded) <= target;
    };
    uint32_t k_start = 1;
    if (!by_max) {
      while (k_start < kmax && tail[k_start] > 0.85 * target) ++k_start;
    } else {
      k_start = std::min<uint32_t>(kmax, 4);
    }
    // Walk K upward from the smallest feasible size; stop after two sizes worse than the
    // best. The level count is optimised for each K.
    uint32_t worse = 0;
    uint32_t K = k_start;
    uint32_t stride = std::max<uint32_t>(1, k_start / 8);
    while (K <= kmax) {
      Trial t;
      Coded c;
      if (solve_step(K, &t, &c)) {
        if (c.bytes < best_coded.bytes) {
          best = std::move(t);
          best_coded = std::move(c);
          n_guess = best_coded.levels;
          worse = 0;
        } else if (++worse >= 2) {
          break;
        }
      }
      Progress(options, 0.35 + 0.6 * double(K - k_start + 1) / double(kmax - k_start + 1), "rate-distortion search");
      K += stride;
    }
    // A cap on K from the caller (max_basis: an engine's morph-target limit) may fall between
    // two strides; a walk that was still improving when it reached the cap tries the cap too.
    if (options.max_basis != 0 && kmax == options.max_basis && worse < 2 && K - stride < kmax) {
      Trial t;
      Coded c;
      if (solve_step(kmax, &t, &c) && c.bytes < best_coded.bytes) {
        best = std::move(t);
        best_coded = std::move(c);
      }
    }
    if (!best.valid) {
      return Status::Error(StatusCode::kUnsupported, "no basis size and step meet the requested error");
    }
  }
  Progress(options, 0.95, "writing");
  const uint32_t n = best_coded.levels;
  std::vector<int32_t> q;
  CoefficientSections cs = EncodeCoefficients(an, best, n, offset, true, &q);
  MeasuredError measured = MeasureDecoded(mesh, best, q, options.vertex_weights);
  if (options.rate_control != EncoderOptions::RateControl::kFixed) {
    // The target holds for the decoded positions, not only for the analytic estimate the
    // search used (A.12.8): while the measured error is above it, the step shrinks by the
    // ratio of the two (the error is nearly proportional to the step at this point), at
    // least by 0.05 %, doubling each round. The 1e-9 margin covers the order of summation
    // (the caller may measure over another vertex numbering).
    const bool by_max = options.rate_control == EncoderOptions::RateControl::kMaxError;
    const double goal = (by_max ? options.max_error : options.target_kg) * (1.0 - 1e-9);
    double least = 0.0005;
    for (int round = 0;; ++round) {
      const double e = by_max ? measured.max_error : measured.kg;
      if (e <= goal) break;
      if (round == 10) {
        return Status::Error(StatusCode::kUnsupported,
                             std::string("the decoded positions miss the requested ") + (by_max ? "maximum error" : "KG error") +
                                 " (" + std::to_string(e) + ") even with a step " + std::to_string(best.step));
      }
      const double factor = std::min(1.0 - least, goal / e);
      least *= 2;
      Trial t;
      if (!RunTrial(an, best.K, best.step * factor, options.basis_step_scale, &t)) {
        return Status::Error(StatusCode::kUnsupported, "step too small for the coefficient range after the error check");
      }
      best = std::move(t);
      cs = EncodeCoefficients(an, best, n, offset, true, &q);
      measured = MeasureDecoded(mesh, best, q, options.vertex_weights);
    }
  }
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
  stats.residual_coded_bits = 8.0 * double(cs.total() - 6 * (n + 1));
  stats.encode_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  Progress(options, 1.0, "done");
  return Status::Ok();
}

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
  Status st = Validate(mesh);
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

std::vector<uint8_t> PackContainer(const DynamicMesh& mesh, const EncodeResult& result) {
  const bool in_stream = result.sections.size() > 1 && result.sections[1].kind == SectionKind::kConnectivity;
  ByteWriter w;
  for (char c : std::string("MPKC")) w.U8(uint8_t(c));
  w.U32(in_stream ? 2 : 1);
  w.U32(mesh.vertex_count);
  w.U32(mesh.triangle_count());
  w.U32(uint32_t(result.sections.size()));
  for (const auto& s : result.sections) w.U32(uint32_t(s.bytes.size()));
  if (!in_stream) {
    for (uint32_t i : result.triangles.empty() ? mesh.triangles : result.triangles) w.U32(i);
  }
  for (const auto& s : result.sections) w.Append(s.bytes);
  return std::move(w.bytes);
}

namespace {
Status FromDecoder(mpk_decoder* d, uint32_t V, uint32_t F, DynamicMesh* out) {
  out->vertex_count = V;
  out->frame_count = F;
  size_t count = 0;
  mpk_decoder_get_triangles(d, nullptr, 0, &count);
  out->triangles.resize(count * 3);
  mpk_result r = mpk_decoder_get_triangles(d, out->triangles.data(), count, &count);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  out->positions.resize(size_t(V) * F * 3);
  for (uint32_t f = 0; f < F; ++f) {
    r = mpk_decoder_get_positions(d, f, out->frame(f), 3);
    if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  }
  return Status::Ok();
}

Status DecoderError(mpk_result r, const mpk_decoder* d, const std::string& where) {
  std::string detail = d ? mpk_decoder_last_message(d) : "";
  return Status::Error(StatusCode::kCorrupt, where + ": " + mpk_result_string(r) + (detail.empty() ? "" : " (" + detail + ")"));
}
}  // namespace

Status DecodeSections(const std::vector<EncodedSection>& sections, const std::vector<uint32_t>& triangles,
                      uint32_t vertex_count, DynamicMesh* out, int levels) {
  if (sections.empty()) return Status::Error(StatusCode::kInvalidArgument, "no sections");
  mpk_info info;
  mpk_result r = mpk_read_header(sections[0].bytes.data(), sections[0].bytes.size(), &info);
  if (r != MPK_OK) return DecoderError(r, nullptr, "header");
  if (info.vertex_count != vertex_count) {
    return Status::Error(StatusCode::kCorrupt, "header vertex count " + std::to_string(info.vertex_count) +
                                                   " differs from the mesh's " + std::to_string(vertex_count));
  }
  mpk_decoder* d = nullptr;
  const bool in_stream = sections.size() > 1 && sections[1].kind == SectionKind::kConnectivity;
  r = mpk_decoder_create(sections[0].bytes.data(), sections[0].bytes.size(), in_stream ? nullptr : triangles.data(),
                         in_stream ? 0 : triangles.size(), &d);
  if (r != MPK_OK) return DecoderError(r, nullptr, "header");
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  size_t wanted = levels < 0 ? sections.size() : std::min(sections.size(), size_t(4 + (in_stream ? 1 : 0) + levels));
  for (size_t i = 1; i < wanted; ++i) {
    r = mpk_decoder_add_section(d, sections[i].bytes.data(), sections[i].bytes.size());
    if (r != MPK_OK) return DecoderError(r, d, "section " + std::to_string(i));
  }
  return FromDecoder(d, info.vertex_count, info.frame_count, out);
}

Status DecodeContainer(const std::vector<uint8_t>& bytes, DynamicMesh* out, int levels) {
  // Validate the whole container with the C decoder first (the untrusted-input path), then
  // decode the requested prefix of its sections.
  mpk_decoder* d = nullptr;
  mpk_result r = mpk_decode_container(bytes.data(), bytes.size(), &d);
  if (r != MPK_OK) return DecoderError(r, nullptr, "container");
  mpk_info info;
  mpk_decoder_get_info(d, &info);
  mpk_decoder_destroy(d);
  ByteReader in(bytes.data(), bytes.size());
  in.Skip(4);
  uint32_t version, V, T, count;
  in.U32(&version);
  in.U32(&V);
  in.U32(&T);
  in.U32(&count);
  std::vector<uint32_t> sizes(count);
  for (auto& s : sizes) in.U32(&s);
  std::vector<uint32_t> triangles(version == 1 ? size_t(T) * 3 : 0);
  for (auto& i : triangles) in.U32(&i);
  std::vector<EncodedSection> sections(count);
  for (uint32_t i = 0; i < count; ++i) {
    sections[i].kind = SectionKind(in.Current()[0]);
    sections[i].bytes.assign(in.Current(), in.Current() + sizes[i]);
    in.Skip(sizes[i]);
  }
  return DecodeSections(sections, triangles, V, out, levels);
}

}  // namespace morphpack
