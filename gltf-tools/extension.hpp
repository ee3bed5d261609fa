// The EXT_morph_pca_compression mesh extension object (spec/README.md, "glTF schema
// updates"), its parsing with the validity rules of the spec, and its serialization.
#pragma once

#include <string>
#include <vector>

#include "gltf_model.hpp"

namespace mpgltf {

constexpr const char* kExtensionName = "EXT_morph_pca_compression";

struct ExtClip {
  int animation = -1;
  int sampler = -1;
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
};

struct MeshExtension {
  uint32_t vertex_count = 0;  // welded codec vertices (V)
  uint32_t frame_count = 0;   // F
  uint32_t basis_count = 0;   // K
  uint32_t level_count = 0;   // n
  // Buffer views of the stream sections, coarse to fine: levels[0] is level n.
  int header = -1, basis = -1, grouping = -1, coarse = -1;
  int connectivity = -1;  // optional CONNECTIVITY section (spec 3.2, A.15); -1 if absent
  std::vector<int> levels;
  std::vector<int> vertex_maps;  // per primitive: accessor, or -1 for the identity map
  std::vector<ExtClip> clips;
  double step = 0.0;
  double kg_error = -1.0;   // encoder-measured, -1 if absent
  double max_error = -1.0;  // encoder-measured, relative to bbox diagonal, -1 if absent

  // All section views in stream order (header, [connectivity], basis, grouping, coarse,
  // level n .. 1).
  std::vector<int> section_views() const;
  // Pointers to every accessor / buffer view index, for CompactBuffers.
  std::vector<int*> accessor_refs();
  std::vector<int*> view_refs();
};

// The extension object as JSON (written by SaveDocument's fixup: tinygltf's serializer turns
// an empty array into null).
nlohmann::ordered_json ToJson(const MeshExtension& ext);

// Parses mesh.extensions[EXT_morph_pca_compression] of mesh `mesh`, checking the JSON-level
// rules (types, ranges, references). The error message starts with the rule's code name
// ("MESH_EXT_SECTION_MISSING: ...") and names the file and mesh.
Status ParseExtension(const Document& doc, int mesh, MeshExtension* ext);

// True if the mesh carries the extension object.
bool HasExtension(const tinygltf::Mesh& mesh);
bool HasExtensionJson(const Document& doc, int mesh);

}  // namespace mpgltf
