// Lossless coding of a mesh's triangle list (spec/connectivity.md).
//
// A gate-driven traversal in the family of Rossignac's Edgebreaker and the Gumhold-Strasser
// cut-border machine: the decoder keeps the open half-edges ("gates") of the triangles decoded
// so far; for each gate one adaptive bit says whether a further triangle lies across it, and a
// short symbol names its third vertex (a new vertex, the vertex of the open gate leaving the
// gate's end or entering its start, or an explicit earlier vertex). Whatever the traversal does
// not reach (other components, degenerate triangles, the extra sheets of non-manifold edges) is
// coded as a "seed" triangle with explicit vertices, so any triangle list round-trips.
//
// Shared by encoder and decoder; needs only the C++ standard library and the range coder, so
// morphpack_decoder stays linkable alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "morphpack/types.hpp"

namespace morphpack {

// Limits the decoder trusts the caller to have checked (spec/connectivity.md section 2).
constexpr uint32_t kConnectivityMaxVertices = 1u << 24;
constexpr uint32_t kConnectivityMaxTriangles = 1u << 25;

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

// Decodes exactly triangle_count triangles from data[0, size) into *triangles (3 * count
// indices, each < vertex_count). vertex_count <= kConnectivityMaxVertices and triangle_count <=
// kConnectivityMaxTriangles are the caller's checks. Returns false with *message set on any
// malformed, truncated or over-long input; time and memory are linear in
// vertex_count + triangle_count + size whatever the bytes.
bool DecodeConnectivity(const uint8_t* data, size_t size, uint32_t vertex_count,
                        uint32_t triangle_count, std::vector<uint32_t>* triangles,
                        std::string* message);

}  // namespace morphpack
