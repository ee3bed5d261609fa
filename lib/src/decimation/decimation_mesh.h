// The decimation replay shared by encoder and decoder: vertex removal with connectivity-only
// hole retriangulation (paper section 4, equation 2; spec A.6). Both sides run this very code,
// so the decoder rebuilds every level from the full triangle list and the level grouping
// alone. The encoder's choice of what to remove is decimation_encoder.h.
#pragma once

#include <array>
#include <cstddef>
#include <unordered_map>
#include <cstdint>
#include <vector>

namespace morphpack {

using Triangle = std::array<uint32_t, 3>;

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

// A removal as the decoder would perform it: the vertex's link cycle (in the orientation of
// its triangles) and the triangles that fill the hole.
struct RemovalPlan {
  std::vector<uint32_t> cycle;
  std::vector<Triangle> fill;
};

class DecimationMesh {
 public:
  // Triangles with an index >= vertex_count must be rejected by the caller.
  DecimationMesh(uint32_t vertex_count, const uint32_t* indices, size_t triangle_count);

  uint32_t vertex_count() const { return vertex_count_; }
  bool VertexAlive(uint32_t v) const { return alive_vertex_[v] != 0; }

  // Spec A.6.1-A.6.2: v is removable when its alive triangles form one closed, consistently
  // oriented fan of 3..kMaxRemovableDegree triangles, and ear cutting by the degree rule
  // finds a fill that creates no edge or face already in the mesh. Fills *plan.
  bool PlanRemoval(uint32_t v, RemovalPlan* plan) const;
  // Removes v and adds plan.fill; triangles record the step that created / removed them.
  void ApplyRemoval(uint32_t v, const RemovalPlan& plan, uint32_t step);

  // Number of distinct neighbours through alive triangles.
  uint32_t Degree(uint32_t v) const;
  bool HasEdge(uint32_t a, uint32_t b) const;

  size_t triangle_slots() const { return triangles_.size(); }
  const Triangle& triangle(size_t t) const { return triangles_[t]; }
  bool TriangleAlive(size_t t) const { return death_[t] == kAlive; }
  const std::vector<uint32_t>& Incident(uint32_t v) const {
    EnsureIncident();
    return incident_[v];
  }
  // Triangles of the mesh after `step` decimation steps (0 = the full mesh).
  std::vector<Triangle> TrianglesAtStep(uint32_t step) const;

  static constexpr uint32_t kAlive = 0xFFFFFFFFu;

 private:
  void AddTriangle(const Triangle& tri, uint32_t step);
  void Unlink(uint32_t u, uint32_t t);
  std::vector<Triangle> triangles_;
  std::vector<uint32_t> birth_, death_;
  uint32_t vertex_count_;
  // Built by EnsureIncident on first use (a traversal alone never needs them).
  void EnsureIncident() const;
  mutable bool incident_ready_ = false;
  mutable std::vector<std::vector<uint32_t>> incident_;  // alive triangles per vertex, any order
  mutable std::vector<std::array<uint32_t, 3>> slot_;     // per triangle corner: its index in incident_
  std::vector<uint8_t> alive_vertex_;
  // Decimation state, built by EnsureDecimationState on the first decimation query.
  void EnsureDecimationState() const;
  mutable bool decimation_ready_ = false;
  mutable std::vector<uint32_t> degree_;
  // Triangles per undirected edge: HasEdge between two hubs in O(1).
  mutable std::unordered_map<uint64_t, uint32_t> edges_;
  static uint64_t EdgeKey(uint32_t a, uint32_t b) {
    return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
  }
};

// The removed vertices of one decimation step in canonical (ascending index) order, with
// the link of each at its removal: the neighbours whose average predicts it (spec A.8.3).
struct LevelRecord {
  std::vector<uint32_t> vertices;
  std::vector<uint32_t> link_offsets;  // size vertices.size() + 1
  std::vector<uint32_t> links;
};

// One decimation step in canonical order (spec A.6.3). For every alive, unlocked vertex in
// ascending index whose removal is possible, decide(v, plan) says whether it is removed
// (the encoder: its selection plus geometric checks; the decoder: one coded bit). A removed
// vertex locks its link. Returns false if decide reports failure (decoder: corrupt data).
template <class Decide>
bool RunDecimationStep(DecimationMesh* mesh, uint32_t step, Decide&& decide, LevelRecord* record) {
  const uint32_t n = mesh->vertex_count();
  std::vector<uint8_t> locked(n, 0);
  RemovalPlan plan;
  for (uint32_t v = 0; v < n; ++v) {
    if (!mesh->VertexAlive(v) || locked[v]) continue;
    if (!mesh->PlanRemoval(v, &plan)) continue;
    int d = decide(v, plan);
    if (d < 0) return false;
    if (d == 0) continue;
    for (uint32_t u : plan.cycle) locked[u] = 1;
    record->vertices.push_back(v);
    record->links.insert(record->links.end(), plan.cycle.begin(), plan.cycle.end());
    record->link_offsets.push_back(uint32_t(record->links.size()));
    mesh->ApplyRemoval(v, plan, step);
  }
  return true;
}

}  // namespace morphpack
