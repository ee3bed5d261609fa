// Coding of the quantized PCA coefficient vectors (spec A.8): integer predictions with exact
// rounding, and the context model of their residuals.
#pragma once

#include <cstdint>
#include <vector>

#include "common/range_coder.h"
#include "common/static_coder.h"

namespace morphpack {

// floor(a / b) for b > 0, on any sign of a.
inline int64_t FloorDiv(int64_t a, int64_t b) {
  int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

// floor(a / b) for b > 0 through one double division, which is exact for |a| < 2^52: a and b
// convert exactly; if b divides a the quotient is exact, otherwise a / b lies at least 1/b
// from every integer while the division's rounding error is at most |a / b| 2^-53 < 1/b.
// The decoder divides once per coefficient; an integer division costs several times more.
inline int64_t FloorDivFast(int64_t a, int64_t b) {
  constexpr int64_t kExact = int64_t(1) << 52;
  if (a < kExact && a > -kExact) {
    const double x = double(a) / double(b);
    const int64_t t = int64_t(x);  // truncation toward zero, then down for negatives
    return double(t) > x ? t - 1 : t;
  }
  return FloorDiv(a, b);
}

// Neighbourhood average, rounded half up: floor((2*sum + n) / (2n)) (spec A.8.3).
inline int32_t NeighbourhoodAverage(int64_t sum, int64_t n) {
  return int32_t(FloorDivFast(2 * sum + n, 2 * n));
}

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

#include "common/topology.h"

namespace morphpack {

// Prediction of a coarse vertex's K quantized coefficients from already decoded vertices
// (spec A.7.2), written to out. q is the V x K matrix, vertex-major.
void PredictCoarse(const CoarseStep& step, const uint32_t* refs, const int32_t* q, uint32_t K, int64_t* out);
// Neighbourhood-average prediction from the link (spec A.8.3).
void PredictAverage(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, int64_t* out);
// Neighbour lists of the mesh at one level (sorted, unique), for the Laplacian correction.
struct Adjacency {
  std::vector<uint32_t> offsets;  // V + 1
  std::vector<uint32_t> neighbours;
};
Adjacency BuildAdjacency(uint32_t vertex_count, const std::vector<Triangle>& triangles);

// The umbrella Laplacians na(N_s(u), k) - q[u][k] of the vertices of M_s (spec A.8.3), each
// computed once, on first use, over contiguous rows. Valid while the rows of M_s's vertices
// do not change, which holds during one LEVEL section (a level writes only the rows of the
// vertices it re-inserts, none of which is in M_s); every link vertex is in several links.
class LevelLaplacians {
 public:
  // expected_rows: an upper bound on the vertices asked for (a level's link entries).
  LevelLaplacians(const Adjacency& coarser, const int32_t* q, uint32_t K, uint32_t vertex_count, size_t expected_rows);
  // The K values of u, or nullptr when N_s(u) is empty (it then adds nothing).
  const int64_t* Row(uint32_t u);
  // K zeros for PredictLevel's Laplacian sums (no allocation per vertex).
  int64_t* ZeroedScratch() {
    scratch_.assign(K_, 0);
    return scratch_.data();
  }

 private:
  const Adjacency& coarser_;
  const int32_t* q_;
  uint32_t K_;
  uint32_t vertex_count_;
  size_t expected_rows_;
  std::vector<uint32_t> slot_;  // per vertex: its row in rows_, kNone or kEmpty; built by Row
  std::vector<int64_t> rows_;
  std::vector<int64_t> scratch_;
  static constexpr uint32_t kNone = 0xFFFFFFFFu, kEmpty = 0xFFFFFFFEu;
};

// Prediction of a vertex re-inserted at a level (spec A.8.3): the neighbourhood average of
// its link, corrected by alpha/4 of the link's own mean Laplacian in the coarser mesh
// (the umbrella average is biased by the curvature of the field; the coarser mesh measures
// it). alpha = 0 is the plain average of the paper, and then `laplacians` is not used.
void PredictLevel(const uint32_t* link, uint32_t link_size, const int32_t* q, uint32_t K, LevelLaplacians* laplacians,
                  int alpha, int64_t* out);
constexpr int kMaxLevelAlpha = 4;

// Residual vectors that give the context of a coarse vertex (its prediction's references).
void CoarseRefs(const CoarseStep& step, const uint32_t* refs, const int32_t* residuals, uint32_t K,
                std::vector<const int32_t*>* out);

// Grouping coding context of an eligible vertex at a step (spec A.6.4).
inline int GroupingContext(uint32_t step, size_t cycle_size) {
  uint32_t s = step - 1 < 3 ? step - 1 : 3;
  size_t d = cycle_size - 3 < 3 ? cycle_size - 3 : 3;
  return int(s * 4 + d);
}
constexpr int kGroupingContexts = 16;

}  // namespace morphpack
