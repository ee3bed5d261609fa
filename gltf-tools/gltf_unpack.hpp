// Decoding the extension into standard glTF (spec/README.md, "Decoded form").
//
// The decoded form of a mesh with K basis vectors, coefficient step s and the scaling of
// spec section 2 (DecodedForm: base offset c, mean scale D, basis exponents e): every
// primitive keeps its attributes, its POSITION becomes frame 0 of the decoded sequence moved
// by c, and it has 3K+3 POSITION morph targets: target 3k+a moves vertex v by q_vk * 2^e_a
// along axis a, targets 3K+a move every vertex by D_a along axis a. Each clip's sampler
// output holds, at clip frame j (codec frame g = first + j),
//   w[3k+a] = s * (B_k[a][g] - B_k[a][0]) * 2^-e_a,  w[3K+a] = (m[a][g] - m[a][0] - c_a) / D_a,
// and mesh.weights are the weights of codec frame 0 (so the rest pose is frame 0). With
// c = 0, D = 1, e = 0 this is the form of files without `decodedForm` (extension version 1).
// The same code writes pack's fallback data and unpack's output.
#pragma once

#include <vector>

#include "extension.hpp"
#include "morphpack/morphpack.h"

namespace mpgltf {

struct DecodedMesh {
  mpk_info info{};
  std::vector<float> mean;          // 3F: x of every frame, then y, then z
  std::vector<float> basis;         // K * 3F
  std::vector<float> coefficients;  // V * K
  std::vector<int32_t> quantized;   // V * K (unrefined levels hold their integer prediction)
  std::vector<uint32_t> triangles;  // the derived welded triangles
  std::vector<std::vector<uint32_t>> vertex_maps;  // per primitive
  uint32_t levels_decoded = 0;
};

// Checks the rules that need the stream and the model (HEADER_MISMATCH, VERTEX_MAP_*,
// TRIANGLE_COUNT_MISMATCH, TARGET_LAYOUT_INVALID, CLIP_*, STEP_MISMATCH) and decodes the
// sections, the first `levels` LEVEL sections only if levels >= 0. `check_targets` also
// checks the decoded-form layout (TARGET_LAYOUT_INVALID, CLIP_OUTPUT_INVALID): pack decodes
// its own stream before it writes that layout.
Status DecodeMeshExtension(const Document& doc, int mesh, const MeshExtension& ext, int levels,
                           bool check_targets, DecodedMesh* out);

// Per codec vertex and axis, the smallest and largest decoded coordinate over all codec frames
// and the frame-0 coordinate, in f64 from m, B_k, s and q (spec section 10); 3 per vertex.
struct VertexRanges {
  std::vector<double> lo, hi, frame0;
  double magnitude = 0;  // the largest |coordinate| over all vertices and frames
};
void ComputeVertexRanges(const DecodedMesh& d, VertexRanges* out);

// The writer's scaling (spec section 2): the base box centred in the animated box, the mean
// targets covering the difference, the basis targets scaled by powers of two to stay within
// it, all padded by the position tolerance of section 10 so that the box an engine derives
// from min/max (three.js computeBounds) contains every decoded frame.
DecodedForm ChooseDecodedForm(const DecodedMesh& d, const VertexRanges& ranges);

// Per primitive, the box of its decoded positions over all codec frames, rounded outward to
// float32 (min x y z, max x y z): primitives[i].animatedMin / animatedMax (spec 3.3).
std::vector<std::vector<float>> AnimatedBoxes(const DecodedMesh& d, const VertexRanges& ranges);

// The weights of codec frame 0 (mesh.weights of the decoded form): 3K zeros, then -c_a/D_a.
std::vector<double> RestWeights(const DecodedMesh& d, const DecodedForm& form);

// The HEADER flags as streamFeatures names (spec 3.1), in flag-bit order.
std::vector<std::string> StreamFeatures(const mpk_info& info);

// Writes the decoded form into the model: new POSITION, target and weight-output accessors
// (with data when `with_data`, else without buffer view and with min/max only), the default
// weights of the mesh (and of its nodes that have weights) set to the rest weights.
void ApplyDecoded(tinygltf::Model* model, int mesh, const MeshExtension& ext,
                  const DecodedMesh& decoded, const DecodedForm& form, bool with_data);

// Decoded positions of every codec vertex at codec frame g (3 floats each).
void DecodedFrame(const DecodedMesh& d, uint32_t g, std::vector<float>* out);

// unpack: decodes every mesh with the extension, removes it, compacts the buffers.
Status UnpackDocument(Document* doc, int levels, std::vector<std::string>* notes);

// The rules that need the whole document (spec section 6: R1 EXT_NOT_DECLARED, R2
// EXT_REQUIRED_WITHOUT_FALLBACK, R5 SECTION_VIEW_SHARED, R19 WEIGHTS_CHANNEL_UNLISTED, R20
// DEFAULT_WEIGHTS_INVALID, R22 MIN_MAX_MISMATCH, R23 FALLBACK_MISMATCH), given every mesh's
// extension and its full decode (DecodeMeshExtension with check_targets).
Status CheckDocumentRules(const Document& doc, const std::vector<std::pair<int, MeshExtension>>& exts,
                          const std::vector<DecodedMesh>& decoded);

// Reads all mesh extensions of a document; meshes without it are skipped.
Status ParseAllExtensions(const Document& doc, std::vector<std::pair<int, MeshExtension>>* out);

}  // namespace mpgltf
