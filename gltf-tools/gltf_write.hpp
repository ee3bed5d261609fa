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

#include "extension.hpp"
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
  // Writes the earlier decoded form (extension version 1: no decodedForm, streamFeatures or
  // fallback marker; integer targets), for tests of the readers of such files.
  bool legacy_form = false;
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

// Orders buffer 0 (after CompactBuffers) for progressive loading (spec 8.3): first what the
// first display needs besides the stream, then each mesh's HEADER, CONNECTIVITY, BASIS,
// GROUPING and COARSE, then the LEVEL sections, then the fallback data (the views of the
// decoded form's accessors). Returns the byte offset of the fallback data, -1 if none.
int64_t LayOutForProgressiveLoading(tinygltf::Model* model, const std::vector<MeshExtension>& exts,
                                    const std::vector<int>& mesh_indices);

Status PackDocument(Document* doc, const PackOptions& options, PackReport* report);

}  // namespace mpgltf
