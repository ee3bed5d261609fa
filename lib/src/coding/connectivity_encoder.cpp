// Triangle-list coder (spec/connectivity.md). The encoder and the decoder run the very same
// gate machine (GateMachine below) and the very same context selection, so the only thing the
// encoder adds is the choice of which remaining triangle to report across a gate.
#include "coding/connectivity_encoder.h"

#include <algorithm>

#include "entropy/range_encoder.h"

namespace morphpack {

using namespace connectivity;

Status EncodeConnectivity(uint32_t vertex_count, const std::vector<uint32_t>& triangles,
                          ConnectivityEncoding* out) {
  if (triangles.size() % 3 != 0) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: index count is not a multiple of 3");
  }
  if (vertex_count > kConnectivityMaxVertices) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: more than 2^24 vertices");
  }
  if (triangles.size() / 3 > kConnectivityMaxTriangles) {
    return Status::Error(StatusCode::kInvalidArgument, "connectivity: more than 2^25 triangles");
  }
  for (size_t i = 0; i < triangles.size(); ++i) {
    if (triangles[i] >= vertex_count) {
      return Status::Error(StatusCode::kInvalidArgument,
                           "connectivity: index " + std::to_string(triangles[i]) + " of triangle " +
                               std::to_string(i / 3) + " is not below the vertex count " +
                               std::to_string(vertex_count));
    }
  }
  const uint32_t V = vertex_count;
  const uint32_t T = uint32_t(triangles.size() / 3);

  // Half-edges of the non-degenerate triangles grouped by origin, sorted by destination, so
  // "the remaining triangles containing b -> a" is a binary search (degenerate triangles are
  // only ever coded as seeds, spec 4.6).
  struct HalfEdge {
    uint32_t to, third, tri;
  };
  std::vector<uint32_t> first(size_t(V) + 1, 0);
  for (uint32_t t = 0; t < T; ++t) {
    const uint32_t* v = &triangles[size_t(t) * 3];
    if (IsDegenerate(v[0], v[1], v[2])) continue;
    for (int k = 0; k < 3; ++k) first[v[k] + 1]++;
  }
  for (uint32_t v = 0; v < V; ++v) first[v + 1] += first[v];
  std::vector<HalfEdge> half(first[V]);
  {
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t t = 0; t < T; ++t) {
      const uint32_t* v = &triangles[size_t(t) * 3];
      if (IsDegenerate(v[0], v[1], v[2])) continue;
      for (int k = 0; k < 3; ++k) half[fill[v[k]]++] = {v[(k + 1) % 3], v[(k + 2) % 3], t};
    }
  }
  for (uint32_t v = 0; v < V; ++v) {
    std::sort(half.begin() + first[v], half.begin() + first[v + 1], [](const HalfEdge& x, const HalfEdge& y) {
      return x.to != y.to ? x.to < y.to : x.tri < y.tri;
    });
  }

  out->bytes.clear();
  out->triangles.clear();
  out->triangles.reserve(triangles.size());
  out->new_from_old.assign(V, kNil);
  std::vector<uint8_t> visited(T, 0);
  uint32_t next_index = 0;
  uint32_t count = 0;
  uint32_t seed_cursor = 0;
  int prev = kPrevSeed;
  int prev_found = 1;

  RangeEncoder enc(&out->bytes);
  Models m;
  GateMachine machine(V);  // runs on old ids

  auto emit = [&](uint32_t x, uint32_t y, uint32_t z) {
    out->triangles.push_back(out->new_from_old[x]);
    out->triangles.push_back(out->new_from_old[y]);
    out->triangles.push_back(out->new_from_old[z]);
    ++count;
  };

  while (count < T) {
    uint32_t g;
    if (!machine.PopOpen(&g)) {
      // Spec 4.6: seed = first triangle not yet coded, in input order, as given.
      while (visited[seed_cursor]) ++seed_cursor;
      uint32_t t = seed_cursor;
      visited[t] = 1;
      const uint32_t* v = &triangles[size_t(t) * 3];
      for (int k = 0; k < 3; ++k) {
        bool fresh = out->new_from_old[v[k]] == kNil;
        enc.Encode(&m.seed_fresh[k], fresh ? 1 : 0);
        if (fresh) {
          out->new_from_old[v[k]] = next_index++;
        } else {
          EncodeInteger(&enc, &m.seed_vertex, int32_t(next_index - 1 - out->new_from_old[v[k]]));
        }
      }
      emit(v[0], v[1], v[2]);
      if (!IsDegenerate(v[0], v[1], v[2])) machine.AddSeed(v[0], v[1], v[2]);
      prev = kPrevSeed;
      continue;
    }
    const uint32_t a = machine.gate(g).from, b = machine.gate(g).to;
    machine.Close(g);
    const uint32_t lo = first[b], hi = first[b + 1];
    uint32_t begin = uint32_t(std::lower_bound(half.begin() + lo, half.begin() + hi, a,
                                               [](const HalfEdge& h, uint32_t key) { return h.to < key; }) -
                              half.begin());
    for (int repeat = 0; count < T; repeat = 1) {
      // Skip the coded prefix of the b -> a run so that many copies of one triangle stay linear.
      while (begin < hi && half[begin].to == a && visited[half[begin].tri]) ++begin;
      Candidates cand = machine.Find(a, b);
      // The encoder's only freedom (spec 4.6): among the remaining triangles across the gate,
      // report the one whose third vertex is cheapest, in coding order: first right, first
      // left, new, second right, second left, explicit.
      auto rank_of = [&](uint32_t c) -> uint32_t {
        for (int r = 0; r < 2; ++r) if (cand.valid[r] && cand.vertex[r] == c) return uint32_t(r);
        if (out->new_from_old[c] == kNil) return 2;
        for (int r = 2; r < 4; ++r) if (cand.valid[r] && cand.vertex[r] == c) return uint32_t(r + 1);
        return 5;
      };
      uint32_t best = kNil, best_rank = 6;
      for (uint32_t i = begin; i < hi && half[i].to == a; ++i) {
        if (visited[half[i].tri]) continue;
        uint32_t rank = rank_of(half[i].third);
        if (rank < best_rank) {
          best_rank = rank;
          best = i;
        }
      }
      enc.Encode(&m.exists[repeat][repeat ? 1 : prev_found][cand.shape], best != kNil ? 1 : 0);
      if (!repeat) prev_found = best != kNil ? 1 : 0;
      if (best == kNil) break;
      const uint32_t c = half[best].third;
      visited[half[best].tri] = 1;
      // Symbol tree of spec 4.3: one bit per usable alternative until the chosen one.
      static const int kOrder[5] = {kSlotRight, kSlotLeft, -1, kSlotRight2, kSlotLeft2};
      int cls = kPrevExplicit;
      for (uint32_t k = 0; k < 5; ++k) {
        int s = kOrder[k];
        if (s < 0) {
          enc.Encode(&m.fresh[prev][cand.shape], best_rank == k ? 1 : 0);
        } else if (cand.valid[s]) {
          enc.Encode(SlotModel(&m, s, prev, cand.shape), best_rank == k ? 1 : 0);
        }
        if (best_rank == k) {
          cls = s < 0 ? kPrevNew : s == kSlotLeft ? kPrevLeft : s == kSlotRight
              ? (cand.shape == kShapeSame ? kPrevClose : kPrevRight) : kPrevDeep;
          break;
        }
      }
      if (cls == kPrevNew) out->new_from_old[c] = next_index++;
      if (cls == kPrevExplicit) {
        EncodeInteger(&enc, &m.explicit_vertex,
                      int32_t(int64_t(out->new_from_old[c]) - int64_t(out->new_from_old[a])));
      }
      emit(b, a, c);
      machine.Attach(cand, a, b, c);
      prev = cls;
    }
  }
  enc.Finish();

  // Unreferenced vertices last, in old order (spec 5).
  for (uint32_t v = 0; v < V; ++v) {
    if (out->new_from_old[v] == kNil) out->new_from_old[v] = next_index++;
  }
  return Status::Ok();
}

}  // namespace morphpack
