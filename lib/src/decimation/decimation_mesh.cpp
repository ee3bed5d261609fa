#include "decimation/decimation_mesh.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <tuple>

#include "bitstream/format.h"

namespace morphpack {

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

}  // namespace morphpack
