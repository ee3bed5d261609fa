#include "common/coefficient_coder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace morphpack {

std::vector<uint8_t> CoefficientClasses(const std::vector<float>& basis_steps) {
  // basis_steps[0] is the mean's step; vector k has step basis_steps[k + 1].
  std::vector<uint8_t> classes;
  if (basis_steps.size() < 2) return classes;
  const double s0 = basis_steps[1];
  for (size_t k = 1; k < basis_steps.size(); ++k) {
    // Energy ratio = (s_k / s_0)^2, computed with correctly rounded double operations so
    // that every decoder gets the same class; frexp gives floor(log2(ratio)) + 1.
    double ratio = (double(basis_steps[k]) * double(basis_steps[k])) / (s0 * s0);
    int e = 0;
    std::frexp(ratio, &e);
    int c = (e - 1) / 2;  // a factor of 4 in energy per class
    if (e < 1) c = 0;
    if (c > CoefficientModel::kBuckets - 1) c = CoefficientModel::kBuckets - 1;
    classes.push_back(uint8_t(c));
  }
  return classes;
}

CoefficientModel::CoefficientModel(const std::vector<uint8_t>& classes)
    : basis_count_(uint32_t(classes.size())), classes_(classes), contexts_(size_t(3) * kBuckets * 4 * 4) {}

void CoefficientModel::NeighbourClasses(const int32_t* const* refs, int ref_count) {
  // Class of the mean |residual| of coefficient k over the reference vertices (spec A.8.4):
  // 0 if all zero, then <= 1/2, <= 3/2, more. References outer and k inner, so that the
  // sums run over contiguous rows (this is the decoder's hot loop).
  const uint32_t K = basis_count_;
  const int64_t n = ref_count;
  nb_sum_.assign(K, 0);
  int64_t* sum = nb_sum_.data();
  for (int i = 0; i < ref_count; ++i) {
    const int32_t* row = refs[i];
    for (uint32_t k = 0; k < K; ++k) sum[k] += row[k] < 0 ? -int64_t(row[k]) : int64_t(row[k]);
  }
  // Branch-free form of the classes above: (s > 0) + (2s > n) + (2s > 3n); all 0 for n = 0.
  nb_class_.resize(K);
  for (uint32_t k = 0; k < K; ++k) {
    const int64_t sk = sum[k];
    nb_class_[k] = uint8_t(int(sk > 0) + int(2 * sk > n) + int(2 * sk > 3 * n));
  }
}

IntegerContext* CoefficientModel::Context(int kind, uint32_t k, int32_t previous) {
  // previous: |residual| of coefficient k-1 of the same vertex, 0/1/2+, and 3 for k = 0.
  // Branch-free: 0 for 0, 1 for +-1, 2 beyond (|previous| < 2^31 by the A.8 bounds).
  const uint32_t mag = uint32_t(previous < 0 ? -previous : previous);
  const int prev = k == 0 ? 3 : int(mag > 0) + int(mag > 1);
  const size_t index =
      ((size_t(kind) * kBuckets + size_t(classes_[k])) * 4 + size_t(prev)) * 4 + size_t(nb_class_[k]);
  return &contexts_[index];
}

void CoefficientModel::Encode(RangeEncoder* enc, int kind, const int32_t* residual,
                              const int32_t* const* refs, int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    EncodeInteger(enc, Context(kind, k, k ? residual[k - 1] : 0), residual[k]);
  }
}

void CoefficientModel::EncodeRdo(RangeEncoder* enc, int kind, const double* target, const int64_t* lo,
                                 const int64_t* hi, double lambda, int32_t* residual, const int32_t* const* refs,
                                 int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    IntegerContext* ctx = Context(kind, k, k ? residual[k - 1] : 0);
    const double t = target[k];
    const double m = std::floor(std::fabs(t) + 0.5);
    int64_t a = int64_t(t < 0 ? -m : m);
    a = std::max(lo[k], std::min(hi[k], a));
    int64_t best = a;
    if (a != 0 && lambda > 0) {
      const int64_t b = a > 0 ? a - 1 : a + 1;  // one step toward zero, within the bounds too
      if (b >= lo[k] && b <= hi[k]) {
        const double ja = (t - double(a)) * (t - double(a)) + lambda * IntegerCost(*ctx, int32_t(a));
        const double jb = (t - double(b)) * (t - double(b)) + lambda * IntegerCost(*ctx, int32_t(b));
        if (jb < ja) best = b;
      }
    }
    residual[k] = int32_t(best);
    EncodeInteger(enc, ctx, residual[k]);
  }
}

bool CoefficientModel::Decode(RangeDecoder* dec, int kind, int32_t* residual,
                              const int32_t* const* refs, int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    if (!DecodeInteger(dec, Context(kind, k, k ? residual[k - 1] : 0), &residual[k])) return false;
  }
  return true;
}

}  // namespace morphpack

namespace morphpack {

void PredictCoarse(const CoarseStep& step, const uint32_t* refs, const int32_t* q, uint32_t K, int64_t* out) {
  auto row = [&](uint32_t i) { return q + size_t(refs[i]) * K; };
  switch (step.predictor) {
    case CoarsePredictor::kFirst:
      for (uint32_t k = 0; k < K; ++k) out[k] = step.ref_count ? row(0)[k] : 0;
      break;
    case CoarsePredictor::kDelta:
      for (uint32_t k = 0; k < K; ++k) out[k] = row(0)[k];
      break;
    case CoarsePredictor::kAverage:
      for (uint32_t k = 0; k < K; ++k) out[k] = FloorDiv(int64_t(row(0)[k]) + row(1)[k] + 1, 2);
      break;
    case CoarsePredictor::kParallelogram: {
      // m parallelograms a + b - c, averaged with the rounding of spec A.8.3. Sums over
      // contiguous rows first (the decoder's hot loop), then the rounding.
      const uint32_t m = step.ref_count / 3;
      for (uint32_t k = 0; k < K; ++k) out[k] = 0;
      for (uint32_t i = 0; i < m; ++i) {
        const int32_t* a = row(3 * i);
        const int32_t* b = row(3 * i + 1);
        const int32_t* c = row(3 * i + 2);
        for (uint32_t k = 0; k < K; ++k) out[k] += int64_t(a[k]) + b[k] - c[k];
      }
      if (m > 1) {
        for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(out[k], m);
      }
      break;
    }
  }
}

void PredictAverage(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, int64_t* out) {
  for (uint32_t k = 0; k < K; ++k) out[k] = 0;
  for (uint32_t i = 0; i < link_size; ++i) {
    const int32_t* row = q + size_t(link[i]) * K;
    for (uint32_t k = 0; k < K; ++k) out[k] += row[k];
  }
  for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(out[k], link_size);
}

Adjacency BuildAdjacency(uint32_t vertex_count, const std::vector<Triangle>& triangles) {
  std::vector<std::vector<uint32_t>> lists(vertex_count);
  for (const Triangle& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a == b) continue;
      lists[a].push_back(b);
      lists[b].push_back(a);
    }
  }
  Adjacency adj;
  adj.offsets.reserve(vertex_count + 1);
  adj.offsets.push_back(0);
  for (auto& l : lists) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    adj.neighbours.insert(adj.neighbours.end(), l.begin(), l.end());
    adj.offsets.push_back(uint32_t(adj.neighbours.size()));
  }
  return adj;
}

void PredictLevel(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, const Adjacency& coarser,
                  int alpha, int64_t* out) {
  if (alpha == 0) {
    PredictAverage(link, link_size, q, K, out);
    return;
  }
  const int64_t n = link_size;
  for (uint32_t k = 0; k < K; ++k) {
    int64_t a = 0, c = 0;
    for (uint32_t i = 0; i < link_size; ++i) {
      const uint32_t u = link[i];
      const int64_t qu = q[size_t(u) * K + k];
      a += qu;
      const uint32_t b = coarser.offsets[u], e = coarser.offsets[u + 1];
      if (e == b) continue;
      int64_t sum = 0;
      for (uint32_t j = b; j < e; ++j) sum += q[size_t(coarser.neighbours[j]) * K + k];
      c += NeighbourhoodAverage(sum, e - b) - qu;
    }
    // round((4a - alpha c) / (4n)), half up: floor((8a - 2 alpha c + 4n) / (8n)).
    out[k] = FloorDivFast(8 * a - 2 * int64_t(alpha) * c + 4 * n, 8 * n);
  }
}

void CoarseRefs(const CoarseStep& step, const uint32_t* refs, const int32_t* residuals, uint32_t K,
                std::vector<const int32_t*>* out) {
  out->clear();
  for (uint32_t i = 0; i < step.ref_count; ++i) out->push_back(residuals + size_t(refs[i]) * K);
}

}  // namespace morphpack
