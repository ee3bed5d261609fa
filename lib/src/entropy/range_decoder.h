// Adaptive binary range coder (spec A.4).
//
// A carry-propagating range coder in the LZMA family: 32-bit range, 12-bit probabilities,
// and bit models that mix a fast and a slow adaptation rate. The decoder reads exactly the
// bytes the encoder wrote, so a section that is cut short or has bytes left over is detected
// (spec A.4.4).
#pragma once

#include <cstddef>
#include <cstdint>

#include "entropy/bit_model.h"

namespace morphpack {

class RangeDecoder {
 public:
  // Reads the 5 initial bytes; the first must be 0 (spec A.4.1), else Corrupt() is set.
  RangeDecoder(const uint8_t* data, size_t size);
  // Inline: the residual decoder spends most of its time here (docs/benchmark.md).
  int Decode(BitModel* model) {
    const uint32_t bound = (range_ >> 12) * model->P12Unclamped();
    int bit;
    if (code_ < bound) {
      range_ = bound;
      bit = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      bit = 1;
    }
    model->Update(bit);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      code_ = (code_ << 8) | Next();
    }
    // A valid stream keeps code < range; anything else is corrupt (and would decode garbage).
    if (code_ >= range_) corrupt_ = true;
    return bit;
  }
  // Inline as well, so that a decoder copied into a local (CoefficientModel::Decode) stays
  // in registers: an out-of-line call would take its address.
  uint32_t DecodeDirect(int bit_count) {
    uint32_t value = 0;
    for (int i = 0; i < bit_count; ++i) {
      range_ >>= 1;
      const uint32_t bit = code_ >= range_ ? 1u : 0u;
      if (bit) code_ -= range_;
      value = (value << 1) | bit;
      while (range_ < (1u << 24)) {
        range_ <<= 8;
        code_ = (code_ << 8) | Next();
      }
      if (code_ >= range_) corrupt_ = true;
    }
    return value;
  }
  // True once the decoder needed a byte past the end (Truncated()) or saw a state no
  // encoder produces (Corrupt()).
  bool Failed() const { return failed_ || corrupt_; }
  bool Truncated() const { return failed_; }
  bool Corrupt() const { return corrupt_; }
  // True when every byte was consumed and none was missing: the section ended exactly.
  bool AtExactEnd() const { return !Failed() && pos_ == size_; }
  size_t Position() const { return pos_; }

 private:
  uint8_t Next() {
    if (pos_ < size_) return data_[pos_++];
    failed_ = true;
    return 0;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint32_t code_ = 0;
  bool failed_ = false;
  bool corrupt_ = false;
};

// Returns false on a value that cannot be represented (escape too long): a corrupt stream.
// Inline for the same reason as RangeDecoder::Decode.
inline bool DecodeInteger(RangeDecoder* dec, IntegerContext* ctx, int32_t* value) {
  if (dec->Decode(&ctx->zero) == 0) {
    *value = 0;
    return !dec->Failed();
  }
  int negative = dec->Decode(&ctx->sign);
  uint32_t magnitude = 0;
  int i = 0;
  for (; i < IntegerContext::kUnaryLimit; ++i) {
    if (!dec->Decode(&ctx->unary[i])) break;
  }
  magnitude = uint32_t(i);
  if (i == IntegerContext::kUnaryLimit) {
    int n = 0;
    while (dec->Decode(&ctx->escape[n])) {
      if (++n > IntegerContext::kMaxEscapeBits - 1) return false;  // spec A.4.5: invalid
    }
    uint32_t rest = (1u << n) | dec->DecodeDirect(n);
    magnitude = uint32_t(IntegerContext::kUnaryLimit) + rest - 1;
  }
  int64_t v = int64_t(magnitude) + 1;
  *value = int32_t(negative ? -v : v);
  return !dec->Failed();
}
}  // namespace morphpack
