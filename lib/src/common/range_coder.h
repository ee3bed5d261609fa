// Adaptive binary range coder (spec A.4).
//
// A carry-propagating range coder in the LZMA family: 32-bit range, 12-bit probabilities,
// and bit models that mix a fast and a slow adaptation rate. The decoder reads exactly the
// bytes the encoder wrote, so a section that is cut short or has bytes left over is detected
// (spec A.4.4).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace morphpack {

// Probability that the next bit is 0, kept at two adaptation speeds (shift 4 and shift 7)
// and averaged: the fast one follows local statistics, the slow one is precise on long
// stationary runs. Spec A.4.2 gives the exact update.
struct BitModel {
  uint16_t fast = 1u << 15;
  uint16_t slow = 1u << 15;

  uint32_t P12() const {
    uint32_t p = (uint32_t(fast) + uint32_t(slow)) >> 5;
    return p < 1 ? 1 : (p > 4095 ? 4095 : p);
  }
  // P12 without its clamp, for the decoder's hot loop: the updates keep fast in 15..65521
  // and slow in 127..65409 from their initial 0x8000 (spec A.4.2), so the sum >> 5 is
  // always in 4..4091 and the clamp never acts; the two give the same value for every
  // state a BitModel can reach.
  uint32_t P12Unclamped() const { return (uint32_t(fast) + uint32_t(slow)) >> 5; }
  void Update(int bit) {
    if (bit) {
      fast = uint16_t(fast - (fast >> 4));
      slow = uint16_t(slow - (slow >> 7));
    } else {
      fast = uint16_t(fast + ((65536u - fast) >> 4));
      slow = uint16_t(slow + ((65536u - slow) >> 7));
    }
  }
  // Cost of coding `bit` with this model, in bits (for encoder-side estimates).
  double Cost(int bit) const;
};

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

// Integer binarization over adaptive contexts (spec A.4.5): zero flag, sign, unary
// magnitude up to kUnaryLimit, then an Exp-Golomb escape with adaptive prefix bits.
struct IntegerContext {
  static constexpr int kUnaryLimit = 14;
  static constexpr int kMaxEscapeBits = 28;
  BitModel zero;
  BitModel sign;
  BitModel unary[kUnaryLimit];
  BitModel escape[kMaxEscapeBits + 1];
};

void EncodeInteger(RangeEncoder* enc, IntegerContext* ctx, int32_t value);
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
// Estimated cost in bits of coding value with ctx, without changing ctx.
double IntegerCost(const IntegerContext& ctx, int32_t value);

}  // namespace morphpack
