// Step 2 of pack: glTF vertices -> codec vertices.
//
// glTF splits vertices at UV and normal seams (AnimatedMorphSphere: 1876 vertices, 482
// positions). The codec's connectivity-based prediction needs the welded topology, so glTF
// vertices with equal trajectories are merged: equal base POSITION and equal POSITION
// displacement in every morph target, compared bit for bit (with -0 equal to +0). Equal
// inputs give equal positions in every frame, so welding loses nothing.
//
// Welded vertices are numbered in order of first occurrence (primitives in order, vertices in
// order). Welded triangles are the primitives' triangles mapped through the vertex map, in
// primitive order; triangles with two equal welded corners are dropped from the codec's
// connectivity (the glTF indices are never changed). spec/README.md, "Welded vertices".
#pragma once

#include <cstdint>
#include <vector>

#include "gltf_read.hpp"

namespace mpgltf {

struct WeldResult {
  uint32_t vertex_count = 0;                      // welded (codec) vertices
  std::vector<std::vector<uint32_t>> vertex_map;  // per primitive: glTF vertex -> welded
  std::vector<uint32_t> representative;           // welded -> glTF vertex (concatenated index)
  std::vector<uint32_t> triangles;                // welded, degenerate ones dropped
  uint32_t dropped_triangles = 0;
};

void Weld(const AnimatedMesh& mesh, WeldResult* out);

// No welding: codec vertex = glTF vertex, primitives concatenated in order (the map a file
// states by omitting every vertexMap).
void Concatenate(const AnimatedMesh& mesh, WeldResult* out);

// The encoder's choice (spec/README.md, "Welded vertices", non-normative): weld when at least
// 5 % of the glTF vertices are duplicates. Below that, the vertex map (2 or 4 bytes per glTF
// vertex) costs more than the few codec vertices it saves: chickenCrossing has 1 duplicate in
// 3030 vertices, and its map would be 6060 bytes, 0.046 bpfv.
bool ShouldWeld(uint32_t gltf_vertices, uint32_t welded_vertices);

// The welded triangle list from per-primitive triangles and vertex maps, as a decoder derives
// it (the rule of spec/README.md): mapped, in primitive order, degenerate triangles dropped.
std::vector<uint32_t> WeldedTriangles(const std::vector<std::vector<uint32_t>>& triangles,
                                      const std::vector<std::vector<uint32_t>>& vertex_map,
                                      uint32_t* dropped);

}  // namespace mpgltf
