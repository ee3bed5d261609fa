// The EXT_morph_pca_compression mesh extension object (spec/README.md, "glTF schema
// updates"), its parsing with the validity rules of the spec, and its serialization.
#pragma once

#include <string>
#include <vector>

#include "gltf_model.hpp"

namespace mpgltf {

constexpr const char* kExtensionName = "EXT_morph_pca_compression";

// Morph targets per primitive of the decoded form of a basis of K vectors (spec section 2):
// three per basis vector (one per axis) and the three mean targets.
constexpr uint64_t DecodedTargetCount(uint64_t K) { return 3 * K + 3; }

struct ExtClip {
  int animation = -1;
  int sampler = -1;
  uint32_t first_frame = 0;
  uint32_t frame_count = 0;
};

// The scaling of the decoded form (spec section 2): the base is frame 0 moved by `offset`
// (c), the three mean targets move every vertex by `mean_scale` (D) along their axis, and
// target 3k + a holds q_vk * 2^exponent[a]. Files of the earlier form (no `decodedForm`
// property, extension version 1) are the case c = 0, D = 1, exponent 0, `present` false.
struct DecodedForm {
  bool present = false;
  float offset[3] = {0, 0, 0};
  float mean_scale[3] = {1, 1, 1};
  int exponent[3] = {0, 0, 0};
};

// HEADER flags bits and their names in `streamFeatures` (spec 3.1).
constexpr const char* kFeatureConnectivity = "connectivity";  // flags bit 0, bitstream 1.1
constexpr const char* kFeatureStaticTables = "staticTables";  // flags bit 1, bitstream 1.2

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
  // Per primitive (version 2, optional): the box of its decoded positions over all codec
  // frames, min x y z then max x y z (primitives[i].animatedMin / animatedMax, spec 3.3).
  std::vector<std::vector<float>> animated_boxes;
  std::vector<ExtClip> clips;
  double step = 0.0;
  double kg_error = -1.0;   // encoder-measured, -1 if absent
  double max_error = -1.0;  // encoder-measured, relative to bbox diagonal, -1 if absent
  DecodedForm form;
  // streamFeatures (version 2; absent in files of the earlier form: has_features false).
  bool has_features = false;
  std::vector<std::string> features;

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

// The shortest decimal that reads back as the same float32, as a double (JSON numbers of
// float32 values: accessor min/max, decodedForm).
double ShortestFloat(float f);

// True if the mesh carries the extension object.
bool HasExtension(const tinygltf::Mesh& mesh);
bool HasExtensionJson(const Document& doc, int mesh);

}  // namespace mpgltf
