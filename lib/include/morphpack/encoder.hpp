// morphpack encoder: the C++ API (spec/README.md; the paper's sections 3 and 4).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "morphpack/decoder.hpp"  // EncodedSection; DecodeContainer and DecodeSections
#include "morphpack/types.hpp"

namespace morphpack {

// What the caller controls. Exactly one rate-control mode applies.
struct EncoderOptions {
  enum class RateControl {
    kTargetKG,        // smallest stream with KG error <= target_kg
    kMaxError,        // smallest stream with max vertex error <= max_error * bbox diagonal
    kFixed,           // basis_count and step as given
  };
  RateControl rate_control = RateControl::kTargetKG;
  double target_kg = 0.1428;
  double max_error = 0.0;   // relative to the bounding-box diagonal of all frames
  uint32_t basis_count = 0; // kFixed: K
  double step = 0.0;        // kFixed: coefficient quantization step, in position units
                            // (0 = derived from the bounding box: diagonal / 2^12)

  // Decimation levels: -1 lets the encoder choose the count with the smallest stream;
  // 0 disables simplification (parallelogram prediction over the whole mesh, as Coddyac);
  // N > 0 asks for at most N levels.
  int max_levels = -1;

  // Encoder-side decimation parameters (paper section 4).
  double queue_fraction = 0.8;    // only the best-predicted part of the queue is removed
  double min_angle = 0.05;        // radians: smallest corner angle of a new triangle
  uint32_t max_basis = 0;         // 0 = automatic upper bound of the search; N: K <= N (the
                                  // searches try K = N itself when they reach it)

  // Quantizer tuning (docs/codec-results.md gives the measurements behind the defaults).
  double basis_step_scale = 1.0;  // basis step = scale * step / sqrt(energy of the vector)
  double rounding_offset = 0.4;   // residual r -> sign(r) floor(|r| + offset); 0.5 = rounding
  // > 0: rate-distortion quantization instead of the dead zone: each residual is rounded or
  // moved one step toward zero, whichever costs less in (error / step)^2 + rdo_lambda * bits
  // under the live context model. 0: the dead-zone rounding above.
  double rdo_lambda = 0.1;       // measured in docs/codec-results.md ("Rate-distortion quantization")

  // Bytes a container spends per basis vector outside the stream (glTF: three target
  // accessors per primitive in the JSON). Added to the size the search minimises, so that
  // it weighs a larger basis at its real cost.
  double container_bytes_per_basis = 0.0;

  // Carry the triangle list in the stream (a CONNECTIVITY section, spec A.15) instead of
  // leaving it to the container. The connectivity coder renumbers the vertices in its
  // traversal order (EncodeResult::vertex_order) and may reorder the triangles
  // (EncodeResult::triangles); the caller applies the same order to anything else it stores
  // per vertex.
  bool connectivity_in_stream = false;

  // Code the BASIS values and the COARSE/LEVEL residuals with static tables and rANS (spec
  // A.16, bitstream 1.2) instead of the adaptive range coder: the same values, so the same
  // error; a larger stream that decodes faster (docs/codec-results.md, "Static tables").
  // A 1.0/1.1 decoder refuses such a stream at its HEADER (A.3-5).
  bool static_tables = false;

  // Weight of each vertex in the error the target is checked on (spec A.12.8): the KG error
  // and its per-frame centroid count vertex v weight[v] times. The glTF writer passes how many
  // glTF vertices each welded vertex stands for, so that the target holds where `morphpack
  // eval` measures it (over the glTF vertices, seams split). Empty: 1 each; otherwise one
  // finite, non-negative weight per vertex, not all zero. The maximum error is unweighted.
  std::vector<double> vertex_weights;

  // Progress callback, called with a fraction in [0, 1] and a phase name; may be empty.
  void (*progress)(double fraction, const char* phase, void* user) = nullptr;
  void* progress_user = nullptr;
};

struct EncodeStats {
  uint32_t basis_count = 0;
  uint32_t level_count = 0;
  double step = 0.0;
  double kg_error = 0.0;        // consensus KG (spec section 10) of the decoded result
  double max_error = 0.0;       // max vertex error / bbox diagonal
  double bbox_diagonal = 0.0;
  std::vector<uint32_t> level_vertex_counts;  // vertices removed at level 1..n
  uint32_t coarse_vertex_count = 0;
  // Bytes per part, and the empirical (order-0) entropy of the same residual symbols.
  size_t header_bytes = 0, basis_bytes = 0, grouping_bytes = 0, coarse_bytes = 0;
  size_t connectivity_bytes = 0;  // the CONNECTIVITY section, 0 without one
  std::vector<size_t> level_bytes;  // index i: level i+1
  double residual_entropy_bits = 0.0;  // order-0 entropy * count, coarse + levels
  double residual_coded_bits = 0.0;    // what the range coder spent on them
  size_t total_bytes() const;
  double encode_seconds = 0.0;
};

struct EncodeResult {
  std::vector<EncodedSection> sections;  // in stream order: header, [connectivity], basis,
                                         // grouping, coarse, level n, ..., level 1
  EncodeStats stats;
  // With connectivity_in_stream: vertex_order[v] is the stream's index of input vertex v, and
  // triangles the list the decoder will produce, in stream numbering. Otherwise vertex_order
  // is empty (the identity) and triangles the input's.
  std::vector<uint32_t> vertex_order;
  std::vector<uint32_t> triangles;
};

// Encodes a dynamic mesh. Fails with a message on unusable input (no frames, NaN, index out
// of range) or options.
Status Encode(const DynamicMesh& mesh, const EncoderOptions& options, EncodeResult* result);

// The vertex order and triangle list that Encode with connectivity_in_stream gives `mesh`
// (spec A.15: the connectivity coder's traversal order), without encoding anything else:
// new_from_old[v] is the stream index of vertex v. Lets a caller reorder data of its own, or
// line up a decoded result with its source (morphpack eval does).
Status StreamVertexOrder(const DynamicMesh& mesh, std::vector<uint32_t>* new_from_old,
                         std::vector<uint32_t>* triangles);

// `mesh` with vertex v renumbered to new_from_old[v] (a permutation of the vertex count): the
// positions of every frame move, and the triangle indices are mapped.
DynamicMesh RenumberVertices(const DynamicMesh& mesh, const std::vector<uint32_t>& new_from_old);

// The standalone container (spec A.10): triangles (version 1, or none in version 2 when the
// stream has its CONNECTIVITY section) and all sections in one buffer.
std::vector<uint8_t> PackContainer(const DynamicMesh& mesh, const EncodeResult& result);

}  // namespace morphpack
