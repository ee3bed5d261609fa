#include "decimation/coarse_traversal.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

namespace morphpack {

namespace {

// The alive triangles around each vertex in ascending triangle index (spec A.7.1 visits gate
// triangles in that order), as one flat array: built once, so that evaluating a gate neither
// copies nor sorts.
struct Fans {
  std::vector<uint32_t> offsets;  // V + 1
  std::vector<uint32_t> tris;
  explicit Fans(const DecimationMesh& mesh) {
    // Counted from the triangles, not the mesh's incidence lists, so that a stream without
    // levels never builds those (DecimationMesh::EnsureIncident).
    const uint32_t n = mesh.vertex_count();
    offsets.assign(size_t(n) + 1, 0);
    for (size_t t = 0; t < mesh.triangle_slots(); ++t) {
      if (mesh.TriangleAlive(t)) ForEachDistinctCorner(mesh.triangle(t), [&](int, uint32_t u) { offsets[u + 1]++; });
    }
    for (uint32_t v = 0; v < n; ++v) offsets[v + 1] += offsets[v];
    tris.resize(offsets[n]);
    std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (size_t t = 0; t < mesh.triangle_slots(); ++t) {
      if (!mesh.TriangleAlive(t)) continue;
      ForEachDistinctCorner(mesh.triangle(t), [&](int, uint32_t u) { tris[fill[u]++] = uint32_t(t); });
    }
  }
  const uint32_t* begin(uint32_t v) const { return tris.data() + offsets[v]; }
  const uint32_t* end(uint32_t v) const { return tris.data() + offsets[v + 1]; }
  uint32_t size(uint32_t v) const { return offsets[v + 1] - offsets[v]; }
};

// Edges of the alive triangles with three distinct corners: for each edge, the corners
// opposite it, and the smallest triangle among those whose opposite corner is decoded (the
// parallelogram partner of spec A.7.1, kept as vertices are decoded). Each triangle corner
// knows the edge opposite it, so no lookup by vertex pair is needed.
struct EdgeTable {
  std::vector<uint32_t> corner_edge;  // 3 per triangle slot: edge opposite the corner
  std::vector<uint32_t> offsets;      // CSR over edges into opposite
  std::vector<uint32_t> opposite;     // opposite corner vertex of each triangle on the edge
  std::vector<uint32_t> partner;      // smallest triangle with decoded opposite corner

  explicit EdgeTable(const DecimationMesh& mesh) {
    const uint32_t n = mesh.vertex_count();
    const size_t slots = mesh.triangle_slots();
    corner_edge.assign(3 * slots, kNoVertex);
    // Half-edges bucketed by their smaller vertex (a counting sort), then each bucket sorted
    // by the larger one: linear but for the small per-vertex sorts.
    std::vector<uint32_t> start(size_t(n) + 1, 0);
    auto alive3 = [&](size_t t) {
      const Triangle& tri = mesh.triangle(t);
      return mesh.TriangleAlive(t) && tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2];
    };
    for (size_t t = 0; t < slots; ++t) {
      if (!alive3(t)) continue;
      const Triangle& tri = mesh.triangle(t);
      for (int c = 0; c < 3; ++c) start[std::min(tri[size_t((c + 1) % 3)], tri[size_t((c + 2) % 3)]) + 1]++;
    }
    for (uint32_t v = 0; v < n; ++v) start[v + 1] += start[v];
    struct HalfEdge {
      uint32_t high, corner;  // larger vertex of the edge; 3 * triangle + opposite corner
    };
    std::vector<HalfEdge> half(start[n]);
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < slots; ++t) {
      if (!alive3(t)) continue;
      const Triangle& tri = mesh.triangle(t);
      for (int c = 0; c < 3; ++c) {
        uint32_t a = tri[size_t((c + 1) % 3)], b = tri[size_t((c + 2) % 3)];
        half[fill[std::min(a, b)]++] = HalfEdge{std::max(a, b), uint32_t(3 * t + size_t(c))};
      }
    }
    opposite.reserve(half.size());
    for (uint32_t v = 0; v < n; ++v) {
      auto first = half.begin() + std::ptrdiff_t(start[v]), last = half.begin() + std::ptrdiff_t(start[v + 1]);
      std::sort(first, last, [](const HalfEdge& x, const HalfEdge& y) {
        return x.high != y.high ? x.high < y.high : x.corner < y.corner;
      });
      for (auto it = first; it != last; ++it) {
        if (it == first || it->high != (it - 1)->high) offsets.push_back(uint32_t(opposite.size()));
        corner_edge[it->corner] = uint32_t(offsets.size() - 1);
        opposite.push_back(mesh.triangle(it->corner / 3)[it->corner % 3]);
      }
    }
    offsets.push_back(uint32_t(opposite.size()));
    partner.assign(offsets.size() - 1, kNoVertex);
  }
  // The edge opposite corner c of triangle t (kNoVertex for a degenerate triangle).
  uint32_t Opposite(uint32_t t, int c) const { return corner_edge[3 * size_t(t) + size_t(c)]; }
};

// The parallelogram configurations that can predict undecoded vertex x now: for each alive
// triangle (a, b, x) in ascending triangle index with a and b decoded (a gate triangle), the
// edge's partner, if any, gives a + b - c. Also counts the gate triangles (the fallback when
// no parallelogram exists).
struct Gate {
  uint32_t parallelograms = 0;
  uint32_t triangles = 0;
};

Gate Evaluate(const DecimationMesh& mesh, const Fans& fans, const EdgeTable& edges, const std::vector<uint8_t>& decoded,
              uint32_t x, std::vector<uint32_t>* refs, uint32_t* fallback_a, uint32_t* fallback_b) {
  Gate g;
  for (const uint32_t* it = fans.begin(x); it != fans.end(x); ++it) {
    const uint32_t t = *it;
    const Triangle& tri = mesh.triangle(t);
    int at = tri[0] == x ? 0 : (tri[1] == x ? 1 : 2);
    uint32_t a = tri[size_t((at + 1) % 3)], b = tri[size_t((at + 2) % 3)];
    if (a == x || b == x || a == b || !decoded[a] || !decoded[b]) continue;
    if (g.triangles == 0 && fallback_a) {
      *fallback_a = a;
      *fallback_b = b;
    }
    g.triangles++;
    const uint32_t e = edges.Opposite(t, at);
    const uint32_t partner = e == kNoVertex ? kNoVertex : edges.partner[e];
    if (partner == kNoVertex) continue;
    const Triangle& ot = mesh.triangle(partner);
    uint32_t c = kNoVertex;
    for (uint32_t u : ot) {
      if (u != a && u != b) c = u;
    }
    g.parallelograms++;
    if (refs) refs->insert(refs->end(), {a, b, c});
  }
  return g;
}

// A binary min-heap of packed keys (the vertex in the low 32 bits, so keys are distinct)
// with at most one entry per vertex: Set inserts or moves a vertex's entry, Erase removes
// it. It holds only the current frontier, where lazy deletion held every stale key too.
class FrontierHeap {
 public:
  explicit FrontierHeap(uint32_t vertex_count) : pos_(vertex_count, kAbsent) {}
  bool empty() const { return heap_.empty(); }
  uint64_t top() const { return heap_[0]; }
  void Set(uint64_t key) {
    const uint32_t x = uint32_t(key);
    const uint32_t i = pos_[x];
    if (i == kAbsent) {
      heap_.push_back(key);
      Up(uint32_t(heap_.size() - 1));
      return;
    }
    const uint64_t old = heap_[i];
    heap_[i] = key;
    if (key < old) {
      Up(i);
    } else {
      Down(i);
    }
  }
  void Erase(uint32_t x) {
    const uint32_t i = pos_[x];
    if (i == kAbsent) return;
    pos_[x] = kAbsent;
    const uint64_t last = heap_.back();
    heap_.pop_back();
    if (i == heap_.size()) return;
    heap_[i] = last;
    Up(i);
    Down(pos_[uint32_t(last)]);
  }

 private:
  static constexpr uint32_t kAbsent = 0xFFFFFFFFu;
  void Place(uint32_t i, uint64_t key) {
    heap_[i] = key;
    pos_[uint32_t(key)] = i;
  }
  void Up(uint32_t i) {
    const uint64_t key = heap_[i];
    while (i > 0) {
      const uint32_t parent = (i - 1) / 2;
      if (heap_[parent] < key) break;
      Place(i, heap_[parent]);
      i = parent;
    }
    Place(i, key);
  }
  void Down(uint32_t i) {
    const uint64_t key = heap_[i];
    const size_t size = heap_.size();
    for (;;) {
      size_t child = 2 * size_t(i) + 1;
      if (child >= size) break;
      if (child + 1 < size && heap_[child + 1] < heap_[child]) ++child;
      if (key < heap_[child]) break;
      Place(i, heap_[child]);
      i = uint32_t(child);
    }
    Place(i, key);
  }
  std::vector<uint64_t> heap_;
  std::vector<uint32_t> pos_;  // per vertex: its index in heap_, or kAbsent
};

}  // namespace

CoarseOrder TraverseCoarse(const DecimationMesh& mesh) {
  const uint32_t n = mesh.vertex_count();
  std::vector<uint8_t> decoded(n, 0);
  std::vector<Gate> gates(n);
  const Fans fans(mesh);
  EdgeTable edges(mesh);
  CoarseOrder order;
  order.steps.reserve(n);
  order.refs.reserve(fans.tris.size() + size_t(2) * n);  // each triangle is one vertex's gate triangle once
  uint32_t previous_root = kNoVertex;
  // Candidates by (most parallelograms, most decoded triangles, lowest index): the smallest
  // key of a min-heap holding one entry per candidate, moved whenever its gate changes, so
  // the order is that of spec A.7.1 exactly. The key is packed in one integer, ordered as
  // the triple (-parallelograms, -triangles, index): both counts are at most a fan's size,
  // and fans above kMaxGateFan are never counted (hubs enter with 0, 0), so 16 bits each
  // hold them exactly.
  static_assert(kMaxGateFan < 0xFFFF, "gate counts must fit the packed key");
  using Key = uint64_t;
  FrontierHeap candidates(n);
  std::vector<uint8_t> in_set(n, 0);
  std::vector<uint32_t> touched, far;
  auto key_of = [&](uint32_t x) {
    return (Key(0xFFFFu - gates[x].parallelograms) << 48) | (Key(0xFFFFu - gates[x].triangles) << 32) | Key(x);
  };

  // Decoding u changes the gates of its neighbours (u as a or b: their gate triangles), and,
  // when an edge opposite u gets its first partner, of the vertices opposite that edge (u as
  // c). The counts are kept incrementally, each equal at every moment to what Evaluate would
  // count: a triangle (u, y, z) becomes a gate triangle of z when u and y are both decoded,
  // with a parallelogram when its edge (u, y) has a partner; an edge (y, z) getting its first
  // partner adds a parallelogram to every gate triangle on it. Each triangle and each edge is
  // visited a bounded number of times, so the whole traversal is O(T log V).
  std::vector<uint32_t> stamp(n, kNoVertex);
  uint32_t round = 0;
  auto changed = [&](uint32_t x) {
    if (stamp[x] != round) {
      stamp[x] = round;
      far.push_back(x);
    }
  };
  auto gate_formed = [&](uint32_t x, uint32_t t, int corner) {
    if (fans.size(x) > kMaxGateFan) return;  // a hub's gate is not counted (spec A.7.1)
    gates[x].triangles++;
    const uint32_t e = edges.Opposite(t, corner);
    if (e != kNoVertex && edges.partner[e] != kNoVertex) gates[x].parallelograms++;
    changed(x);
  };
  auto decode = [&](uint32_t u, CoarsePredictor p, std::initializer_list<uint32_t> refs) {
    CoarseStep s{u, p, uint32_t(order.refs.size()), 0};
    for (uint32_t r : refs) {
      if (r == kNoVertex) continue;
      order.refs.push_back(r);
      s.ref_count++;
    }
    order.steps.push_back(s);
    decoded[u] = 1;
    in_set[u] = 0;
    candidates.Erase(u);
    touched.clear();
    far.clear();
    ++round;
    for (const uint32_t* it = fans.begin(u); it != fans.end(u); ++it) {
      const uint32_t t = *it;
      const Triangle& tri = mesh.triangle(t);
      for (uint32_t v : tri) {
        if (fans.size(v) > kMaxGateFan) touched.push_back(v);  // only hubs need the visit below
      }
      if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2]) continue;
      const int at = tri[0] == u ? 0 : (tri[1] == u ? 1 : 2);
      const int cy = (at + 1) % 3, cz = (at + 2) % 3;
      const uint32_t y = tri[size_t(cy)], z = tri[size_t(cz)];
      if (decoded[y] && !decoded[z]) gate_formed(z, t, cz);
      if (decoded[z] && !decoded[y]) gate_formed(y, t, cy);
      const uint32_t e = edges.Opposite(t, at);
      if (e == kNoVertex) continue;
      if (edges.partner[e] == kNoVertex && decoded[y] && decoded[z]) {
        for (uint32_t i = edges.offsets[e]; i < edges.offsets[e + 1]; ++i) {
          const uint32_t w = edges.opposite[i];
          if (decoded[w] || fans.size(w) > kMaxGateFan) continue;
          gates[w].parallelograms++;
          changed(w);
        }
      }
      if (t < edges.partner[e]) edges.partner[e] = t;
    }
    for (uint32_t x : far) {
      if (decoded[x]) continue;
      in_set[x] = gates[x].triangles > 0;
      if (in_set[x]) {
        candidates.Set(key_of(x));
      } else {
        candidates.Erase(x);
      }
    }
    // Hubs enter, at the lowest priority, once a neighbour is decoded.
    for (uint32_t v : touched) {
      if (!decoded[v] && !in_set[v]) {
        gates[v] = Gate{0, 0};
        in_set[v] = 1;
        candidates.Set(key_of(v));
      }
    }
  };
  auto next_candidate = [&]() -> uint32_t { return candidates.empty() ? kNoVertex : uint32_t(candidates.top()); };

  std::vector<uint32_t> refs;
  for (uint32_t root = 0; root < n; ++root) {
    if (!mesh.VertexAlive(root) || decoded[root]) continue;
    if (fans.size(root) == 0) {
      decode(root, CoarsePredictor::kFirst, {previous_root});
      previous_root = root;
      continue;
    }
    uint32_t t0 = *fans.begin(root);  // the lowest alive triangle of the root
    Triangle tri = mesh.triangle(t0);
    while (tri[0] != root) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
    // The root triangle: its undecoded vertices in order, each from those before it.
    uint32_t known[3];
    int known_count = 0;
    for (uint32_t u : tri) {
      if (decoded[u]) {
        known[known_count++] = u;
        continue;
      }
      if (known_count == 0) {
        decode(u, CoarsePredictor::kFirst, {previous_root});
        previous_root = u;
      } else if (known_count == 1) {
        decode(u, CoarsePredictor::kDelta, {known[0]});
      } else {
        decode(u, CoarsePredictor::kAverage, {known[0], known[1]});
      }
      known[known_count++] = u;
    }
    for (uint32_t x = next_candidate(); x != kNoVertex; x = next_candidate()) {
      refs.clear();
      uint32_t fa = kNoVertex, fb = kNoVertex;
      Gate g = Evaluate(mesh, fans, edges, decoded, x, &refs, &fa, &fb);
      if (g.triangles == 0) {
        // Only a hub gets here: no triangle with two decoded corners. Its lowest decoded
        // neighbour predicts it, or, with none, the previous component's first vertex.
        uint32_t nearest = kNoVertex;
        for (const uint32_t* it = fans.begin(x); it != fans.end(x); ++it) {
          for (uint32_t u : mesh.triangle(*it)) {
            if (u != x && decoded[u] && u < nearest) nearest = u;
          }
        }
        if (nearest != kNoVertex) {
          decode(x, CoarsePredictor::kDelta, {nearest});
        } else {
          decode(x, CoarsePredictor::kFirst, {previous_root});  // no decoded neighbour at all
        }
      } else if (g.parallelograms > 0) {
        // The step is appended first (with no references), then given its triples.
        decode(x, CoarsePredictor::kParallelogram, {});
        order.steps.back().ref_begin = uint32_t(order.refs.size());
        order.refs.insert(order.refs.end(), refs.begin(), refs.end());
        order.steps.back().ref_count = uint32_t(refs.size());
      } else {
        decode(x, CoarsePredictor::kAverage, {fa, fb});
      }
    }
  }
  return order;
}

}  // namespace morphpack
