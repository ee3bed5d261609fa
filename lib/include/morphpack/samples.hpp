// Generated sample sequences (morphpack_samples): dynamic meshes made without external data,
// for the quick start, tests and fuzz seeds.
#pragma once

#include <cstdint>

#include "morphpack/types.hpp"

namespace morphpack {

// A generated sequence for samples and tests (no external data): a closed surface, a sheet
// with a boundary, several components, a non-manifold spot.
enum class SampleShape { kBlob, kSheet, kComponents, kNonManifold };
DynamicMesh MakeSampleSequence(SampleShape shape, uint32_t resolution, uint32_t frames);

}  // namespace morphpack
