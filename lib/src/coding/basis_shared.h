// Coding of the mean trajectory and the PCA basis (spec A.5).
//
// Each vector (the mean, then basis vectors 0..K-1, each 3F values: x of every frame, then
// y, then z) has its own quantization step and a temporal predictor of order 0, 1 or 2 run
// separately along each axis: the vectors are smooth in time, and their energies differ by
// orders of magnitude, so each gets the step that balances its share of the error.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace morphpack {

struct QuantizedBasis {
  uint32_t frame_count = 0;
  uint32_t basis_count = 0;
  // Vector 0 is the mean; vector 1 + k is basis vector k. Each has 3F quantized values.
  std::vector<float> steps;     // basis_count + 1
  std::vector<uint8_t> orders;  // basis_count + 1, predictor order 0..2
  std::vector<int32_t> values;  // (basis_count + 1) * 3F
};

constexpr int32_t kMaxBasisQuantized = 1 << 28;

// Dequantized value of vector i, element j: (float)((double)q * (double)step), spec A.5.3.
void DequantizeBasis(const QuantizedBasis& basis, std::vector<float>* mean, std::vector<float>* vectors);

// The temporal predictor of value f of one axis (spec A.5.2) and the two parts of its context.
inline int64_t BasisPredict(const int32_t* axis, uint32_t f, uint8_t order) {
  if (order == 0 || f == 0) return 0;
  if (order == 1 || f == 1) return axis[f - 1];
  return 2 * int64_t(axis[f - 1]) - axis[f - 2];
}

inline int BasisVectorClass(size_t i) {
  // The mean, then basis vectors grouped by energy rank.
  if (i == 0) return 0;
  size_t k = i - 1;
  if (k < 2) return 1;
  if (k < 4) return 2;
  if (k < 8) return 3;
  if (k < 16) return 4;
  if (k < 32) return 5;
  return 6;
}
constexpr int kBasisClasses = 7;

inline int BasisPreviousClass(int32_t r) {
  // 0, 1, 2 for 2..4, 3 beyond (A.5.2), branch-free: it runs once per value.
  const uint32_t a = uint32_t(std::abs(int64_t(r)));
  return int(a > 0) + int(a > 1) + int(a > 4);
}

}  // namespace morphpack
