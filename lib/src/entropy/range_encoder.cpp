#include "entropy/range_encoder.h"

#include <cmath>

namespace morphpack {

namespace {
constexpr uint32_t kTop = 1u << 24;
}

double BitModel::Cost(int bit) const {
  // -log2(p / 4096) for every 12-bit probability: the encoder's rate estimates call this in
  // their inner loop (rate-distortion quantization), where log2 itself would dominate.
  static const std::vector<double> kTable = [] {
    std::vector<double> t(4097, 0.0);
    for (int p = 1; p <= 4096; ++p) t[size_t(p)] = -std::log2(double(p) / 4096.0);
    return t;
  }();
  const uint32_t p0 = P12();
  return kTable[bit ? 4096 - p0 : p0];
}

void RangeEncoder::ShiftLow() {
  // Carry propagation: bytes equal to 0xFF wait in cache_size_ until the carry is known.
  if (uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
    uint8_t carry = uint8_t(low_ >> 32);
    uint8_t temp = cache_;
    do {
      out_->push_back(uint8_t(temp + carry));
      temp = 0xFF;
    } while (--cache_size_ != 0);
    cache_ = uint8_t(low_ >> 24);
  }
  cache_size_++;
  low_ = (low_ & 0x00FFFFFFu) << 8;
}

void RangeEncoder::Encode(BitModel* model, int bit) {
  uint32_t bound = (range_ >> 12) * model->P12();
  if (bit == 0) {
    range_ = bound;
  } else {
    low_ += bound;
    range_ -= bound;
  }
  model->Update(bit);
  while (range_ < kTop) {
    range_ <<= 8;
    ShiftLow();
  }
}

void RangeEncoder::EncodeDirect(uint32_t value, int bit_count) {
  for (int i = bit_count - 1; i >= 0; --i) {
    range_ >>= 1;
    if ((value >> i) & 1u) low_ += range_;
    while (range_ < kTop) {
      range_ <<= 8;
      ShiftLow();
    }
  }
}

void RangeEncoder::Finish() {
  for (int i = 0; i < 5; ++i) ShiftLow();
}

void EncodeInteger(RangeEncoder* enc, IntegerContext* ctx, int32_t value) {
  enc->Encode(&ctx->zero, value == 0 ? 0 : 1);
  if (value == 0) return;
  enc->Encode(&ctx->sign, value < 0 ? 1 : 0);
  uint32_t magnitude = uint32_t(value < 0 ? -int64_t(value) : int64_t(value)) - 1;
  for (int i = 0; i < IntegerContext::kUnaryLimit; ++i) {
    int more = magnitude > uint32_t(i) ? 1 : 0;
    enc->Encode(&ctx->unary[i], more);
    if (!more) return;
  }
  // Exp-Golomb of rest = magnitude - kUnaryLimit: prefix of n ones then a zero (adaptive),
  // then the n low bits of (rest + 1) below its leading one (equiprobable).
  uint32_t rest = magnitude - IntegerContext::kUnaryLimit + 1;
  int n = 0;
  while ((rest >> (n + 1)) != 0) ++n;
  for (int i = 0; i < n; ++i) enc->Encode(&ctx->escape[i], 1);
  enc->Encode(&ctx->escape[n], 0);
  enc->EncodeDirect(rest & ((1u << n) - 1u), n);
}

double IntegerCost(const IntegerContext& ctx, int32_t value) {
  double bits = ctx.zero.Cost(value == 0 ? 0 : 1);
  if (value == 0) return bits;
  bits += ctx.sign.Cost(value < 0);
  uint32_t magnitude = uint32_t(value < 0 ? -int64_t(value) : int64_t(value)) - 1;
  for (int i = 0; i < IntegerContext::kUnaryLimit; ++i) {
    int more = magnitude > uint32_t(i) ? 1 : 0;
    bits += ctx.unary[i].Cost(more);
    if (!more) return bits;
  }
  uint32_t rest = magnitude - IntegerContext::kUnaryLimit + 1;
  int n = 0;
  while ((rest >> (n + 1)) != 0) ++n;
  return bits + 2.0 * n + 1.0;
}

}  // namespace morphpack
