#include "bitstream/crc32.h"

#include <array>

namespace morphpack {

namespace {
// Slicing-by-8 (spec A.2.2 gives the byte-at-a-time definition): table[0] is the usual
// byte table; table[k][i] is the CRC state after byte i followed by k zero bytes, so eight
// bytes fold in with eight independent lookups instead of a chain of eight. The bytes are
// assembled explicitly, so the result does not depend on the machine's byte order. Every
// section is checked before it is decoded: byte at a time, this was 2 % of a decode.
using Tables = std::array<std::array<uint32_t, 256>, 8>;
Tables MakeTables() {
  Tables t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (size_t k = 1; k < 8; ++k) {
    for (uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}
}  // namespace

uint32_t Crc32(const uint8_t* data, size_t size) {
  static const Tables t = MakeTables();
  uint32_t c = 0xFFFFFFFFu;
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    const uint8_t* d = data + i;
    const uint32_t lo = c ^ (uint32_t(d[0]) | uint32_t(d[1]) << 8 | uint32_t(d[2]) << 16 | uint32_t(d[3]) << 24);
    c = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^ t[3][d[4]] ^
        t[2][d[5]] ^ t[1][d[6]] ^ t[0][d[7]];
  }
  for (; i < size; ++i) c = t[0][(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

}  // namespace morphpack
