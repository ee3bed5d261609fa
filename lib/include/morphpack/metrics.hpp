// Error measures between an original and a decoded dynamic mesh (spec section 10 defines the KG error;
// the paper's equation (3), after Karni and Gotsman).
#pragma once

#include "morphpack/types.hpp"

namespace morphpack {

struct ErrorReport {
  double kg_error = 0.0;         // consensus KG: 100 ||A - A'|| / ||A - E(A)||, E(A) per-frame
                                 // per-axis centroid
  double max_error = 0.0;        // max vertex distance / bounding-box diagonal of the original
  double max_error_abs = 0.0;    // the same in position units
  double rms_surface = -1.0;     // per-frame RMS surface-to-surface distance (symmetric,
                                 // Metro style), averaged over frames; -1 if not computed
  double bbox_diagonal = 0.0;
};

// Both meshes must have the same vertex and frame counts. rms_surface is computed only when
// with_surface is set (it samples the surfaces and is the slow part).
Status CompareSequences(const DynamicMesh& original, const DynamicMesh& decoded, ErrorReport* out,
                        bool with_surface = false);

// KG error alone, with positions frame-major as in DynamicMesh.
double KGError(const DynamicMesh& original, const DynamicMesh& decoded);

// Bytes Draco's edgebreaker (compression level 10) spends on this triangle list: the
// connectivity cost as the paper counts it (its equation 4). -1 when built without Draco.
long DracoConnectivityBytes(const std::vector<uint32_t>& triangles, uint32_t vertex_count);

// Bounding-box diagonal over all frames.
double BoundingBoxDiagonal(const DynamicMesh& mesh);

}  // namespace morphpack
