// Adaptive binary range coder, encoder half (spec A.4): what range_decoder.h reads.
#pragma once

#include <cstdint>
#include <vector>

#include "entropy/bit_model.h"

namespace morphpack {

class RangeEncoder {
 public:
  explicit RangeEncoder(std::vector<uint8_t>* out) : out_(out) {}
  void Encode(BitModel* model, int bit);
  // Equiprobable bits, most significant first.
  void EncodeDirect(uint32_t value, int bit_count);
  // Writes the final bytes; the encoder must not be used afterwards.
  void Finish();

 private:
  void ShiftLow();
  std::vector<uint8_t>* out_;
  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
};

void EncodeInteger(RangeEncoder* enc, IntegerContext* ctx, int32_t value);
// Estimated cost in bits of coding value with ctx, without changing ctx.
double IntegerCost(const IntegerContext& ctx, int32_t value);

}  // namespace morphpack
