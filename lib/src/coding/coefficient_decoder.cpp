// The decoder half of the coefficient model (spec A.8.4, A.16.5): residuals of one vertex
// from the adaptive range coder or the static tables. NeighbourClasses lives here, next to
// its hottest caller.
#include "coding/coefficient_model.h"

#include "entropy/range_decoder.h"
#include "entropy/static_decoder.h"

namespace morphpack {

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
