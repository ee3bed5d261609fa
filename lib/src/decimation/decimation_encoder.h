// Encoder side of the decimation (paper sections 3 and 4): which vertices each level removes.
#pragma once

#include <cstdint>
#include <vector>

#include "decimation/decimation_mesh.h"

namespace morphpack {

struct DecimationOptions {
  uint32_t max_steps = 12;
  double queue_fraction = 0.8;   // only the best-predicted part of the queue (section 4)
  double min_angle = 0.05;       // radians
  double min_step_fraction = 0.01;  // stop when a step removes fewer of the alive vertices
};

struct DecimationResult {
  uint32_t steps = 0;
  std::vector<LevelRecord> levels;  // levels[s-1]
  // The coded grouping decisions of every step, in canonical order: context and bit.
  std::vector<std::vector<std::pair<uint8_t, uint8_t>>> decisions;
};

// features: V x D row-major (the vertices' leading PCA coefficients) for the NA prediction
// cost; frame0: V x 3 positions of the first frame for the geometric checks.
DecimationResult Decimate(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                          const float* features, uint32_t feature_dim, const float* frame0,
                          const DecimationOptions& options);

// Replays steps 1..steps of a decimation on a fresh mesh (as the decoder does).
void ReplayDecimation(DecimationMesh* mesh, const DecimationResult& result, uint32_t steps);

}  // namespace morphpack
