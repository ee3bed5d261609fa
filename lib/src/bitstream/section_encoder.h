// Writing the bitstream's bytes (spec A.2, A.3): little-endian fields, section framing with
// its CRC-32 trailer, the HEADER section. Encoder side: not in morphpack_decoder.
#pragma once

#include <cstdint>
#include <vector>

#include "bitstream/format.h"

namespace morphpack {

class ByteWriter {
 public:
  std::vector<uint8_t> bytes;
  void U8(uint8_t v) { bytes.push_back(v); }
  void U16(uint16_t v) { for (int i = 0; i < 2; ++i) bytes.push_back(uint8_t(v >> (8 * i))); }
  void U32(uint32_t v) { for (int i = 0; i < 4; ++i) bytes.push_back(uint8_t(v >> (8 * i))); }
  void F32(float v);
  void Append(const std::vector<uint8_t>& b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
};

// [type u8][index u8][payload][crc32 u32 of all preceding bytes] (spec A.2.2).
std::vector<uint8_t> FrameSection(uint8_t type, uint8_t index, const std::vector<uint8_t>& payload);

// The framed HEADER section; versionMinor is raised to what the flags need (MinorVersionFor).
std::vector<uint8_t> WriteHeaderSection(const StreamHeader& h);

}  // namespace morphpack
