// Step 1 of pack: find the meshes with morph-target animation and sample their clips.
//
// A mesh is "morph-animated" when some animation channel with path "weights" targets a node
// that instances it. Each (animation, sampler) pair driving it is one clip. A clip is sampled
// at its keyframes (or at --fps), and every sampled frame is a position set
// base + sum_i w_i * target_i (glTF 2.0 section 3.7.2.2), evaluated on the glTF vertices.
#pragma once

#include <string>
#include <vector>

#include "gltf_model.hpp"

namespace mpgltf {

struct PrimitiveData {
  int primitive = -1;                     // index in mesh.primitives
  uint32_t vertex_count = 0;
  std::vector<float> base;                // POSITION, 3 per vertex
  std::vector<std::vector<float>> delta;  // per target: POSITION displacement (zeros if absent)
  std::vector<uint32_t> triangles;        // glTF vertex indices, 3 per triangle, file order
};

struct ClipData {
  int animation = -1;
  int sampler = -1;
  std::string source_interpolation;  // LINEAR, STEP or CUBICSPLINE
  bool at_keyframes = true;          // times are the sampler's own input
  std::vector<float> times;          // sampled times, increasing
  std::vector<float> weights;        // times.size() * target_count sampled weights
  uint32_t first_frame = 0;          // in the mesh's frame sequence (clips concatenated)
};

struct AnimatedMesh {
  int mesh = -1;
  uint32_t target_count = 0;
  std::vector<PrimitiveData> primitives;
  std::vector<ClipData> clips;
  std::vector<int> nodes;  // nodes that instance the mesh
  uint32_t frame_count() const;
  uint32_t gltf_vertex_count() const;
};

struct ReadOptions {
  double fps = 0.0;  // > 0: resample every clip at this rate instead of its keyframes
  uint32_t frame_begin = 0, frame_end = 0;  // --frames A:B over the frame sequence (0,0 = all)
};

// Finds and reads every morph-animated mesh. Meshes the codec cannot take (no triangles, no
// POSITION targets) are reported in `warnings` and left out, so they pass through untouched.
Status ReadAnimatedMeshes(const Document& doc, const ReadOptions& options,
                          std::vector<AnimatedMesh>* meshes, std::vector<std::string>* warnings);

// Samples a weight sampler at `t` (glTF 2.0 Appendix C interpolation). `keys` has n times,
// `values` n*T (LINEAR, STEP) or 3*n*T (CUBICSPLINE: in-tangent, value, out-tangent).
void SampleWeights(const std::vector<float>& keys, const std::vector<float>& values,
                   const std::string& interpolation, uint32_t target_count, double t, float* out);

// Positions of every glTF vertex of the mesh (primitives concatenated) at frame f of its frame
// sequence: 3 floats per vertex.
void EvaluateFrame(const AnimatedMesh& mesh, uint32_t frame, std::vector<float>* out);

}  // namespace mpgltf
