// Welding glTF vertices with equal trajectories (weld.hpp).
#include "weld.hpp"

#include <cstring>
#include <string>
#include <unordered_map>

namespace mpgltf {

std::vector<uint32_t> WeldedTriangles(const std::vector<std::vector<uint32_t>>& triangles,
                                      const std::vector<std::vector<uint32_t>>& vertex_map,
                                      uint32_t* dropped) {
  std::vector<uint32_t> out;
  uint32_t d = 0;
  for (size_t p = 0; p < triangles.size(); ++p) {
    const std::vector<uint32_t>& t = triangles[p];
    const std::vector<uint32_t>& map = vertex_map[p];
    for (size_t i = 0; i + 2 < t.size(); i += 3) {
      uint32_t a = map[t[i]], b = map[t[i + 1]], c = map[t[i + 2]];
      if (a == b || b == c || a == c) {
        ++d;
        continue;
      }
      out.push_back(a);
      out.push_back(b);
      out.push_back(c);
    }
  }
  if (dropped) *dropped = d;
  return out;
}

void Weld(const AnimatedMesh& mesh, WeldResult* out) {
  *out = WeldResult();
  // The key of a vertex: the bits of its base position and of its displacement in every
  // target (-0 folded into +0, so that equal values always weld).
  const uint32_t T = mesh.target_count;
  std::unordered_map<std::string, uint32_t> index;
  std::string key;
  key.resize(size_t(3) * (T + 1) * sizeof(float));
  auto put = [&](size_t slot, float v) {
    if (v == 0.0f) v = 0.0f;
    std::memcpy(&key[slot * sizeof(float)], &v, sizeof(float));
  };
  uint32_t global = 0;
  for (const PrimitiveData& p : mesh.primitives) {
    std::vector<uint32_t> map(p.vertex_count);
    for (uint32_t v = 0; v < p.vertex_count; ++v, ++global) {
      for (int a = 0; a < 3; ++a) put(a, p.base[v * 3 + a]);
      for (uint32_t t = 0; t < T; ++t)
        for (int a = 0; a < 3; ++a) put(3 * (t + 1) + a, p.delta[t][v * 3 + a]);
      auto it = index.emplace(key, out->vertex_count);
      if (it.second) {
        out->representative.push_back(global);
        ++out->vertex_count;
      }
      map[v] = it.first->second;
    }
    out->vertex_map.push_back(std::move(map));
  }
  std::vector<std::vector<uint32_t>> tris;
  for (const PrimitiveData& p : mesh.primitives) tris.push_back(p.triangles);
  out->triangles = WeldedTriangles(tris, out->vertex_map, &out->dropped_triangles);
}

void Concatenate(const AnimatedMesh& mesh, WeldResult* out) {
  *out = WeldResult();
  std::vector<std::vector<uint32_t>> tris;
  for (const PrimitiveData& p : mesh.primitives) {
    std::vector<uint32_t> map(p.vertex_count);
    for (uint32_t v = 0; v < p.vertex_count; ++v) {
      map[v] = out->vertex_count;
      out->representative.push_back(out->vertex_count++);
    }
    out->vertex_map.push_back(std::move(map));
    tris.push_back(p.triangles);
  }
  out->triangles = WeldedTriangles(tris, out->vertex_map, &out->dropped_triangles);
}

bool ShouldWeld(uint32_t gltf_vertices, uint32_t welded_vertices) {
  return uint64_t(gltf_vertices - welded_vertices) * 20 >= gltf_vertices && welded_vertices < gltf_vertices;
}

}  // namespace mpgltf
