// Seeds of fuzz_connectivity (see fuzz_connectivity.cpp for the input layout): triangle lists
// built here (grids with holes and flips, a closed octahedron, two components, a fan, a
// non-manifold "book", degenerate and duplicate triangles), each both as a round-trip input
// and, coded by EncodeConnectivity, as a decode input. Needs morphpack_encoder (EncodeConnectivity).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "coding/connectivity_encoder.h"

namespace morphpack_fuzz {

struct NamedSeed {
  std::string name;
  std::vector<uint8_t> bytes;
};

inline std::vector<NamedSeed> MakeConnectivitySeeds() {
  struct Mesh {
    const char* name;
    uint32_t V;
    std::vector<uint32_t> tris;
  };
  std::vector<Mesh> meshes;
  auto grid = [](uint32_t w, uint32_t h, uint32_t flip_every, uint32_t hole_every) {
    std::vector<uint32_t> t;
    uint32_t cell = 0;
    for (uint32_t y = 0; y + 1 < h; ++y) {
      for (uint32_t x = 0; x + 1 < w; ++x, ++cell) {
        const uint32_t a = y * w + x, b = a + 1, c = a + w, d = c + 1;
        if (hole_every && cell % hole_every == hole_every - 1) continue;
        if (flip_every && cell % flip_every == flip_every - 1) {
          t.insert(t.end(), {a, d, b, a, d, c});
        } else {
          t.insert(t.end(), {a, b, d, a, d, c});
        }
      }
    }
    return t;
  };
  meshes.push_back({"grid8x8", 64, grid(8, 8, 0, 0)});
  meshes.push_back({"grid13x11_holes_flips", 143, grid(13, 11, 7, 5)});
  meshes.push_back({"octahedron", 6, {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5}});
  {
    std::vector<uint32_t> t{0, 1, 2, 0, 2, 3, 0, 3, 1, 1, 3, 2};  // tetrahedron
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u, 0u, 3u, 1u, 1u, 3u, 2u}) t.push_back(i + 5);  // second one, apart
    meshes.push_back({"two_tetrahedra_unreferenced", 10, t});
  }
  {
    std::vector<uint32_t> t;
    for (uint32_t i = 1; i < 24; ++i) t.insert(t.end(), {0, i, i + 1});
    meshes.push_back({"fan24", 25, t});
  }
  {
    std::vector<uint32_t> t;
    for (uint32_t i = 2; i < 12; ++i) t.insert(t.end(), {0, 1, i});
    meshes.push_back({"book10", 12, t});
  }
  meshes.push_back({"degenerate_duplicate", 5, {0, 1, 2, 0, 1, 2, 2, 1, 0, 0, 0, 1, 3, 3, 3, 1, 2, 0, 2, 3, 4}});

  std::vector<NamedSeed> out;
  for (const Mesh& m : meshes) {
    morphpack::ConnectivityEncoding ce;
    if (!morphpack::EncodeConnectivity(m.V, m.tris, &ce).ok()) continue;
    const uint32_t T = uint32_t(m.tris.size() / 3);
    std::vector<uint8_t> dec{0, uint8_t(m.V), uint8_t(m.V >> 8), uint8_t(T), uint8_t(T >> 8)};
    dec.insert(dec.end(), ce.bytes.begin(), ce.bytes.end());
    out.push_back({std::string("decode_") + m.name, dec});
    if (m.V <= 256) {
      std::vector<uint8_t> rt{1, uint8_t(m.V - 1)};
      for (uint32_t i : m.tris) rt.push_back(uint8_t(i));
      out.push_back({std::string("roundtrip_") + m.name, rt});
    }
  }
  // Grid mode of the round trip: 8 x 8 and 14 x 14 with every cell pattern.
  out.push_back({"roundtrip_gridmode_8x8", {3, 6, 6, 0x00, 0x00, 0xe4, 0xe4, 0x1b, 0x1b, 0x00, 0x00, 0x00, 0x00,
                                            0x00, 0x00, 0x00}});
  std::vector<uint8_t> g{3, 11, 11};
  for (int i = 0; i < 60; ++i) g.push_back(uint8_t(i * 37 + 11));
  for (int i = 0; i < 30; ++i) g.push_back(uint8_t(i * 53 + 7));
  out.push_back({"roundtrip_gridmode_14x14_soup", g});
  return out;
}

}  // namespace morphpack_fuzz
