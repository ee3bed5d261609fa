// A dynamic mesh as a vertex-cache glTF: the form a DCC tool exports a vertex animation in.
//
// One mesh, one primitive: POSITION is frame 0, morph target f holds frame f minus frame 0,
// and one LINEAR weight animation plays the targets in turn (at time f / fps, target f has
// weight 1 and all others 0). Used by `morphpack sample` (with the generated sequence of
// morphpack::MakeSampleSequence) and by `pack` for OBJ / OFF frame folders.
#pragma once

#include "gltf_model.hpp"

namespace mpgltf {

struct VertexCacheOptions {
  double fps = 30.0;
  bool normals = false;  // add a NORMAL attribute (area-weighted, from frame 0)
  std::string name = "sequence";
};

void BuildVertexCacheModel(const morphpack::DynamicMesh& mesh, const VertexCacheOptions& options,
                           tinygltf::Model* model);

}  // namespace mpgltf
