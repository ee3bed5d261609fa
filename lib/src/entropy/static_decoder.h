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

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "entropy/static_tables.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace morphpack {

// MSB-first bit reader over a byte range (A.16.2): the tables and the raw bits.
class StaticBitReader {
 public:
  void Reset(const uint8_t* data, size_t size) {
    p_ = data;
    end_ = data + size;
    size_ = size;
    bits_ = 0;
    count_ = 0;
    consumed_ = 0;
    failed_ = false;
  }
  // n in 1 .. 32. Past the end: failed, and the value is meaningless.
  uint32_t Read(uint32_t n) {
    if (count_ < n) Refill();
    if (count_ < n) {
      failed_ = true;
      count_ = 64;  // keep going without reading; the section is rejected
    }
    const uint32_t v = uint32_t(bits_ >> (64 - n));
    bits_ <<= n;
    count_ -= n;
    consumed_ += n;
    return v;
  }
  uint32_t Bit() { return Read(1); }
  // One bit if n == 1, none if n == 0; arithmetic on n rather than a branch (n is as good
  // as random: whether a value is zero).
  uint32_t BitIf(uint32_t n) {
    if (count_ == 0) Refill();
    const uint32_t missing = n & uint32_t(count_ == 0);
    failed_ = failed_ || missing != 0;
    const uint32_t take = n & ~missing;
    const uint32_t v = uint32_t(bits_ >> 63) & take;
    bits_ <<= take;
    count_ -= take;
    consumed_ += take;
    return v;
  }
  bool Failed() const { return failed_; }
  // A.16-3: every byte holds consumed bits, and the padding bits of the last are zero.
  bool AtExactEnd() const {
    if (failed_) return false;
    if ((consumed_ + 7) / 8 != size_) return false;
    const uint32_t pad = uint32_t((8 - consumed_ % 8) % 8);
    if (pad == 0) return true;
    // The last byte has been loaded (consumed_ > 8 * (size_ - 1)): its low `pad` bits are
    // the top of the buffer.
    return (bits_ >> (64 - pad)) == 0;
  }

 private:
  void Refill() {
    while (count_ <= 56 && p_ < end_) {
      bits_ |= uint64_t(*p_++) << (56 - count_);
      count_ += 8;
    }
  }
  const uint8_t* p_ = nullptr;
  const uint8_t* end_ = nullptr;
  size_t size_ = 0;
  uint64_t bits_ = 0;
  uint32_t count_ = 0;
  uint64_t consumed_ = 0;
  bool failed_ = false;
};

class StaticDecoder {
 public:
  // Reads the section's sizes and tables (A.16.1, A.16.2) and the two rANS states. On an
  // invalid payload returns a negative mpk_result and sets *message (without the section
  // name; the caller adds it).
  int Init(const uint8_t* data, size_t size, uint32_t context_count, std::string* message);

  // The state that changes per value, kept apart so that a decoding loop can hold it in a
  // local (registers) rather than in the object, which the stores of decoded values could
  // alias: `cursor()` to start, `set_cursor()` when done.
  struct Cursor {
    // x[0]: the state of the next value; value j uses state j mod 4 (A.16.3), so the
    // states rotate by one place per value.
    uint32_t x[kStaticStates] = {};
    const uint8_t* rans = nullptr;
    const uint8_t* rans_end = nullptr;
    StaticBitReader raw;
    bool rans_failed = false;
    bool escape_too_long = false;
  };
  Cursor cursor() const { return cursor_; }
  void set_cursor(const Cursor& c) { cursor_ = c; }

  // The token of the next value, in context c (A.16.3): the rANS step alone. Inline: it
  // runs once per coefficient. Failures are sticky in the cursor; callers test Failed()
  // once per group of values (every read stays within the payload meanwhile).
  uint32_t Token(Cursor* cur, uint32_t c) const {
    const Table& t = tables_[c];
    uint32_t x = cur->x[0];
    const uint32_t slot = x & (kStaticScale - 1);
    const uint32_t s = Symbol(t, slot);
    x = uint32_t(t.freq[s]) * (x >> kStaticScaleBits) + slot - t.start[s];
    // x >= freq * 2^4 >= 16 here, so one 16-bit word always brings it back to [2^16, 2^32).
    // Branch-free: about one value in three needs a word, at random.
    const bool renorm = x < kStaticStateLow;
    const bool have = cur->rans_end - cur->rans >= 2;
    const uint32_t word = have ? uint32_t(cur->rans[0]) | uint32_t(cur->rans[1]) << 8 : 0u;
    cur->rans_failed |= renorm && !have;
    x = renorm ? (x << 16) | word : x;
    cur->rans += (renorm && have) ? 2 : 0;
    // The next value uses the next state.
    for (uint32_t i = 0; i + 1 < kStaticStates; ++i) cur->x[i] = cur->x[i + 1];
    cur->x[kStaticStates - 1] = x;
    return s;
  }
  // The value of token s (A.16.3): tokens 0 .. 7 are magnitudes, 8 .. 14 magnitude classes
  // [2^(s-5), 2^(s-4)) with s - 5 extra bits, 15 an escape (a 5-bit length e <= 28, e bits);
  // then the sign of a non-zero value. Each a single read: no bit-at-a-time loop.
  static int32_t Value(Cursor* cur, uint32_t s) {
    uint32_t magnitude = s;
    if (s >= kStaticDirectTokens) {
      if (s < kStaticTokens - 1) {
        const uint32_t n = s - 5;
        magnitude = (1u << n) + cur->raw.Read(n);
      } else {
        const uint32_t e = cur->raw.Read(5);
        if (e > kStaticMaxEscapeBits) {
          cur->escape_too_long |= !cur->raw.Failed();
          return 0;
        }
        const uint32_t rest = e ? ((1u << e) | cur->raw.Read(e)) : 1u;
        magnitude = kStaticEscapeBase + rest - 1;
      }
    }
    // The sign of a non-zero value, branch-free (zero or not is as good as random).
    const uint32_t negative = cur->raw.BitIf(uint32_t(s != 0));
    return int32_t((magnitude ^ (0u - negative)) + negative);
  }
  static bool Failed(const Cursor& cur) { return cur.rans_failed || cur.raw.Failed() || cur.escape_too_long; }
  // One value: Token then Value.
  bool Decode(Cursor* cur, uint32_t c, int32_t* value) const {
    *value = Value(cur, Token(cur, c));
    return !Failed(*cur);
  }
  bool Decode(uint32_t c, int32_t* value) { return Decode(&cursor_, c, value); }

  // A.16-4 .. A.16-6 after the last symbol; negative mpk_result on failure.
  int Finish(std::string* message) const;
  // Why the last Decode failed, as a negative mpk_result, and its message.
  int Error(std::string* message) const;

 private:
  // One cache line per context: the token of a slot is found by comparing the slot with
  // the 16 cumulative starts (no 4 KB slot table per context, which would not stay in cache
  // for the 256 contexts of a section).
  struct alignas(64) Table {
    uint16_t start[kStaticTokens] = {};  // cumulative; absent tokens have freq 0
    uint16_t freq[kStaticTokens] = {};
  };
  // The token s with start[s] <= slot < start[s] + freq[s]: the number of t in 1 .. 15
  // with start[t] <= slot, as starts never decrease and an absent token's interval is empty.
  static uint32_t Symbol(const Table& t, uint32_t slot) {
#if defined(__SSE2__)
    const __m128i v = _mm_set1_epi16(int16_t(slot));
    const __m128i a = _mm_cmpgt_epi16(_mm_load_si128(reinterpret_cast<const __m128i*>(t.start)), v);
    const __m128i b = _mm_cmpgt_epi16(_mm_load_si128(reinterpret_cast<const __m128i*>(t.start + 8)), v);
    // Bit t set where start[t] > slot: a run from the token after s to 15.
    const uint32_t mask = uint32_t(_mm_movemask_epi8(_mm_packs_epi16(a, b))) | 0x10000u;
    return uint32_t(__builtin_ctz(mask)) - 1;
#else
    uint32_t s = 0;
    for (uint32_t k = 1; k < kStaticTokens; ++k) s += t.start[k] <= slot ? 1u : 0u;
    return s;
#endif
  }
  std::vector<Table> tables_;
  Cursor cursor_;
};

}  // namespace morphpack
