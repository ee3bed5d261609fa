// The coarse-mesh traversal shared by encoder and decoder (spec A.7.1): the order in which
// the vertices of the coarsest mesh are visited, and which decoded vertices predict each
// (paper equation 1; the prediction itself is prediction/coarse_prediction.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decimation/decimation_mesh.h"

namespace morphpack {

// How a coarse vertex is predicted (spec A.7.2).
enum class CoarsePredictor : uint8_t {
  kFirst = 0,         // first vertex of a component: from the previous component's first
  kDelta = 1,         // from one vertex
  kAverage = 2,       // rounded average of two vertices
  kParallelogram = 3  // rounded average of m parallelograms b + c - a, paper equation (1)
};

// Vertices with more incident triangles wait until last in their component (spec A.7.1).
constexpr size_t kMaxGateFan = 64;

struct CoarseStep {
  uint32_t vertex;
  CoarsePredictor predictor;
  uint32_t ref_begin;  // into CoarseOrder::refs
  uint32_t ref_count;  // kFirst: 0 or 1 (previous root); kDelta: 1; kAverage: 2;
                       // kParallelogram: 3m, triples (a, b, c) predicting a + b - c
};
constexpr uint32_t kNoVertex = 0xFFFFFFFFu;

struct CoarseOrder {
  std::vector<CoarseStep> steps;
  std::vector<uint32_t> refs;
  size_t size() const { return steps.size(); }
  const uint32_t* Refs(const CoarseStep& s) const { return refs.data() + s.ref_begin; }
};

// Order and predictors of every alive vertex of the (coarse) mesh, spec A.7.1: component by
// component, each vertex chosen when the most parallelograms can predict it.
CoarseOrder TraverseCoarse(const DecimationMesh& mesh);

}  // namespace morphpack
