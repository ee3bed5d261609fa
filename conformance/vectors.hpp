// What a conforming decoder must reproduce for a conformance vector (spec A.13): the
// quantized coefficients bit for bit after every prefix of levels (as FNV-1a 64 hashes), and
// the positions of the first and last frame within a tolerance.
#pragma once

#include <cstdint>
#include <vector>

#include "morphpack/types.hpp"

namespace morphpack {

struct VectorExpectation {
  uint32_t vertex_count = 0, frame_count = 0, basis_count = 0, level_count = 0;
  std::vector<uint64_t> prefix_hashes;  // index r: after r LEVEL sections (0..level_count)
  std::vector<int32_t> quantized;       // full decode, V x K
  std::vector<float> positions;         // full decode: frame 0 then frame F-1, V x 3 each
  double position_tolerance = 0;        // absolute, per coordinate
  // The full-resolution triangle list the decoder works on (decoded from the CONNECTIVITY
  // section in version 2 containers, spec A.15), 3 indices per triangle.
  std::vector<uint32_t> triangles;
};

// FNV-1a 64 over the little-endian bytes of the values.
uint64_t Fnv1a64(const std::vector<int32_t>& values);
uint64_t Fnv1a64(const std::vector<uint32_t>& values);

// Decodes a container with the project's decoder, section by section.
Status ComputeExpectation(const std::vector<uint8_t>& container, VectorExpectation* out);

}  // namespace morphpack
