#include "entropy/static_encoder.h"

#include <algorithm>
#include <cstring>

#include "morphpack/morphpack.h"

namespace morphpack {

namespace {

// MSB-first bit writer, the counterpart of StaticBitReader; the last byte is padded with
// zero bits.
class BitWriter {
 public:
  void Put(uint32_t value, uint32_t n) {  // n in 0 .. 32, most significant first
    for (uint32_t i = n; i-- > 0;) {
      acc_ = uint8_t((acc_ << 1) | ((value >> i) & 1u));
      if (++fill_ == 8) {
        bytes_.push_back(acc_);
        acc_ = 0;
        fill_ = 0;
      }
    }
  }
  std::vector<uint8_t> Finish() {
    if (fill_ > 0) bytes_.push_back(uint8_t(acc_ << (8 - fill_)));
    acc_ = 0;
    fill_ = 0;
    return std::move(bytes_);
  }

 private:
  std::vector<uint8_t> bytes_;
  uint8_t acc_ = 0;
  uint32_t fill_ = 0;
};

uint32_t Magnitude(int32_t v) { return v < 0 ? 0u - uint32_t(v) : uint32_t(v); }

// Bit length of a > 0.
uint32_t BitLength(uint32_t a) {
  uint32_t n = 0;
  while (a >> n) ++n;
  return n;
}

// A.16.3: magnitudes 0 .. 7 are their own token; [2^(t-5), 2^(t-4)) is token t for t = 8 .. 14
// (8 .. 1023); 1024 and above token 15.
uint32_t TokenOf(int32_t v) {
  const uint32_t a = Magnitude(v);
  if (a < kStaticDirectTokens) return a;
  if (a >= kStaticEscapeBase) return kStaticTokens - 1;
  return BitLength(a) + 4;  // 8 .. 15 has bit length 4: token 8
}

void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(uint8_t(v >> (8 * i)));
}


}  // namespace

std::vector<uint8_t> EncodeStatic(const std::vector<StaticSymbol>& symbols, uint32_t context_count) {
  // Token counts per context, then frequencies summing to 2^12 with every present token at
  // least 1 (A.16.2): rounded shares, the rounding error given to the most frequent token
  // (at least 2^12 / 16 = 256, so it stays positive).
  std::vector<uint32_t> counts(size_t(context_count) * kStaticTokens, 0);
  for (const StaticSymbol& s : symbols) counts[size_t(s.context) * kStaticTokens + TokenOf(s.value)]++;
  std::vector<uint16_t> freq(counts.size(), 0), start(counts.size(), 0);
  BitWriter tables;
  for (uint32_t c = 0; c < context_count; ++c) {
    const uint32_t* n = &counts[size_t(c) * kStaticTokens];
    uint64_t total = 0;
    uint32_t mask = 0, big = 0;
    for (uint32_t t = 0; t < kStaticTokens; ++t) {
      total += n[t];
      if (n[t]) mask |= 1u << t;
      if (n[t] > n[big]) big = t;
    }
    // A context that codes only zeros needs no table (A.16.2): token 0 has all of 2^12.
    const bool only_zeros = total == n[0];
    tables.Put(only_zeros ? 0 : 1, 1);
    if (only_zeros) {
      uint16_t* f0 = &freq[size_t(c) * kStaticTokens];
      uint16_t* s0 = &start[size_t(c) * kStaticTokens];
      f0[0] = uint16_t(kStaticScale);
      for (uint32_t t = 1; t < kStaticTokens; ++t) s0[t] = uint16_t(kStaticScale);
      continue;
    }
    uint16_t* f = &freq[size_t(c) * kStaticTokens];
    int64_t sum = 0;
    for (uint32_t t = 0; t < kStaticTokens; ++t) {
      if (!n[t]) continue;
      const uint64_t share = (uint64_t(n[t]) * kStaticScale + total / 2) / total;
      f[t] = uint16_t(std::max<uint64_t>(1, share));
      sum += f[t];
    }
    f[big] = uint16_t(int64_t(f[big]) + int64_t(kStaticScale) - sum);
    // The mask from token 0 (most significant bit first: token 15 down to 0 would be as
    // good; the spec fixes bit t of the 16-bit value as token t), then every present
    // token's frequency but the last present one's, which is what is left of 2^12.
    tables.Put(mask, 16);
    uint32_t last = 0;
    for (uint32_t t = 0; t < kStaticTokens; ++t) {
      if (n[t]) last = t;
    }
    uint16_t* st = &start[size_t(c) * kStaticTokens];
    uint32_t cum = 0;
    for (uint32_t t = 0; t < kStaticTokens; ++t) {
      st[t] = uint16_t(cum);
      cum += f[t];
      if (n[t] && t != last) tables.Put(f[t], kStaticScaleBits);
    }
  }
  // rANS, two states, symbol j on state j & 1, coded backwards (A.16.3 runs forwards);
  // 16-bit words, at most one per symbol.
  std::vector<uint16_t> words;
  uint32_t x[kStaticStates];
  for (uint32_t& v : x) v = kStaticStateLow;
  for (size_t j = symbols.size(); j-- > 0;) {
    const size_t i = size_t(symbols[j].context) * kStaticTokens + TokenOf(symbols[j].value);
    const uint32_t f = freq[i];
    uint32_t& s = x[j % kStaticStates];
    const uint64_t limit = (uint64_t(kStaticStateLow >> kStaticScaleBits) << 16) * f;
    if (uint64_t(s) >= limit) {
      words.push_back(uint16_t(s & 0xFFFFu));
      s >>= 16;
    }
    s = ((s / f) << kStaticScaleBits) + (s % f) + start[i];
  }
  std::reverse(words.begin(), words.end());
  std::vector<uint8_t> rans;
  for (uint32_t v : x) PutU32(&rans, v);
  for (uint16_t w : words) {
    rans.push_back(uint8_t(w & 0xFFu));
    rans.push_back(uint8_t(w >> 8));
  }
  // Raw bits, forwards: per symbol, the low bits of a token 8 .. 15, then the sign of a
  // non-zero value.
  BitWriter raw;
  for (const StaticSymbol& s : symbols) {
    const uint32_t t = TokenOf(s.value);
    if (t == 0) continue;
    const uint32_t a = Magnitude(s.value);
    if (t == kStaticTokens - 1) {
      const uint32_t rest = a - kStaticEscapeBase + 1;  // >= 1
      const uint32_t e = BitLength(rest) - 1;
      raw.Put(e, 5);
      raw.Put(rest & ((1u << e) - 1u), e);
    } else if (t >= kStaticDirectTokens) {
      const uint32_t n = t - 5;
      raw.Put(a - (1u << n), n);
    }
    raw.Put(s.value < 0 ? 1 : 0, 1);
  }
  const std::vector<uint8_t> table_bytes = tables.Finish(), raw_bytes = raw.Finish();
  std::vector<uint8_t> out;
  out.reserve(8 + table_bytes.size() + rans.size() + raw_bytes.size());
  PutU32(&out, uint32_t(table_bytes.size()));
  PutU32(&out, uint32_t(rans.size()));
  out.insert(out.end(), table_bytes.begin(), table_bytes.end());
  out.insert(out.end(), rans.begin(), rans.end());
  out.insert(out.end(), raw_bytes.begin(), raw_bytes.end());
  return out;
}

}  // namespace morphpack
