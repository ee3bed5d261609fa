// Coding of the mean trajectory and the PCA basis (spec A.5).
//
// Each vector (the mean, then basis vectors 0..K-1, each 3F values: x of every frame, then
// y, then z) has its own quantization step and a temporal predictor of order 0, 1 or 2 run
// separately along each axis: the vectors are smooth in time, and their energies differ by
// orders of magnitude, so each gets the step that balances its share of the error.
#pragma once

#include <cstdint>
#include <string>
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

// static_tables: the values part is coded as spec A.16 (bitstream 1.2, HEADER flag bit 1)
// instead of with the range coder of A.4; the same contexts either way (A.5.2).
std::vector<uint8_t> EncodeBasisPayload(const QuantizedBasis& basis, bool static_tables = false);
// Returns 0 or a negative mpk_result; basis->frame_count and basis_count must be set.
int DecodeBasisPayload(const uint8_t* data, size_t size, QuantizedBasis* basis, std::string* message,
                       bool static_tables = false);

// Dequantized value of vector i, element j: (float)((double)q * (double)step), spec A.5.3.
void DequantizeBasis(const QuantizedBasis& basis, std::vector<float>* mean, std::vector<float>* vectors);

// Chooses the predictor order with the smallest sum of absolute residuals (encoder side).
uint8_t ChooseBasisOrder(const int32_t* values, uint32_t frame_count);

}  // namespace morphpack
