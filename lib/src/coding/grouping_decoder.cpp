#include "coding/grouping_decoder.h"

#include "coding/grouping_shared.h"
#include "entropy/range_decoder.h"
#include "morphpack/morphpack.h"

namespace morphpack {

int DecodeGrouping(const uint8_t* payload, size_t size, const std::vector<uint32_t>& level_vertex_counts,
                   DecimationMesh* mesh, std::vector<LevelRecord>* levels, std::string* message) {
  const uint32_t level_count = uint32_t(level_vertex_counts.size());
  levels->assign(level_count, LevelRecord{});
  RangeDecoder dec(payload, size);
  BitModel models[kGroupingContexts];
  for (uint32_t step = 1; step <= level_count; ++step) {
    LevelRecord& rec = (*levels)[step - 1];
    rec.link_offsets.push_back(0);
    bool ok = RunDecimationStep(mesh, step,
                                [&](uint32_t, const RemovalPlan& plan) -> int {
                                  int bit = dec.Decode(&models[GroupingContext(step, plan.cycle.size())]);
                                  return dec.Failed() ? -1 : bit;
                                },
                                &rec);
    if (!ok) {
      *message = "GROUPING: range-coded data ends early or is corrupt at level " + std::to_string(step);
      return dec.Truncated() ? MPK_ERROR_TRUNCATED : MPK_ERROR_CORRUPT;
    }
    if (rec.vertices.size() != level_vertex_counts[step - 1]) {
      *message = "GROUPING: level " + std::to_string(step) + " removes " + std::to_string(rec.vertices.size()) +
                 " vertices, the header declares " + std::to_string(level_vertex_counts[step - 1]);
      return MPK_ERROR_TOPOLOGY;
    }
  }
  if (!dec.AtExactEnd()) {
    *message = dec.Failed() ? "GROUPING: range-coded data ends early or is corrupt" : "GROUPING: bytes left after the last level";
    return dec.Truncated() ? MPK_ERROR_TRUNCATED : (dec.Corrupt() ? MPK_ERROR_CORRUPT : MPK_ERROR_TRAILING);
  }
  return MPK_OK;
}

}  // namespace morphpack
