// Static-table residual coding (spec A.16, bitstream 1.2, HEADER flag bit 1).
//
// The integers of BASIS, COARSE and LEVEL, in the order and with the predictions of the
// adaptive coding (A.4.5), coded for a decoder that does less work per value: each integer is
// a token (magnitudes 0 .. 7, magnitude classes up to 1023, an escape) coded by rANS with four
// interleaved states from a frequency table per context that the section carries, plus raw
// bits (a class's low bits, an escape, the sign of a non-zero value). A rANS step is a table
// row, a multiply and at most one 16-bit read, on one of four independent chains, against one
// adaptive binary decision per bit of the binarization on a single chain; the price is the
// tables and the lost adaptation, measured in docs/codec-results.md ("Static tables").
#pragma once

#include <cstdint>

namespace morphpack {

constexpr uint32_t kStaticTokens = 16;      // token 15: |v| >= 1024, escape in the raw bits
constexpr uint32_t kStaticScaleBits = 12;   // frequencies sum to 2^12
constexpr uint32_t kStaticScale = 1u << kStaticScaleBits;
constexpr uint32_t kStaticStates = 4;           // interleaved rANS states: four independent chains
constexpr uint32_t kStaticStateLow = 1u << 16;  // rANS states lie in [2^16, 2^32), 16-bit renormalisation
constexpr uint32_t kStaticDirectTokens = 8;     // tokens 0 .. 7: the magnitude itself
constexpr uint32_t kStaticEscapeBase = 1024;    // token 15: magnitude 1024 + (2^e + bits) - 1
constexpr uint32_t kStaticMaxEscapeBits = 28;   // so |v| < 2^29 + 1024

struct StaticSymbol {
  uint32_t context;
  int32_t value;
};

}  // namespace morphpack
