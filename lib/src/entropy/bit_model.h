// The adaptive models of the binary range coder (spec A.4.2, A.4.5), shared by its encoder
// (range_encoder.h) and decoder (range_decoder.h).
#pragma once

#include <cstdint>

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

}  // namespace morphpack
