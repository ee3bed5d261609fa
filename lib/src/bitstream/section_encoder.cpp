#include "bitstream/section_encoder.h"

#include <algorithm>
#include <cstring>

#include "bitstream/crc32.h"

namespace morphpack {

void ByteWriter::F32(float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  U32(u);
}

std::vector<uint8_t> FrameSection(uint8_t type, uint8_t index, const std::vector<uint8_t>& payload) {
  ByteWriter w;
  w.U8(type);
  w.U8(index);
  w.Append(payload);
  w.U32(Crc32(w.bytes.data(), w.bytes.size()));
  return std::move(w.bytes);
}

std::vector<uint8_t> WriteHeaderSection(const StreamHeader& h) {
  ByteWriter w;
  for (uint8_t b : kStreamMagic) w.U8(b);
  w.U8(h.version_major);
  w.U8(std::max(h.version_minor, MinorVersionFor(h.flags)));
  w.U16(h.flags);
  w.U32(h.vertex_count);
  w.U32(h.triangle_count);
  w.U32(h.frame_count);
  w.U16(uint16_t(h.basis_count));
  w.U8(uint8_t(h.level_count));
  w.U8(0);  // reserved
  w.F32(h.step);
  for (uint32_t c : h.level_vertex_counts) w.U32(c);
  return FrameSection(kSectionHeader, 0, w.bytes);
}

}  // namespace morphpack
