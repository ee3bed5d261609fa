#include "common/topology.h"

#include <algorithm>

#include "common/bitstream.h"

namespace morphpack {

DecimationMesh::DecimationMesh(uint32_t vertex_count, const uint32_t* indices, size_t triangle_count)
    : incident_(vertex_count), alive_vertex_(vertex_count, 1) {
  triangles_.resize(triangle_count);
  birth_.assign(triangle_count, 0);
  death_.assign(triangle_count, kAlive);
  for (size_t t = 0; t < triangle_count; ++t) {
    Triangle tri = {indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]};
    triangles_[t] = tri;
    // A degenerate triangle is listed once per distinct vertex so that vertex can never be
    // removed (its fan is not a simple fan), whatever its repetition.
    incident_[tri[0]].push_back(uint32_t(t));
    if (tri[1] != tri[0]) incident_[tri[1]].push_back(uint32_t(t));
    if (tri[2] != tri[0] && tri[2] != tri[1]) incident_[tri[2]].push_back(uint32_t(t));
  }
}

uint32_t DecimationMesh::Degree(uint32_t v) const {
  // Small fans: a linear scan beats any set.
  uint32_t buf[2 * kMaxRemovableDegree + 8];
  uint32_t count = 0;
  std::vector<uint32_t> big;
  for (uint32_t t : incident_[v]) {
    for (uint32_t u : triangles_[t]) {
      if (u == v) continue;
      bool seen = false;
      for (uint32_t i = 0; i < count && !seen; ++i) seen = buf[i] == u;
      for (size_t i = 0; i < big.size() && !seen; ++i) seen = big[i] == u;
      if (seen) continue;
      if (count < sizeof(buf) / sizeof(buf[0])) {
        buf[count++] = u;
      } else {
        big.push_back(u);
      }
    }
  }
  return count + uint32_t(big.size());
}

bool DecimationMesh::HasEdge(uint32_t a, uint32_t b) const {
  const auto& ia = incident_[a];
  const auto& ib = incident_[b];
  const auto& shorter = ia.size() <= ib.size() ? ia : ib;
  uint32_t other = ia.size() <= ib.size() ? b : a;
  for (uint32_t t : shorter) {
    const Triangle& tri = triangles_[t];
    if (tri[0] == other || tri[1] == other || tri[2] == other) return true;
  }
  return false;
}

bool DecimationMesh::PlanRemoval(uint32_t v, RemovalPlan* plan) const {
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
  size_t cur = start;
  for (size_t step = 0; step < n; ++step) {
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
  if (cur != start) return false;  // the walk closed early: several cycles
  // The walk must close exactly after n steps (checked above) with all vertices distinct.
  {
    std::vector<uint32_t> sorted = plan->cycle;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;
  }

  // Ear cutting by the degree rule, paper equation (2): the tip maximising
  // deg(tip) - deg(left) - deg(right), ties to the lowest vertex index. A tip whose
  // diagonal left-right is already an edge of the mesh is not a candidate (spec A.6.2).
  std::vector<uint32_t> poly = plan->cycle;
  std::vector<int32_t> deg(poly.size());
  for (size_t i = 0; i < poly.size(); ++i) deg[i] = int32_t(Degree(poly[i])) - 1;
  while (poly.size() > 3) {
    const size_t m = poly.size();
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
    poly.erase(poly.begin() + std::ptrdiff_t(best));
    deg.erase(deg.begin() + std::ptrdiff_t(best));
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
  for (uint32_t t : incident_[v]) {
    death_[t] = step;
    for (uint32_t u : triangles_[t]) {
      if (u == v) continue;
      auto& list = incident_[u];
      list.erase(std::remove(list.begin(), list.end(), t), list.end());
    }
  }
  incident_[v].clear();
  alive_vertex_[v] = 0;
  for (const Triangle& tri : plan.fill) {
    uint32_t id = uint32_t(triangles_.size());
    triangles_.push_back(tri);
    birth_.push_back(step);
    death_.push_back(kAlive);
    for (uint32_t u : tri) incident_[u].push_back(id);
  }
}

std::vector<Triangle> DecimationMesh::TrianglesAtStep(uint32_t step) const {
  std::vector<Triangle> out;
  for (size_t t = 0; t < triangles_.size(); ++t) {
    if (birth_[t] <= step && death_[t] > step) out.push_back(triangles_[t]);
  }
  return out;
}

std::vector<CoarseStep> TraverseCoarse(const DecimationMesh& mesh) {
  const uint32_t n = mesh.vertex_count();
  std::vector<uint8_t> seen_vertex(n, 0);
  std::vector<uint8_t> seen_triangle(mesh.triangle_slots(), 0);
  std::vector<CoarseStep> order;
  std::vector<uint32_t> queue;
  uint32_t previous_root = kNoVertex;

  auto visit_root_triangle = [&](const Triangle& tri) {
    uint32_t known[3];
    int known_count = 0;
    for (uint32_t u : tri) {
      if (seen_vertex[u]) {
        known[known_count++] = u;
        continue;
      }
      CoarseStep s{u, CoarsePredictor::kFirst, {kNoVertex, kNoVertex, kNoVertex}};
      if (known_count == 0) {
        s.ref[0] = previous_root;
        previous_root = u;
      } else if (known_count == 1) {
        s.predictor = CoarsePredictor::kDelta;
        s.ref[0] = known[0];
      } else {
        s.predictor = CoarsePredictor::kAverage;
        s.ref[0] = known[0];
        s.ref[1] = known[1];
      }
      seen_vertex[u] = 1;
      order.push_back(s);
      known[known_count++] = u;
    }
  };

  for (uint32_t root = 0; root < n; ++root) {
    if (!mesh.VertexAlive(root) || seen_vertex[root]) continue;
    const auto& fan = mesh.Incident(root);
    if (fan.empty()) {
      order.push_back({root, CoarsePredictor::kFirst, {previous_root, kNoVertex, kNoVertex}});
      previous_root = root;
      seen_vertex[root] = 1;
      continue;
    }
    uint32_t t0 = *std::min_element(fan.begin(), fan.end());
    Triangle tri = mesh.triangle(t0);
    while (tri[0] != root) std::rotate(tri.begin(), tri.begin() + 1, tri.end());
    visit_root_triangle(tri);
    seen_triangle[t0] = 1;
    queue.clear();
    queue.push_back(t0);
    // Breadth-first over triangles sharing an edge; each edge's neighbours in ascending
    // triangle index. A newly reached vertex is predicted across the edge it was reached by.
    for (size_t head = 0; head < queue.size(); ++head) {
      const Triangle cur = mesh.triangle(queue[head]);
      for (int e = 0; e < 3; ++e) {
        uint32_t a = cur[e], b = cur[(e + 1) % 3], opposite = cur[(e + 2) % 3];
        std::vector<uint32_t> across;
        for (uint32_t t : mesh.Incident(a)) {
          if (seen_triangle[t]) continue;
          const Triangle& o = mesh.triangle(t);
          if (o[0] == b || o[1] == b || o[2] == b) across.push_back(t);
        }
        std::sort(across.begin(), across.end());
        for (uint32_t t : across) {
          seen_triangle[t] = 1;
          const Triangle& o = mesh.triangle(t);
          for (uint32_t d : o) {
            if (d == a || d == b || seen_vertex[d]) continue;
            order.push_back({d, CoarsePredictor::kParallelogram, {a, b, opposite}});
            seen_vertex[d] = 1;
          }
          queue.push_back(t);
        }
      }
    }
    // Triangles of this component reached only through a vertex (non-manifold spots) start
    // their own traversal from a later root; nothing else to do here.
  }
  return order;
}

}  // namespace morphpack
