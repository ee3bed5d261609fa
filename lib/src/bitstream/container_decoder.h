// The standalone container (.mpk, spec A.10), decoder half: its fixed fields, section sizes
// and triangle list, checked against the bytes present before anything is allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "bitstream/format.h"
#include "bitstream/section_decoder.h"
#include "morphpack/morphpack.h"

namespace morphpack {

constexpr uint8_t kContainerMagic[4] = {'M', 'P', 'K', 'C'};

struct ContainerView {
  uint32_t version = 0;  // 1: the container stores the triangles; 2: the stream's CONNECTIVITY does
  uint32_t vertex_count = 0;
  uint32_t triangle_count = 0;
  std::vector<uint32_t> section_sizes;  // in stream order, HEADER first
  const uint8_t* indices = nullptr;     // version 1: 3 * triangle_count little-endian u32
  const uint8_t* sections = nullptr;    // the sections, back to back
  size_t index_count() const { return version == 1 ? size_t(triangle_count) * 3 : 0; }
};

// *message = what(), only when kSay: the C API's entry points that give no message to their
// caller are instantiated without the text (the WebAssembly decoder stays small).
template <bool kSay, class What>
inline void Say(std::string* message, What&& what) {
  if constexpr (kSay) *message = what();
}

// Reads the container's fields (A.10): magic, version, counts, section sizes; the declared
// sizes must add up to exactly the bytes present. Returns 0 or a negative mpk_result, with
// *message saying which field is wrong when kSay.
template <bool kSay>
int ParseContainer(const uint8_t* data, size_t size, ContainerView* out, std::string* message) {
  ByteReader in(data, size);
  uint8_t magic[4];
  for (auto& b : magic) {
    if (!in.U8(&b)) {
      Say<kSay>(message, [&] { return std::string("container: shorter than its magic"); });
      return MPK_ERROR_TRUNCATED;
    }
  }
  if (std::memcmp(magic, kContainerMagic, 4) != 0) {
    Say<kSay>(message, [&] { return std::string("container: magic is not 'MPKC'"); });
    return MPK_ERROR_MAGIC;
  }
  uint32_t version, vertex_count, triangle_count, section_count;
  if (!in.U32(&version) || !in.U32(&vertex_count) || !in.U32(&triangle_count) || !in.U32(&section_count)) {
    Say<kSay>(message, [&] { return std::string("container: truncated in its fixed fields"); });
    return MPK_ERROR_TRUNCATED;
  }
  // Version 1 stores the triangle list; version 2 (spec A.10) leaves it to the stream's
  // CONNECTIVITY section.
  if (version != 1 && version != 2) {
    Say<kSay>(message, [&] { return std::string("container: version " + std::to_string(version) + " (1 or 2 expected)"); });
    return MPK_ERROR_VERSION;
  }
  const uint32_t extra = version == 2 ? 1 : 0;
  if (section_count < 4 + extra || section_count > 4 + extra + kMaxLevels || triangle_count > kMaxTriangles) {
    Say<kSay>(message, [&] { return std::string("container: " + std::to_string(section_count) + " sections or " + std::to_string(triangle_count) +
               " triangles, beyond the limits of spec A.9"); });
    return MPK_ERROR_LIMIT;
  }
  const uint64_t index_bytes = version == 1 ? uint64_t(triangle_count) * 12 : 0;
  std::vector<uint32_t> sizes(section_count);
  uint64_t total = 0;
  for (auto& s : sizes) {
    if (!in.U32(&s)) {
      Say<kSay>(message, [&] { return std::string("container: truncated in its section sizes"); });
      return MPK_ERROR_TRUNCATED;
    }
    total += s;
  }
  // Declared sizes against the bytes present, before any allocation.
  if (index_bytes + total > in.Remaining()) {
    Say<kSay>(message, [&] { return std::string("container: declares " + std::to_string(index_bytes + total) + " bytes of triangles and sections, " +
               std::to_string(in.Remaining()) + " present"); });
    return MPK_ERROR_TRUNCATED;
  }
  if (index_bytes + total < in.Remaining()) {
    Say<kSay>(message, [&] { return std::string("container: " + std::to_string(in.Remaining() - index_bytes - total) + " bytes after the last section"); });
    return MPK_ERROR_TRAILING;
  }
  out->version = version;
  out->vertex_count = vertex_count;
  out->triangle_count = triangle_count;
  out->section_sizes = std::move(sizes);
  out->indices = in.Current();
  out->sections = in.Current() + index_bytes;
  return MPK_OK;
}

// Triangle index i of a version 1 container.
inline uint32_t ContainerIndex(const ContainerView& c, size_t i) {
  const uint8_t* p = c.indices + 4 * i;
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

}  // namespace morphpack
