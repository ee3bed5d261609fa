// Connectivity shared by encoder and decoder: the decimation replay with connectivity-only
// hole retriangulation (paper section 4, equation 2; spec A.6) and the coarse-mesh traversal
// that orders parallelogram prediction (paper equation 1; spec A.7).
//
// Both sides run this very code, so the decoder rebuilds every level from the full triangle
// list and the level grouping alone.
#pragma once

#include <array>
#include <cstddef>
#include <unordered_map>
#include <cstdint>
#include <vector>

namespace morphpack {

using Triangle = std::array<uint32_t, 3>;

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

// How a coarse vertex is predicted (spec A.7.2).
enum class CoarsePredictor : uint8_t {
  kFirst = 0,         // first vertex of a component: from the previous component's first
  kDelta = 1,         // from one vertex
  kAverage = 2,       // rounded average of two vertices
  kParallelogram = 3  // rounded average of m parallelograms b + c - a, paper equation (1)
};

// Vertices with more incident triangles wait until last in their component (spec A.7.1).
constexpr size_t kMaxGateFan = 64;

struct CoarseStep {
  uint32_t vertex;
  CoarsePredictor predictor;
  uint32_t ref_begin;  // into CoarseOrder::refs
  uint32_t ref_count;  // kFirst: 0 or 1 (previous root); kDelta: 1; kAverage: 2;
                       // kParallelogram: 3m, triples (a, b, c) predicting a + b - c
};
constexpr uint32_t kNoVertex = 0xFFFFFFFFu;

struct CoarseOrder {
  std::vector<CoarseStep> steps;
  std::vector<uint32_t> refs;
  size_t size() const { return steps.size(); }
  const uint32_t* Refs(const CoarseStep& s) const { return refs.data() + s.ref_begin; }
};

// Order and predictors of every alive vertex of the (coarse) mesh, spec A.7.1: component by
// component, each vertex chosen when the most parallelograms can predict it.
CoarseOrder TraverseCoarse(const DecimationMesh& mesh);

}  // namespace morphpack
