// The context model of the quantized PCA coefficients' residuals (spec A.8.4, A.16.5), shared
// by the COARSE and LEVEL codecs of both sides. Its decoding members are defined in
// coefficient_decoder.cpp (morphpack_decoder), its encoding members in coefficient_encoder.cpp
// (morphpack_encoder). The predictions are prediction/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "entropy/bit_model.h"
#include "entropy/static_tables.h"

namespace morphpack {

class RangeEncoder;      // entropy/range_encoder.h: Encode, EncodeRdo (coefficient_encoder.cpp)
class RangeDecoder;      // entropy/range_decoder.h: Decode (coefficient_decoder.cpp)
class StaticDecoder;     // entropy/static_decoder.h: DecodeStatic (coefficient_decoder.cpp)

// Residual classes: the coarse mesh, the finest level, the levels in between. They differ
// markedly in statistics (the paper's Figure 4), so each has its own contexts.
enum ResidualKind : int { kResidualCoarse = 0, kResidualFinest = 1, kResidualLevel = 2 };

// Energy class of each coefficient index (spec A.8.4): from the basis steps, which the
// encoder sets inversely to the square root of each vector's energy. Class c holds the
// vectors whose energy is 4^c to 4^(c+1) times below basis vector 0's.
std::vector<uint8_t> CoefficientClasses(const std::vector<float>& basis_steps);

class CoefficientModel {
  static constexpr int kBuckets_ = 16;

 public:
  // classes: one per coefficient index (CoefficientClasses), each < kBuckets.
  explicit CoefficientModel(const std::vector<uint8_t>& classes);

  // Residuals of one vertex, coefficient 0..K-1. `refs` point at the residual vectors of the
  // vertices its prediction used (they give the neighbourhood context, spec A.8.4).
  void Encode(RangeEncoder* enc, int kind, const int32_t* residual, const int32_t* const* refs,
              int ref_count);
  bool Decode(RangeDecoder* dec, int kind, int32_t* residual, const int32_t* const* refs,
              int ref_count);
  // Encoder only: rate-distortion quantization. For each k in turn, the residual is the
  // rounding of target[k] or that value moved one step toward zero, whichever minimises
  // (target - r)^2 + lambda * bits(r) under the context model's current state; it is kept
  // within [lo[k], hi[k]] (the decoder's coefficient bound, spec A.8), written to residual[k]
  // and coded. lambda = 0 is plain rounding.
  void EncodeRdo(RangeEncoder* enc, int kind, const double* target, const int64_t* lo, const int64_t* hi,
                 double lambda, int32_t* residual, const int32_t* const* refs, int ref_count);

  // Static-table coding (spec A.16.5): the context of coefficient k is class[k] * 4 + nb
  // (0 .. 63; the previous coefficient's class of A.8.4 is not used, so that the contexts
  // of a vertex are known before its first value), the integers coded by `dec`. The
  // adaptive contexts are neither read nor changed.
  bool DecodeStatic(StaticDecoder* dec, int32_t* residual, const int32_t* const* refs, int ref_count);
  // Encoder: while set, Encode and EncodeRdo also append every (static context, residual)
  // they code to *out, for EncodeStatic. nullptr stops.
  void Record(std::vector<StaticSymbol>* out) { record_ = out; }
  static constexpr uint32_t kStaticContexts = kBuckets_ * 4;
  // nb_class_ entry (16 * class + nb) to its static context (4 * class + nb).
  static uint32_t StaticContext(uint16_t nb_class) { return uint32_t(nb_class >> 4) * 4 + (nb_class & 15u); }

  static constexpr int kBuckets = kBuckets_;

 private:
  // Fills nb_class_ for one vertex's references; Context then reads it.
  void NeighbourClasses(const int32_t* const* refs, int ref_count);
  IntegerContext* Context(int kind, uint32_t k, int32_t previous);
  uint32_t basis_count_;
  std::vector<uint8_t> classes_;
  std::vector<IntegerContext> contexts_;  // [kind][bucket(k)][previous][neighbourhood]
  std::vector<uint16_t> class_offset_;    // 16 * classes_[k]
  std::vector<uint32_t> nb_sum_;          // scratch of NeighbourClasses
  std::vector<uint16_t> nb_class_;        // 16 * classes_[k] + neighbourhood class of k
  std::vector<StaticSymbol>* record_ = nullptr;
};


inline IntegerContext* CoefficientModel::Context(int kind, uint32_t k, int32_t previous) {
  // previous: |residual| of coefficient k-1 of the same vertex, 0/1/2+, and 3 for k = 0.
  // Branch-free: 0 for 0, 1 for +-1, 2 beyond (|previous| < 2^31 by the A.8 bounds).
  // The index is ((kind * 16 + class) * 4 + prev) * 4 + nb (spec A.8.4); nb_class_ holds
  // class * 16 + nb. Inline: it runs once per coefficient.
  const uint32_t mag = uint32_t(previous < 0 ? -previous : previous);
  const size_t prev = k == 0 ? 3 : size_t(mag > 0) + size_t(mag > 1);
  return &contexts_[size_t(kind) * kBuckets * 16 + prev * 4 + nb_class_[k]];
}

}  // namespace morphpack
