// Small meshes shared by the codec's tests.
#pragma once

#include <cstdint>
#include <vector>

namespace morphpack_test {

// (n+1) x (m+1) vertices, two triangles per cell, counter-clockwise: an open sheet with a
// boundary, the simplest mesh with interior vertices.
inline std::vector<uint32_t> Grid(uint32_t n, uint32_t m) {
  std::vector<uint32_t> t;
  for (uint32_t y = 0; y < m; ++y) {
    for (uint32_t x = 0; x < n; ++x) {
      uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      t.insert(t.end(), {a, b, d, a, d, c});
    }
  }
  return t;
}

inline std::vector<uint32_t> Grid(uint32_t n) { return Grid(n, n); }

}  // namespace morphpack_test
