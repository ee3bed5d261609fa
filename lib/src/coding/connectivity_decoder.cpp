// Triangle-list coder (spec/connectivity.md). The encoder and the decoder run the very same
// gate machine (GateMachine below) and the very same context selection, so the only thing the
// encoder adds is the choice of which remaining triangle to report across a gate.
#include "coding/connectivity_decoder.h"

#include <algorithm>

#include "entropy/range_decoder.h"

namespace morphpack {

using namespace connectivity;

bool DecodeConnectivity(const uint8_t* data, size_t size, uint32_t vertex_count,
                        uint32_t triangle_count, std::vector<uint32_t>* triangles,
                        std::string* message) {
  auto fail = [&](const std::string& why) {
    if (message) *message = "connectivity: " + why;
    triangles->clear();
    return false;
  };
  triangles->clear();
  if (vertex_count > kConnectivityMaxVertices || triangle_count > kConnectivityMaxTriangles) {
    return fail("vertex or triangle count over the limits");
  }
  if (data == nullptr && size != 0) return fail("no data");
  static const uint8_t kEmpty = 0;
  RangeDecoder dec(data ? data : &kEmpty, size);
  const uint32_t V = vertex_count;
  const uint32_t T = triangle_count;
  // Memory follows what the payload actually decodes, not the counts of the HEADER: a short,
  // truncated or corrupt payload claiming 2^25 triangles and 2^24 vertices must fail before
  // allocating for them (threat model: a few hundred bytes took 0.7 s and 475 MB under ASan
  // when the whole output and the per-vertex lists were allocated up front; fuzz/README.md
  // F5). The output grows by doubling; the gate lists by one vertex per new vertex.
  triangles->reserve(std::min<size_t>(size_t(T), 1024 + 64 * size) * 3);
  uint32_t next_index = 0;
  uint32_t count = 0;
  int prev = kPrevSeed;
  int prev_found = 1;
  Models m;
  GateMachine machine(0);
  auto emit = [&](uint32_t x, uint32_t y, uint32_t z) {
    triangles->push_back(x);
    triangles->push_back(y);
    triangles->push_back(z);
    ++count;
  };

  auto cut = [&]() { return fail(dec.Truncated() ? "truncated stream" : "corrupt stream"); };

  while (count < T) {
    if (dec.Failed()) return cut();
    uint32_t g;
    if (!machine.PopOpen(&g)) {
      uint32_t v[3];
      for (int k = 0; k < 3; ++k) {
        if (dec.Decode(&m.seed_fresh[k])) {
          if (next_index >= V) return fail("seed vertex past the vertex count");
          v[k] = next_index++;
          machine.ReachOneMore();
        } else {
          int32_t d;
          if (!DecodeInteger(&dec, &m.seed_vertex, &d)) return cut();
          if (d < 0 || uint32_t(d) >= next_index) return fail("seed vertex reference out of range");
          v[k] = next_index - 1 - uint32_t(d);
        }
      }
      emit(v[0], v[1], v[2]);
      if (!IsDegenerate(v[0], v[1], v[2])) machine.AddSeed(v[0], v[1], v[2]);
      prev = kPrevSeed;
      continue;
    }
    const uint32_t a = machine.gate(g).from, b = machine.gate(g).to;
    machine.Close(g);
    for (int repeat = 0; count < T; repeat = 1) {
      Candidates cand = machine.Find(a, b);
      int found = dec.Decode(&m.exists[repeat][repeat ? 1 : prev_found][cand.shape]);
      if (!repeat) prev_found = found;
      if (!found) break;
      // Symbol tree of spec 4.3, in the order the encoder ranks the alternatives.
      static const int kOrder[5] = {kSlotRight, kSlotLeft, -1, kSlotRight2, kSlotLeft2};
      uint32_t c = kNil;
      int cls = kPrevExplicit;
      for (int k = 0; k < 5; ++k) {
        int s = kOrder[k];
        if (s < 0) {
          if (dec.Decode(&m.fresh[prev][cand.shape])) {
            if (next_index >= V) return fail("new vertex past the vertex count");
            c = next_index++;
            machine.ReachOneMore();
            cls = kPrevNew;
            break;
          }
        } else if (cand.valid[s] && dec.Decode(SlotModel(&m, s, prev, cand.shape))) {
          c = cand.vertex[s];
          cls = s == kSlotLeft ? kPrevLeft : s == kSlotRight
              ? (cand.shape == kShapeSame ? kPrevClose : kPrevRight) : kPrevDeep;
          break;
        }
      }
      if (cls == kPrevExplicit) {
        int32_t d;
        if (!DecodeInteger(&dec, &m.explicit_vertex, &d)) return cut();
        int64_t x = int64_t(a) + d;
        if (x < 0 || x >= int64_t(next_index)) return fail("explicit vertex out of range");
        c = uint32_t(x);
        // Spec 4.3: an explicit vertex is never a gate end nor a usable candidate (the encoder
        // would have used the shorter symbol), so such a stream is invalid.
        bool named = c == a || c == b;
        for (int s = 0; s < kSlotCount; ++s) named = named || (cand.valid[s] && cand.vertex[s] == c);
        if (named) return fail("explicit vertex that a shorter symbol names");
      }
      emit(b, a, c);
      machine.Attach(cand, a, b, c);
      prev = cls;
    }
  }
  if (!dec.AtExactEnd()) {
    if (dec.Failed()) return cut();
    return fail("bytes left over after the last triangle");
  }
  return true;
}

}  // namespace morphpack
