// The GROUPING section, decoder half (spec A.6): one range-coded bit per removable vertex of
// every decimation step, replayed on the full mesh.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "decimation/decimation_mesh.h"

namespace morphpack {

// Replays level_vertex_counts.size() decimation steps on *mesh from the payload; levels[s-1]
// receives the vertices step s removes and their links. Checks each step's count against the
// HEADER's (A.6-3) and the end of the range-coded data (A.4-4). Returns 0 or a negative
// mpk_result, with *message naming the section and the cause.
int DecodeGrouping(const uint8_t* payload, size_t size, const std::vector<uint32_t>& level_vertex_counts,
                   DecimationMesh* mesh, std::vector<LevelRecord>* levels, std::string* message);

}  // namespace morphpack
