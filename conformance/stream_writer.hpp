// A stream writer for conformance vectors that the encoder cannot produce (spec A.13): it
// writes every section from a plan (triangles, quantized basis, final quantized
// coefficients, which vertices each decimation step removes, the correction of each LEVEL
// section) with the library's own section coders, so that a vector can force a decoder path
// (a degree-3 removal, a predictor order, alpha = 1, K = 0, a subnormal step, ...) while the
// decoded coefficients stay exactly the plan's. Used by make_vectors only; not part of the
// library, not an encoder (it takes q as given, the encoder chooses it).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coding/basis_shared.h"
#include "decimation/decimation_mesh.h"
#include "morphpack/types.hpp"

namespace morphpack {

struct StreamPlan {
  uint32_t vertex_count = 0, frame_count = 0, basis_count = 0;
  float step = 1.0f;               // HEADER step
  bool connectivity = false;       // flag bit 0: a CONNECTIVITY section, container version 2
  bool static_tables = false;      // flag bit 1: static-table coding
  std::vector<uint32_t> triangles; // full-resolution list, 3 per triangle
  QuantizedBasis basis;            // K + 1 steps, orders and 3F values each
  std::vector<int32_t> q;          // final quantized coefficients, V x K vertex-major
  uint32_t max_levels = 0;         // decimation steps asked for; a step removing nothing ends them
  // Whether step s (1-based) removes candidate v with the given plan; default: every candidate.
  std::function<bool(uint32_t s, uint32_t v, const RemovalPlan& plan)> remove;
  std::vector<uint8_t> alpha;      // alpha[s - 1]: correction of LEVEL s (missing: 0)
};

struct WrittenStream {
  std::vector<std::vector<uint8_t>> sections;  // framed, stream order
  std::vector<uint32_t> triangles;             // the decoder's full-resolution list (stream numbering)
  std::vector<int32_t> q;                      // the plan's q in stream numbering
  std::vector<uint32_t> new_from_old;          // connectivity renumbering (identity otherwise)
  uint32_t level_count = 0;
  std::vector<uint8_t> container;              // A.10: version 1, or 2 with connectivity
};

// Fails when a step would remove no vertex with max_levels not reached only by stopping
// there (that is not a failure: the level count is the steps that removed something).
Status WriteStream(const StreamPlan& plan, WrittenStream* out);

// The container of A.10 around framed sections: version 2 (no indices) when the HEADER has
// flag bit 0, else version 1 with `triangles`.
std::vector<uint8_t> PackSections(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                                  const std::vector<std::vector<uint8_t>>& sections, bool connectivity);

}  // namespace morphpack
