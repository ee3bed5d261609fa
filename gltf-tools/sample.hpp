// A dynamic mesh as a vertex-cache glTF: the form a DCC tool exports a vertex animation in.
//
// One mesh, one primitive: POSITION is frame 0, morph target f holds frame f minus frame 0,
// and one LINEAR weight animation plays the targets in turn (at time f / fps, target f has
// weight 1 and all others 0). Used by `morphpack sample` (with the generated sequence of
// morphpack::MakeSampleSequence) and by `pack` for OBJ / OFF frame folders.
#pragma once

#include "gltf_model.hpp"
#include "morphpack/io.hpp"

namespace mpgltf {

struct VertexCacheOptions {
  double fps = 30.0;
  bool normals = false;  // add a NORMAL attribute (area-weighted, from frame 0)
  std::string name = "sequence";
};

void BuildVertexCacheModel(const morphpack::DynamicMesh& mesh, const VertexCacheOptions& options,
                           tinygltf::Model* model);

// Gives the glTF's one primitive whose POSITION count is the cache's point count the frames
// [begin, end) of `cache` (end = 0: all) as a vertex animation of the same form: a target per
// frame (frame f minus the primitive's POSITION) and one LINEAR weight animation. Everything
// else in the model is kept. Errors (no such primitive, several, a primitive that already has
// targets) are prefixed with `where`.
Status AttachPointCache(const morphpack::PointCache& cache, uint32_t begin, uint32_t end,
                        const VertexCacheOptions& options, const std::string& where, tinygltf::Model* model);

}  // namespace mpgltf
