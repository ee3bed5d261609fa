// morphpack decoder: a C++ convenience over the C API of morphpack.h, for tools and tests
// that want a whole DynamicMesh. Defined in morphpack_decoder: it links nothing else (no
// Eigen), like the C API.
#pragma once

#include <cstdint>
#include <vector>

#include "morphpack/types.hpp"

namespace morphpack {

enum class SectionKind : uint8_t {
  kHeader = 1,
  kBasis = 2,
  kGrouping = 3,
  kCoarse = 4,
  kLevel = 5,
  kConnectivity = 6,
};

struct EncodedSection {
  SectionKind kind;
  uint32_t level = 0;  // kLevel: the decimation step it refines (n..1)
  std::vector<uint8_t> bytes;
};

// Decodes a container (or, given the sections and triangles, a stream) back into a dynamic
// mesh; levels < 0 decodes all. Convenience over the C API; a failure's message names the
// section and the cause. A stream with a CONNECTIVITY section takes no triangles (pass an
// empty list); the result is in stream vertex order.
Status DecodeContainer(const std::vector<uint8_t>& bytes, DynamicMesh* out, int levels = -1);
Status DecodeSections(const std::vector<EncodedSection>& sections,
                      const std::vector<uint32_t>& triangles, uint32_t vertex_count,
                      DynamicMesh* out, int levels = -1);

}  // namespace morphpack
