#include "entropy/static_decoder.h"

#include <cstring>

#include "morphpack/morphpack.h"

namespace morphpack {

namespace {

uint32_t GetU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

}  // namespace

int StaticDecoder::Init(const uint8_t* data, size_t size, uint32_t context_count, std::string* message) {
  // A.16.1: sizes, then the three parts.
  if (size < 8) {
    *message = "static-table payload of " + std::to_string(size) + " bytes has no part sizes";
    return MPK_ERROR_TRUNCATED;
  }
  const uint64_t tsize = GetU32(data), rsize = GetU32(data + 4);
  if (tsize + rsize > size - 8) {
    *message = "static-table part sizes (" + std::to_string(tsize) + " + " + std::to_string(rsize) +
               " bytes) exceed the payload";
    return MPK_ERROR_TRUNCATED;
  }
  // A.16.2: the tables.
  StaticBitReader tr;
  tr.Reset(data + 8, size_t(tsize));
  // A context without a table codes token 0 only, in no bits: freq[0] = 2^12.
  Table zero;
  zero.freq[0] = uint16_t(kStaticScale);
  for (uint32_t s = 1; s < kStaticTokens; ++s) zero.start[s] = uint16_t(kStaticScale);
  tables_.assign(context_count, zero);
  for (uint32_t c = 0; c < context_count; ++c) {
    if (!tr.Bit()) continue;
    Table& t = tables_[c];
    t = Table{};
    const uint32_t mask = tr.Read(16);
    if (tr.Failed()) break;
    if (mask == 0) {
      *message = "table of context " + std::to_string(c) + " has no token";
      return MPK_ERROR_CORRUPT;
    }
    uint32_t last = 0;
    for (uint32_t s = 0; s < kStaticTokens; ++s) {
      if (mask & (1u << s)) last = s;
    }
    uint32_t sum = 0;
    for (uint32_t s = 0; s < kStaticTokens; ++s) {
      if (!(mask & (1u << s))) {
        t.start[s] = uint16_t(sum);  // an empty interval where the next token starts
        continue;
      }
      uint32_t f;
      if (s == last) {
        f = kStaticScale - sum;
      } else {
        f = tr.Read(kStaticScaleBits);
        if (f == 0 || sum + f >= kStaticScale) {
          if (tr.Failed()) break;
          *message = "table of context " + std::to_string(c) + " has frequencies that do not sum to 4096 with every token present";
          return MPK_ERROR_CORRUPT;
        }
      }
      t.start[s] = uint16_t(sum);
      t.freq[s] = uint16_t(f);
      sum += f;
    }
  }
  if (tr.Failed()) {
    *message = "static tables end early";
    return MPK_ERROR_TRUNCATED;
  }
  if (!tr.AtExactEnd()) {
    *message = "static tables have bytes or non-zero padding bits after the last table";
    return MPK_ERROR_CORRUPT;
  }
  // A.16.3: the rANS states.
  const uint8_t* r = data + 8 + tsize;
  if (rsize < 4 * kStaticStates || rsize % 2 != 0) {
    *message = "rANS part of " + std::to_string(rsize) + " bytes is not four states and whole 16-bit words";
    return MPK_ERROR_CORRUPT;
  }
  cursor_ = Cursor{};
  for (uint32_t i = 0; i < kStaticStates; ++i) {
    cursor_.x[i] = GetU32(r + 4 * i);
    if (cursor_.x[i] < kStaticStateLow) {
      *message = "rANS state below 2^16";
      return MPK_ERROR_CORRUPT;
    }
  }
  cursor_.rans = r + 4 * kStaticStates;
  cursor_.rans_end = r + rsize;
  cursor_.raw.Reset(r + rsize, size_t(size - 8 - tsize - rsize));
  return MPK_OK;
}

int StaticDecoder::Error(std::string* message) const {
  const Cursor& c = cursor_;
  if (c.escape_too_long) {
    *message = "an escape length above 28";
    return MPK_ERROR_CORRUPT;
  }
  if (c.rans_failed) {
    *message = "rANS bytes end early";
    return MPK_ERROR_TRUNCATED;
  }
  *message = "raw bits end early";
  return MPK_ERROR_TRUNCATED;
}

int StaticDecoder::Finish(std::string* message) const {
  const Cursor& c = cursor_;
  if (Failed(c)) return Error(message);
  // A.16-6, then A.16-7. The states have rotated by the count of values; each must be back
  // at 2^16, where the encoder started them.
  bool home = true;
  for (uint32_t x : c.x) home = home && x == kStaticStateLow;
  if (!home) {
    *message = "rANS states do not end at 2^16";
    return MPK_ERROR_CORRUPT;
  }
  if (c.rans != c.rans_end) {
    *message = "rANS words left after the last value";
    return MPK_ERROR_TRAILING;
  }
  if (!c.raw.AtExactEnd()) {
    *message = "raw bits: bytes left after the last value, or non-zero padding";
    return MPK_ERROR_TRAILING;
  }
  return MPK_OK;
}

}  // namespace morphpack
