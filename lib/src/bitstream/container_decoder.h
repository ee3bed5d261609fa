// The standalone container (.mpk, spec A.10), decoder half: its fixed fields, section sizes
// and triangle list, checked against the bytes present before anything is allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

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

// Reads the container's fields (A.10): magic, version, counts, section sizes; the declared
// sizes must add up to exactly the bytes present. Returns 0 or a negative mpk_result with
// *message saying which field is wrong.
int ParseContainer(const uint8_t* data, size_t size, ContainerView* out, std::string* message);

// Triangle index i of a version 1 container.
inline uint32_t ContainerIndex(const ContainerView& c, size_t i) {
  const uint8_t* p = c.indices + 4 * i;
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}

}  // namespace morphpack
