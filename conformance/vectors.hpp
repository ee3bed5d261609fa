// What a conforming decoder must reproduce for a conformance vector (spec A.13): the
// quantized coefficients bit for bit after every prefix of levels (as FNV-1a 64 hashes), and
// the positions of the first and last frame within a tolerance.
#pragma once

#include <cstdint>
#include <vector>

#include "morphpack/types.hpp"

namespace morphpack {

struct VectorExpectation {
  uint32_t vertex_count = 0, frame_count = 0, basis_count = 0, level_count = 0;
  std::vector<uint64_t> prefix_hashes;  // index r: after r LEVEL sections (0..level_count)
  std::vector<int32_t> quantized;       // full decode, V x K
  std::vector<float> positions;         // full decode: frame 0 then frame F-1, V x 3 each
  double position_tolerance = 0;        // absolute, per coordinate
  // The full-resolution triangle list the decoder works on (decoded from the CONNECTIVITY
  // section in version 2 containers, spec A.15), 3 indices per triangle.
  std::vector<uint32_t> triangles;
};

// FNV-1a 64 over the little-endian bytes of the values.
uint64_t Fnv1a64(const std::vector<int32_t>& values);
uint64_t Fnv1a64(const std::vector<uint32_t>& values);

// Decodes a container with the project's decoder, section by section.
Status ComputeExpectation(const std::vector<uint8_t>& container, VectorExpectation* out);

}  // namespace morphpack

// ---------------------------------------------------------------------------------------
// Coverage and replay for the extended vector set (conformance/README.md, "File formats").

#include <nlohmann/json.hpp>
#include <string>

namespace morphpack {

// What a container exercises in a decoder, measured from its bytes with the library's
// shared code (the decimation replay of A.6 on the decoded GROUPING bits, the coarse
// traversal of A.7.1, the BASIS decoder of A.5) and the C API (q after the full decode):
// the "covers" object of conformance/vectors/manifests/valid.json. Fails on an invalid container.
Status AnalyzeCoverage(const std::vector<uint8_t>& container, nlohmann::ordered_json* covers);

// Per prefix (after COARSE, after each LEVEL): the FNV-1a 64 hash and count of the triangles
// the decoder shows (mpk_decoder_get_triangles, A.8.5); the hash of the full-resolution list
// (mpk_decoder_get_indices) and of the dequantized mean and basis (mpk_decoder_get_basis,
// the binary32 bit patterns, mean first).
struct VectorExtras {
  std::vector<uint64_t> mesh_hashes;
  std::vector<uint64_t> mesh_triangle_counts;
  uint64_t indices_hash = 0;
  uint64_t basis_hash = 0;
};
Status ComputeExtras(const std::vector<uint8_t>& container, VectorExtras* out);

// Where the decoding of a container stops, through the C API section by section (as a
// loader does) next to mpk_decode_container: stage "container" (a check of A.10 on the
// container's own fields), "header" (mpk_read_header on section 0), "create"
// (mpk_decoder_create: A.9), "section" (mpk_decoder_add_section of section `section`, with
// the decoder's last message), or "ok".
struct ReplayOutcome {
  int container_result = 0;   // mpk_decode_container
  std::string stage;
  int section = -1;
  int result = 0;             // the replay's result (equal to container_result for every vector)
  std::string message;
};
ReplayOutcome ReplayContainer(const std::vector<uint8_t>& container);

std::string Hex64(uint64_t v);

}  // namespace morphpack
