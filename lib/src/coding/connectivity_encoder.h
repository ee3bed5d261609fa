// Lossless coding of a mesh's triangle list, encoder half (spec/connectivity.md).
#pragma once

#include <cstdint>
#include <vector>

#include "coding/connectivity_shared.h"
#include "morphpack/types.hpp"

namespace morphpack {

struct ConnectivityEncoding {
  std::vector<uint8_t> bytes;          // the coded triangle list
  std::vector<uint32_t> new_from_old;  // vertex permutation applied: new index of old vertex v (size V)
  std::vector<uint32_t> triangles;     // the triangles as the decoder will output them, in new
                                       // vertex numbering and decoder order (3 per triangle)
};

// Encodes `triangles` (3 indices each, every index < vertex_count). Vertices are renumbered in
// order of first appearance in the traversal (unreferenced vertices last, in old order);
// triangles are reordered and may be rotated cyclically, never reflected, so the multiset of
// oriented triangles is kept under the permutation.
// Fails with kInvalidArgument when the size is not a multiple of 3, an index is out of range,
// or the counts exceed kConnectivityMaxVertices / kConnectivityMaxTriangles.
Status EncodeConnectivity(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                          ConnectivityEncoding* out);

}  // namespace morphpack
