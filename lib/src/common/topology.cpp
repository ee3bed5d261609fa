#include "common/topology.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

#include "common/bitstream.h"

namespace morphpack {

namespace {

// Calls f(c, vertex) for each corner c of tri whose vertex no earlier corner repeats: a
// degenerate triangle is listed once per distinct vertex, so that vertex can never be removed
// (its fan is not a simple fan), whatever its repetition.
template <class F>
void ForEachDistinctCorner(const Triangle& tri, F&& f) {
  for (int c = 0; c < 3; ++c) {
    bool repeated = false;
    for (int p = 0; p < c; ++p) repeated = repeated || tri[size_t(p)] == tri[size_t(c)];
    if (!repeated) f(c, tri[size_t(c)]);
  }
}

}  // namespace

DecimationMesh::DecimationMesh(uint32_t vertex_count, const uint32_t* indices, size_t triangle_count)
    : vertex_count_(vertex_count), alive_vertex_(vertex_count, 1) {
  triangles_.reserve(triangle_count);
  birth_.reserve(triangle_count);
  death_.reserve(triangle_count);
  for (size_t t = 0; t < triangle_count; ++t) {
    AddTriangle({indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]}, 0);
  }
}

void DecimationMesh::EnsureIncident() const {
  if (incident_ready_) return;
  // Built on first use: a stream without levels only traverses the mesh (TraverseCoarse
  // reads the triangles alone), and a list per vertex is most of this constructor's cost.
  // Until now no triangle has died (only ApplyRemoval kills, and it asks for the lists), so
  // every slot is listed, in ascending order as AddTriangle would have listed it.
  const uint32_t n = vertex_count_;
  incident_.assign(n, {});
  slot_.assign(triangles_.size(), {kAlive, kAlive, kAlive});
  // Exact list sizes first: one allocation per vertex instead of a growth sequence.
  std::vector<uint32_t> count(n, 0);
  for (const Triangle& tri : triangles_) {
    ForEachDistinctCorner(tri, [&](int, uint32_t u) {
      if (u < n) count[u]++;
    });
  }
  for (uint32_t v = 0; v < n; ++v) incident_[v].reserve(count[v]);
  for (size_t t = 0; t < triangles_.size(); ++t) {
    ForEachDistinctCorner(triangles_[t], [&](int c, uint32_t u) {
      slot_[t][size_t(c)] = uint32_t(incident_[u].size());
      incident_[u].push_back(uint32_t(t));
    });
  }
  incident_ready_ = true;
}

void DecimationMesh::EnsureDecimationState() const {
  if (decimation_ready_) return;
  EnsureIncident();
  // Built on first use: a stream without levels (the common case) never needs degrees or
  // the edge counts, and building them is a large part of a decoder's setup time.
  const uint32_t n = vertex_count();
  degree_.assign(n, 0);
  std::vector<uint32_t> all;
  for (uint32_t v = 0; v < n; ++v) {
    all.clear();
    for (uint32_t t : incident_[v]) {
      for (uint32_t u : triangles_[t]) {
        if (u != v) all.push_back(u);
      }
    }
    std::sort(all.begin(), all.end());
    degree_[v] = uint32_t(std::unique(all.begin(), all.end()) - all.begin());
  }
  // Degrees (distinct neighbours) are kept up to date by ApplyRemoval: O(1) queries even at
  // hubs, where recounting would make one step quadratic.
  edges_.clear();
  for (size_t t = 0; t < triangles_.size(); ++t) {
    if (death_[t] != kAlive) continue;
    const Triangle& tri = triangles_[t];
    for (int e = 0; e < 3; ++e) {
      uint32_t a = tri[size_t(e)], b = tri[size_t((e + 1) % 3)];
      if (a != b) edges_[EdgeKey(a, b)]++;
    }
  }
  decimation_ready_ = true;
}

void DecimationMesh::AddTriangle(const Triangle& tri, uint32_t step) {
  const uint32_t id = uint32_t(triangles_.size());
  triangles_.push_back(tri);
  birth_.push_back(step);
  death_.push_back(kAlive);
  if (!incident_ready_) return;  // EnsureIncident lists it when the lists are first needed
  std::array<uint32_t, 3> slot = {kAlive, kAlive, kAlive};
  ForEachDistinctCorner(tri, [&](int c, uint32_t u) {
    slot[size_t(c)] = uint32_t(incident_[u].size());
    incident_[u].push_back(id);
  });
  slot_.push_back(slot);
  if (!decimation_ready_) return;  // EnsureDecimationState counts it when first needed
  for (int e = 0; e < 3; ++e) {
    uint32_t a = tri[size_t(e)], b = tri[size_t((e + 1) % 3)];
    if (a != b) edges_[EdgeKey(a, b)]++;
  }
}

// O(1) removal from a vertex's list: the last entry takes the freed slot. List order carries
// no meaning (every order-dependent use sorts or takes a minimum).
void DecimationMesh::Unlink(uint32_t u, uint32_t t) {
  auto& list = incident_[u];
  const Triangle& tri = triangles_[t];
  int c = tri[0] == u ? 0 : (tri[1] == u ? 1 : 2);
  const uint32_t pos = slot_[t][size_t(c)];
  const uint32_t last = list.back();
  list[pos] = last;
  const Triangle& lt = triangles_[last];
  int lc = lt[0] == u ? 0 : (lt[1] == u ? 1 : 2);
  slot_[last][size_t(lc)] = pos;
  list.pop_back();
}

uint32_t DecimationMesh::Degree(uint32_t v) const {
  EnsureDecimationState();
  return degree_[v];
}

bool DecimationMesh::HasEdge(uint32_t a, uint32_t b) const {
  EnsureDecimationState();
  const auto& ia = incident_[a];
  const auto& ib = incident_[b];
  const auto& shorter = ia.size() <= ib.size() ? ia : ib;
  if (shorter.size() > 2 * kMaxRemovableDegree) return edges_.count(EdgeKey(a, b)) != 0;  // two hubs
  uint32_t other = ia.size() <= ib.size() ? b : a;
  for (uint32_t t : shorter) {
    const Triangle& tri = triangles_[t];
    if (tri[0] == other || tri[1] == other || tri[2] == other) return true;
  }
  return false;
}

bool DecimationMesh::PlanRemoval(uint32_t v, RemovalPlan* plan) const {
  EnsureDecimationState();
  const auto& fan = incident_[v];
  const size_t n = fan.size();
  if (n < 3 || n > kMaxRemovableDegree) return false;
  // Each triangle (v, a, b) in its own rotation gives the directed link edge a -> b.
  uint32_t from[kMaxRemovableDegree], to[kMaxRemovableDegree];
  for (size_t i = 0; i < n; ++i) {
    const Triangle& t = triangles_[fan[i]];
    int at = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
    uint32_t a = t[(at + 1) % 3], b = t[(at + 2) % 3];
    if (a == v || b == v || a == b) return false;
    from[i] = a;
    to[i] = b;
  }
  // The link must be one simple cycle through n distinct vertices: every vertex once as a
  // start and once as an end, and following starts from the smallest visits all n.
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (from[i] == from[j] || to[i] == to[j]) return false;
    }
  }
  size_t start = 0;
  for (size_t i = 1; i < n; ++i) {
    if (from[i] < from[start]) start = i;
  }
  plan->cycle.clear();
  plan->fill.clear();
  // Following the edges from the smallest start must visit every index once and close:
  // a revisit before n steps means several cycles (or a walk into one), an end that starts
  // nothing means an open link. From-values are distinct (checked above), so a visit of
  // all n indices is a cycle through n distinct vertices.
  bool seen[kMaxRemovableDegree] = {};
  size_t cur = start;
  for (size_t step = 0; step < n; ++step) {
    if (seen[cur]) return false;
    seen[cur] = true;
    plan->cycle.push_back(from[cur]);
    uint32_t next = to[cur];
    size_t found = n;
    for (size_t j = 0; j < n; ++j) {
      if (from[j] == next) {
        found = j;
        break;
      }
    }
    if (found == n) return false;  // an end that starts nothing: not closed
    cur = found;
  }
  if (cur != start) return false;  // the walk did not close where it started

  // Ear cutting by the degree rule, paper equation (2): the tip maximising
  // deg(tip) - deg(left) - deg(right), ties to the lowest vertex index. A tip whose
  // diagonal left-right is already an edge of the mesh is not a candidate (spec A.6.2).
  // Fixed arrays: this runs for every candidate vertex of every step.
  uint32_t poly[kMaxRemovableDegree];
  int32_t deg[kMaxRemovableDegree];
  size_t m = plan->cycle.size();
  for (size_t i = 0; i < m; ++i) {
    poly[i] = plan->cycle[i];
    deg[i] = int32_t(Degree(poly[i])) - 1;
  }
  while (m > 3) {
    size_t best = m;
    int32_t best_score = 0;
    for (size_t i = 0; i < m; ++i) {
      size_t l = (i + m - 1) % m, r = (i + 1) % m;
      if (HasEdge(poly[l], poly[r])) continue;
      int32_t score = deg[i] - deg[l] - deg[r];
      if (best == m || score > best_score || (score == best_score && poly[i] < poly[best])) {
        best = i;
        best_score = score;
      }
    }
    if (best == m) return false;
    size_t l = (best + m - 1) % m, r = (best + 1) % m;
    plan->fill.push_back({poly[l], poly[best], poly[r]});
    deg[l]++;
    deg[r]++;
    for (size_t i = best; i + 1 < m; ++i) {
      poly[i] = poly[i + 1];
      deg[i] = deg[i + 1];
    }
    --m;
  }
  if (plan->cycle.size() == 3) {
    // A fan of three closes with the face of its link; that face must not exist already
    // (a tetrahedron's vertex, a duplicated face).
    for (uint32_t t : incident_[poly[0]]) {
      const Triangle& tri = triangles_[t];
      bool has_v = tri[0] == v || tri[1] == v || tri[2] == v;
      if (has_v) continue;
      int hits = 0;
      for (uint32_t u : tri) hits += (u == poly[1] || u == poly[2]) ? 1 : 0;
      if (hits == 2) return false;
    }
  }
  plan->fill.push_back({poly[0], poly[1], poly[2]});
  return true;
}

void DecimationMesh::ApplyRemoval(uint32_t v, const RemovalPlan& plan, uint32_t step) {
  EnsureDecimationState();
  // Copy: Unlink reorders the lists being walked.
  const std::vector<uint32_t> fan = incident_[v];
  for (uint32_t t : fan) {
    death_[t] = step;
    const Triangle& tri = triangles_[t];
    for (uint32_t u : tri) {
      if (u != v) Unlink(u, t);
    }
    for (int e = 0; e < 3; ++e) {
      uint32_t a = tri[size_t(e)], b = tri[size_t((e + 1) % 3)];
      if (a == b) continue;
      auto it = edges_.find(EdgeKey(a, b));
      if (--it->second == 0) edges_.erase(it);
    }
  }
  incident_[v].clear();
  alive_vertex_[v] = 0;
  degree_[v] = 0;
  // Every link vertex loses v; every ear but the last adds the diagonal left-right (A.6.2).
  for (uint32_t u : plan.cycle) degree_[u]--;
  for (size_t i = 0; i + 1 < plan.fill.size(); ++i) {
    degree_[plan.fill[i][0]]++;
    degree_[plan.fill[i][2]]++;
  }
  for (const Triangle& tri : plan.fill) AddTriangle(tri, step);
}

std::vector<Triangle> DecimationMesh::TrianglesAtStep(uint32_t step) const {
  std::vector<Triangle> out;
  for (size_t t = 0; t < triangles_.size(); ++t) {
    if (birth_[t] <= step && death_[t] > step) out.push_back(triangles_[t]);
  }
  return out;
}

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
