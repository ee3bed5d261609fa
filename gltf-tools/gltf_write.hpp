// Steps 3 and 4 of pack: encode every morph-animated mesh and write EXT_morph_pca_compression.
//
// Per mesh: weld (weld.hpp) -> the codec's dynamic mesh over the welded vertices and the
// clips' frames concatenated -> morphpack::Encode -> one buffer view per stream section,
// a vertex map accessor per primitive (omitted when it is the identity), the clips, and the
// decoded form's accessors (gltf_unpack.hpp): with data as the fallback, or without buffer
// view when --required. Everything else in the file passes through.
#pragma once

#include <string>
#include <vector>

#include "gltf_read.hpp"
#include "morphpack/encoder.hpp"

namespace mpgltf {

struct PackOptions {
  morphpack::EncoderOptions encoder;
  ReadOptions read;
  bool required = false;  // extensionsRequired and no fallback data
  // Required form only: the stream carries the triangles (sections.connectivity) and the
  // vertices take the connectivity coder's order, unless the vertex order must be kept.
  bool keep_vertex_order = false;
  bool progress = true;   // progress on stderr
};

struct MeshReport {
  int mesh = -1;
  std::string name;
  uint32_t gltf_vertices = 0, welded_vertices = 0, distinct_trajectories = 0, triangles = 0, dropped_triangles = 0;
  uint32_t frames = 0, clips = 0, primitives = 0;
  morphpack::EncodeStats stats;
};

struct PackReport {
  std::vector<MeshReport> meshes;
  std::vector<std::string> warnings;
  JsonFixup fixup;  // writes the extension objects; pass to SaveDocument
};

Status PackDocument(Document* doc, const PackOptions& options, PackReport* report);

}  // namespace mpgltf
