// Lossless coding of a mesh's triangle list, decoder half (spec/connectivity.md).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coding/connectivity_shared.h"

namespace morphpack {

// Decodes exactly triangle_count triangles from data[0, size) into *triangles (3 * count
// indices, each < vertex_count). vertex_count <= kConnectivityMaxVertices and triangle_count <=
// kConnectivityMaxTriangles are the caller's checks. Returns false with *message set on any
// malformed, truncated or over-long input; time and memory are linear in
// vertex_count + triangle_count + size whatever the bytes.
bool DecodeConnectivity(const uint8_t* data, size_t size, uint32_t vertex_count,
                        uint32_t triangle_count, std::vector<uint32_t>* triangles,
                        std::string* message);

}  // namespace morphpack
