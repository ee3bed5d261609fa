#include "common/coefficient_coder.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "common/bitstream.h"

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
    : basis_count_(uint32_t(classes.size())), classes_(classes), contexts_(size_t(3) * kBuckets * 4 * 4) {
  class_offset_.reserve(classes.size());
  for (uint8_t c : classes) class_offset_.push_back(uint16_t(c * 16u));
}

void CoefficientModel::NeighbourClasses(const int32_t* const* refs, int ref_count) {
  // Class of the mean |residual| of coefficient k over the reference vertices (spec A.8.4):
  // 0 if all zero, then <= 1/2, <= 3/2, more. References outer and k inner, so that the
  // sums run over contiguous rows (this is the decoder's hot loop).
  const uint32_t K = basis_count_;
  const uint32_t n = uint32_t(ref_count);
  nb_sum_.assign(K, 0);
  uint32_t* sum = nb_sum_.data();
  // 32-bit sums of min(|r|, 2^16): exact classes while n < 2^15. A clamped term alone makes
  // 2 * sum >= 2^17 > 3n (class 3, as the exact sum would), and n terms of at most 2^16
  // cannot wrap. Half the width of 64-bit sums, so twice the lanes per vector.
  constexpr uint32_t kClamp = 1u << 16;
  if (n < (1u << 15)) {
    for (uint32_t i = 0; i < n; ++i) {
      const int32_t* row = refs[i];
      for (uint32_t k = 0; k < K; ++k) {
        // |r| in 32-bit unsigned arithmetic, exact for every i32 (-2^31 included).
        const uint32_t m = row[k] < 0 ? 0u - uint32_t(row[k]) : uint32_t(row[k]);
        sum[k] += m < kClamp ? m : kClamp;
      }
    }
    // Here sum < 2^31 and n < 2^15, so 2 * sum and 3 * n are exact in 32 bits too.
    nb_class_.resize(K);
    for (uint32_t k = 0; k < K; ++k) {
      const uint32_t sk = sum[k];
      nb_class_[k] = uint16_t(class_offset_[k] + unsigned(sk > 0) + unsigned(2 * sk > n) + unsigned(2 * sk > 3 * n));
    }
    return;
  } else {
    // Never reached by streams within the A.9 limits (a gate or link this large); kept
    // exact anyway: saturating sums give the same classes.
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t k = 0; k < K; ++k) {
        const uint64_t m = uint64_t(refs[i][k] < 0 ? -int64_t(refs[i][k]) : int64_t(refs[i][k]));
        const uint64_t t = uint64_t(sum[k]) + m;
        sum[k] = t > 0xFFFFFFFFu ? 0xFFFFFFFFu : uint32_t(t);
      }
    }
  }
  // Branch-free form of the classes above: (s > 0) + (2s > n) + (2s > 3n); all 0 for n = 0.
  // Stored with the energy class folded in (its offset in the context table), since
  // Context reads both for every coefficient.
  nb_class_.resize(K);
  const uint64_t n64 = n;
  for (uint32_t k = 0; k < K; ++k) {
    const uint64_t sk = sum[k];
    nb_class_[k] = uint16_t(class_offset_[k] + unsigned(sk > 0) + unsigned(2 * sk > n64) + unsigned(2 * sk > 3 * n64));
  }
}

void CoefficientModel::Encode(RangeEncoder* enc, int kind, const int32_t* residual,
                              const int32_t* const* refs, int ref_count) {
  NeighbourClasses(refs, ref_count);
  for (uint32_t k = 0; k < basis_count_; ++k) {
    IntegerContext* ctx = Context(kind, k, k ? residual[k - 1] : 0);
    EncodeInteger(enc, ctx, residual[k]);
    if (record_) record_->push_back({StaticContext(nb_class_[k]), residual[k]});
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
    if (record_) record_->push_back({StaticContext(nb_class_[k]), residual[k]});
  }
}

bool CoefficientModel::Decode(RangeDecoder* dec, int kind, int32_t* residual,
                              const int32_t* const* refs, int ref_count) {
  NeighbourClasses(refs, ref_count);
  // A local copy of the decoder: its range and code stay in registers across the K
  // integers instead of being stored after every bit (the context stores could alias them).
  RangeDecoder local = *dec;
  // Context(kind, k, residual[k - 1]) with the previous class kept in a register rather
  // than read back from the residual just stored: the same index, spec A.8.4.
  IntegerContext* const base = &contexts_[size_t(kind) * kBuckets * 16];
  const uint16_t* nb = nb_class_.data();
  size_t prev = 3;
  bool ok = true;
  for (uint32_t k = 0; k < basis_count_ && ok; ++k) {
    int32_t v = 0;
    ok = DecodeInteger(&local, base + prev * 4 + nb[k], &v);
    residual[k] = v;
    const uint32_t mag = uint32_t(v < 0 ? -int64_t(v) : int64_t(v));
    prev = size_t(mag > 0) + size_t(mag > 1);
  }
  *dec = local;
  return ok;
}

bool CoefficientModel::DecodeStatic(StaticDecoder* dec, int32_t* residual, const int32_t* const* refs,
                                    int ref_count) {
  NeighbourClasses(refs, ref_count);
  const uint16_t* nb = nb_class_.data();
  const uint32_t K = basis_count_;
  // The per-value state in a local for the K values (StaticDecoder::Cursor). Two passes:
  // the tokens first (the contexts are all known from the neighbourhood, so the two rANS
  // states run as two independent chains), then their escapes and signs from the raw bits.
  StaticDecoder::Cursor cur = dec->cursor();
  for (uint32_t k = 0; k < K; ++k) residual[k] = int32_t(dec->Token(&cur, StaticContext(nb[k])));
  for (uint32_t k = 0; k < K; ++k) residual[k] = StaticDecoder::Value(&cur, uint32_t(residual[k]));
  dec->set_cursor(cur);
  return !StaticDecoder::Failed(cur);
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
      if (m <= 16 && K <= kMaxBasis) {
        // |q| <= 2^24 (A.8.2), so each a + b - c is below 3 * 2^24 in magnitude and 16 of
        // them below 2^30: the sums are exact in 32 bits, which vectorise without the
        // 64-bit sign extensions (the usual case: a vertex has a handful of gates). The
        // scratch is on the stack (4 KiB, K <= kMaxBasis in every valid stream): no
        // allocation per vertex, no per-thread state (which the WebAssembly build lacks).
        int32_t acc[kMaxBasis];
        for (uint32_t k = 0; k < K; ++k) acc[k] = 0;
        for (uint32_t i = 0; i < m; ++i) {
          const int32_t* a = row(3 * i);
          const int32_t* b = row(3 * i + 1);
          const int32_t* c = row(3 * i + 2);
          for (uint32_t k = 0; k < K; ++k) acc[k] += a[k] + b[k] - c[k];
        }
        if (m > 1) {
          for (uint32_t k = 0; k < K; ++k) out[k] = NeighbourhoodAverage(acc[k], m);
        } else {
          for (uint32_t k = 0; k < K; ++k) out[k] = acc[k];
        }
        break;
      }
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
  // Both directions of every edge, bucketed by their first vertex (a counting sort into one
  // flat array), then each bucket sorted and deduplicated in place: no list per vertex.
  Adjacency adj;
  std::vector<uint32_t> start(size_t(vertex_count) + 1, 0);
  for (const Triangle& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a == b) continue;
      start[a + 1]++;
      start[b + 1]++;
    }
  }
  for (uint32_t v = 0; v < vertex_count; ++v) start[v + 1] += start[v];
  std::vector<uint32_t> all(start[vertex_count]);
  std::vector<uint32_t> fill(start.begin(), start.end() - 1);
  for (const Triangle& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[size_t(e)], b = t[size_t((e + 1) % 3)];
      if (a == b) continue;
      all[fill[a]++] = b;
      all[fill[b]++] = a;
    }
  }
  adj.offsets.resize(size_t(vertex_count) + 1);
  adj.offsets[0] = 0;
  uint32_t out = 0;
  for (uint32_t v = 0; v < vertex_count; ++v) {
    auto first = all.begin() + std::ptrdiff_t(start[v]), last = all.begin() + std::ptrdiff_t(start[v + 1]);
    std::sort(first, last);
    last = std::unique(first, last);
    for (auto it = first; it != last; ++it) all[out++] = *it;  // out <= start[v]: never ahead
    adj.offsets[v + 1] = out;
  }
  all.resize(out);
  adj.neighbours = std::move(all);
  return adj;
}

LevelLaplacians::LevelLaplacians(const Adjacency& coarser, const int32_t* q, uint32_t K, uint32_t vertex_count,
                                 size_t expected_rows)
    : coarser_(coarser), q_(q), K_(K), vertex_count_(vertex_count), expected_rows_(expected_rows) {}

const int64_t* LevelLaplacians::Row(uint32_t u) {
  if (slot_.empty()) {
    // Allocated on the first request: a level decoded with alpha = 0 never asks.
    slot_.assign(vertex_count_, kNone);
    rows_.reserve(std::min<size_t>(expected_rows_, vertex_count_) * K_);
  }
  uint32_t slot = slot_[u];
  if (slot == kEmpty) return nullptr;
  if (slot == kNone) {
    const uint32_t b = coarser_.offsets[u], e = coarser_.offsets[u + 1];
    if (e == b) {
      slot_[u] = kEmpty;
      return nullptr;
    }
    slot = slot_[u] = uint32_t(rows_.size() / K_);
    rows_.resize(rows_.size() + K_, 0);
    int64_t* row = rows_.data() + size_t(slot) * K_;
    for (uint32_t j = b; j < e; ++j) {
      const int32_t* w = q_ + size_t(coarser_.neighbours[j]) * K_;
      for (uint32_t k = 0; k < K_; ++k) row[k] += w[k];
    }
    const int32_t* qu = q_ + size_t(u) * K_;
    for (uint32_t k = 0; k < K_; ++k) row[k] = NeighbourhoodAverage(row[k], e - b) - int64_t(qu[k]);
  }
  return rows_.data() + size_t(slot) * K_;
}

void PredictLevel(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, LevelLaplacians* laplacians,
                  int alpha, int64_t* out) {
  // K = 0 (spec A.1.1) predicts nothing; LevelLaplacians::Row divides by K.
  if (alpha == 0 || K == 0) {
    PredictAverage(link, link_size, q, K, out);
    return;
  }
  // a = sum of the link's values, c = sum of their Laplacians; integer sums, so the order
  // of the spec's per-k loop does not matter. out holds a first, then the prediction.
  const int64_t n = link_size;
  int64_t* c = laplacians->ZeroedScratch();
  for (uint32_t k = 0; k < K; ++k) out[k] = 0;
  for (uint32_t i = 0; i < link_size; ++i) {
    const int32_t* row = q + size_t(link[i]) * K;
    for (uint32_t k = 0; k < K; ++k) out[k] += row[k];
    const int64_t* lap = laplacians->Row(link[i]);
    if (lap == nullptr) continue;
    for (uint32_t k = 0; k < K; ++k) c[k] += lap[k];
  }
  // round((4a - alpha c) / (4n)), half up: floor((8a - 2 alpha c + 4n) / (8n)).
  for (uint32_t k = 0; k < K; ++k) out[k] = FloorDivFast(8 * out[k] - 2 * int64_t(alpha) * c[k] + 4 * n, 8 * n);
}

void CoarseRefs(const CoarseStep& step, const uint32_t* refs, const int32_t* residuals, uint32_t K,
                std::vector<const int32_t*>* out) {
  out->clear();
  for (uint32_t i = 0; i < step.ref_count; ++i) out->push_back(residuals + size_t(refs[i]) * K);
}

}  // namespace morphpack
