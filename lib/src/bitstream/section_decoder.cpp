#include "bitstream/section_decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bitstream/crc32.h"
#include "morphpack/morphpack.h"

namespace morphpack {

bool ByteReader::U8(uint8_t* v) {
  if (Remaining() < 1) return false;
  *v = data_[pos_++];
  return true;
}
bool ByteReader::U16(uint16_t* v) {
  if (Remaining() < 2) return false;
  *v = uint16_t(data_[pos_] | (data_[pos_ + 1] << 8));
  pos_ += 2;
  return true;
}
bool ByteReader::U32(uint32_t* v) {
  if (Remaining() < 4) return false;
  *v = uint32_t(data_[pos_]) | (uint32_t(data_[pos_ + 1]) << 8) | (uint32_t(data_[pos_ + 2]) << 16) |
       (uint32_t(data_[pos_ + 3]) << 24);
  pos_ += 4;
  return true;
}
bool ByteReader::F32(float* v) {
  uint32_t u;
  if (!U32(&u)) return false;
  std::memcpy(v, &u, 4);
  return true;
}

int ParseSection(const uint8_t* data, size_t size, SectionView* out, std::string* message) {
  if (data == nullptr || size < kSectionFramingBytes) {
    *message = "section shorter than its 6-byte framing";
    return MPK_ERROR_TRUNCATED;
  }
  uint32_t stored = uint32_t(data[size - 4]) | (uint32_t(data[size - 3]) << 8) |
                    (uint32_t(data[size - 2]) << 16) | (uint32_t(data[size - 1]) << 24);
  if (Crc32(data, size - 4) != stored) {
    *message = "section CRC-32 does not match its bytes (altered or cut)";
    return MPK_ERROR_CHECKSUM;
  }
  out->type = data[0];
  out->index = data[1];
  out->payload = data + 2;
  out->payload_size = size - kSectionFramingBytes;
  if (out->type < kSectionHeader || out->type > kSectionConnectivity) {
    *message = "unknown section type " + std::to_string(out->type);
    return MPK_ERROR_CORRUPT;
  }
  return MPK_OK;
}

int ReadHeaderSection(const uint8_t* data, size_t size, StreamHeader* h, std::string* message) {
  SectionView s;
  int r = ParseSection(data, size, &s, message);
  if (r != MPK_OK) return r;
  if (s.type != kSectionHeader) {
    *message = "expected a HEADER section, found type " + std::to_string(s.type);
    return MPK_ERROR_ORDER;
  }
  if (s.index != 0) {
    *message = "HEADER: section index is not zero";
    return MPK_ERROR_CORRUPT;
  }
  ByteReader in(s.payload, s.payload_size);
  uint8_t magic[4];
  for (auto& b : magic) {
    if (!in.U8(&b)) {
      *message = "HEADER: truncated magic";
      return MPK_ERROR_TRUNCATED;
    }
  }
  if (std::memcmp(magic, kStreamMagic, 4) != 0) {
    *message = "HEADER: magic is not 'MPK\\x1A'";
    return MPK_ERROR_MAGIC;
  }
  uint16_t flags, k;
  uint8_t levels, reserved;
  if (!in.U8(&h->version_major) || !in.U8(&h->version_minor) || !in.U16(&flags) ||
      !in.U32(&h->vertex_count) || !in.U32(&h->triangle_count) || !in.U32(&h->frame_count) ||
      !in.U16(&k) || !in.U8(&levels) || !in.U8(&reserved) || !in.F32(&h->step)) {
    *message = "HEADER: truncated fixed fields";
    return MPK_ERROR_TRUNCATED;
  }
  if (h->version_major != kVersionMajor) {
    *message = "HEADER: bitstream version " + std::to_string(h->version_major) + "." +
               std::to_string(h->version_minor) + " (this decoder reads version " +
               std::to_string(kVersionMajor) + ".x)";
    return MPK_ERROR_VERSION;
  }
  h->basis_count = k;
  h->level_count = levels;
  if ((flags & ~kKnownFlags) != 0 || reserved != 0) {
    *message = "HEADER: reserved flags are not zero";
    return MPK_ERROR_CORRUPT;
  }
  h->flags = flags;
  if (h->vertex_count == 0 || h->vertex_count > kMaxVertices) {
    *message = "HEADER: vertexCount " + std::to_string(h->vertex_count) + " outside 1.." +
               std::to_string(kMaxVertices);
    return h->vertex_count == 0 ? MPK_ERROR_CORRUPT : MPK_ERROR_LIMIT;
  }
  if (h->frame_count == 0) {
    *message = "HEADER: frameCount is zero";
    return MPK_ERROR_CORRUPT;
  }
  if (h->triangle_count > kMaxTriangles || h->frame_count > kMaxFrames) {
    *message = "HEADER: triangleCount or frameCount outside the limits of spec A.9";
    return MPK_ERROR_LIMIT;
  }
  if (h->basis_count > kMaxBasis || h->basis_count > 3ull * h->frame_count ||
      uint64_t(h->basis_count) * 3 * h->frame_count > kMaxBasisValues ||
      uint64_t(h->basis_count) * h->vertex_count > kMaxCoefficients) {
    *message = "HEADER: basisCount " + std::to_string(h->basis_count) + " outside the limits of spec A.9";
    return MPK_ERROR_LIMIT;
  }
  if (h->level_count > kMaxLevels) {
    *message = "HEADER: levelCount " + std::to_string(h->level_count) + " above " + std::to_string(kMaxLevels);
    return MPK_ERROR_LIMIT;
  }
  if (!(std::isfinite(h->step) && h->step > 0.0f)) {
    *message = "HEADER: coefficient step is not a positive finite number";
    return MPK_ERROR_CORRUPT;
  }
  if (in.Remaining() != size_t(h->level_count) * 4) {
    *message = "HEADER: " + std::to_string(in.Remaining()) + " bytes of level counts for " +
               std::to_string(h->level_count) + " levels (expected " + std::to_string(h->level_count * 4) + ")";
    return in.Remaining() < size_t(h->level_count) * 4 ? MPK_ERROR_TRUNCATED : MPK_ERROR_TRAILING;
  }
  h->level_vertex_counts.resize(h->level_count);
  uint64_t removed = 0;
  for (auto& c : h->level_vertex_counts) {
    in.U32(&c);
    if (c == 0) {
      *message = "HEADER: a level removes no vertex";
      return MPK_ERROR_CORRUPT;
    }
    removed += c;
  }
  if (removed >= h->vertex_count) {
    *message = "HEADER: levels remove " + std::to_string(removed) + " of " +
               std::to_string(h->vertex_count) + " vertices";
    return MPK_ERROR_CORRUPT;
  }
  return MPK_OK;
}

}  // namespace morphpack
