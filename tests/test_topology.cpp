// Decimation replay and coarse traversal (lib/src/decimation).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "decimation/coarse_traversal.h"
#include "mesh_fixtures.h"

using namespace morphpack;

namespace {

// An octahedron: vertices 0 (top), 5 (bottom), 1..4 around; outward CCW faces.
std::vector<uint32_t> Octahedron() {
  return {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 5, 2, 1, 5, 3, 2, 5, 4, 3, 5, 1, 4};
}

using morphpack_test::Grid;

}  // namespace

TEST(Topology, RemovingAnOctahedronApexFillsItsSquareWithTwoTrianglesOfTheSameOrientation) {
  auto tris = Octahedron();
  DecimationMesh mesh(6, tris.data(), tris.size() / 3);
  RemovalPlan plan;
  ASSERT_TRUE(mesh.PlanRemoval(0, &plan));
  EXPECT_EQ(plan.cycle, (std::vector<uint32_t>{1, 2, 3, 4}));
  ASSERT_EQ(plan.fill.size(), 2u);
  // All link vertices have degree 3 after removal: every score ties, lowest tip (1) wins.
  EXPECT_EQ(plan.fill[0], (Triangle{4, 1, 2}));
  EXPECT_EQ(plan.fill[1], (Triangle{2, 3, 4}));
  mesh.ApplyRemoval(0, plan, 1);
  EXPECT_FALSE(mesh.VertexAlive(0));
  EXPECT_TRUE(mesh.HasEdge(2, 4));
  EXPECT_EQ(mesh.TrianglesAtStep(0).size(), 8u);
  EXPECT_EQ(mesh.TrianglesAtStep(1).size(), 6u);
}

TEST(Topology, BoundaryVerticesAreNotRemovableInteriorOnesAre) {
  auto tris = Grid(3);
  DecimationMesh mesh(16, tris.data(), tris.size() / 3);
  RemovalPlan plan;
  EXPECT_FALSE(mesh.PlanRemoval(0, &plan));
  EXPECT_FALSE(mesh.PlanRemoval(1, &plan));
  EXPECT_TRUE(mesh.PlanRemoval(5, &plan));
  EXPECT_EQ(plan.cycle.size(), 6u);
  EXPECT_EQ(plan.fill.size(), 4u);
}

TEST(Topology, ATetrahedronVertexIsNotRemovableItsLinkFaceExists) {
  std::vector<uint32_t> tet = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  DecimationMesh mesh(4, tet.data(), 4);
  RemovalPlan plan;
  for (uint32_t v = 0; v < 4; ++v) EXPECT_FALSE(mesh.PlanRemoval(v, &plan)) << v;
}

TEST(Topology, NonManifoldAndInconsistentFansAreNotRemovable) {
  // Two octahedra sharing vertex 0: its triangles form two cycles.
  auto a = Octahedron();
  std::vector<uint32_t> tris = a;
  for (uint32_t i : a) tris.push_back(i == 0 ? 0 : i + 5);
  DecimationMesh mesh(11, tris.data(), tris.size() / 3);
  RemovalPlan plan;
  EXPECT_FALSE(mesh.PlanRemoval(0, &plan));
  // A flipped triangle makes the fan inconsistent.
  auto flipped = Octahedron();
  std::swap(flipped[1], flipped[2]);
  DecimationMesh m2(6, flipped.data(), flipped.size() / 3);
  EXPECT_FALSE(m2.PlanRemoval(0, &plan));
  // A duplicated triangle.
  auto dup = Octahedron();
  dup.insert(dup.end(), {0, 1, 2});
  DecimationMesh m3(6, dup.data(), dup.size() / 3);
  EXPECT_FALSE(m3.PlanRemoval(0, &plan));
  EXPECT_FALSE(m3.PlanRemoval(1, &plan));
}

TEST(Topology, ADecimationStepRemovesAnIndependentSetInAscendingOrder) {
  auto tris = Grid(8);
  DecimationMesh mesh(81, tris.data(), tris.size() / 3);
  DecimationMesh before(81, tris.data(), tris.size() / 3);
  LevelRecord rec;
  rec.link_offsets.push_back(0);
  RunDecimationStep(&mesh, 1, [](uint32_t, const RemovalPlan&) { return 1; }, &rec);
  ASSERT_GT(rec.vertices.size(), 10u);
  EXPECT_TRUE(std::is_sorted(rec.vertices.begin(), rec.vertices.end()));
  for (size_t i = 0; i < rec.vertices.size(); ++i) {
    for (size_t j = i + 1; j < rec.vertices.size(); ++j) {
      EXPECT_FALSE(before.HasEdge(rec.vertices[i], rec.vertices[j]));
    }
    // The recorded link is the vertex's neighbourhood in the mesh before the step.
    for (uint32_t k = rec.link_offsets[i]; k < rec.link_offsets[i + 1]; ++k) {
      EXPECT_TRUE(before.HasEdge(rec.vertices[i], rec.links[k]));
    }
  }
  // Euler characteristic of a disc is kept: V - E + F = 1.
  auto after = mesh.TrianglesAtStep(1);
  std::set<std::pair<uint32_t, uint32_t>> edges;
  std::set<uint32_t> verts;
  for (const auto& t : after) {
    for (int e = 0; e < 3; ++e) {
      uint32_t a = t[e], b = t[(e + 1) % 3];
      edges.insert({std::min(a, b), std::max(a, b)});
      verts.insert(a);
    }
  }
  EXPECT_EQ(int(verts.size()) - int(edges.size()) + int(after.size()), 1);
  EXPECT_EQ(verts.size(), 81u - rec.vertices.size());
}

TEST(Topology, CoarseTraversalVisitsEveryVertexOnceAfterItsReferences) {
  auto tris = Grid(6);
  // A second component and an isolated-by-triangles far vertex.
  std::vector<uint32_t> all = tris;
  auto oct = Octahedron();
  for (uint32_t i : oct) all.push_back(i + 49);
  DecimationMesh mesh(55, all.data(), all.size() / 3);
  auto order = TraverseCoarse(mesh);
  ASSERT_EQ(order.size(), 55u);
  std::vector<int> seen(55, 0);
  int firsts = 0;
  for (const auto& s : order.steps) {
    EXPECT_EQ(seen[s.vertex], 0);
    for (uint32_t i = 0; i < s.ref_count; ++i) {
      uint32_t r = order.Refs(s)[i];
      EXPECT_EQ(seen[r], 1) << "vertex " << s.vertex << " predicted from unseen " << r;
    }
    if (s.predictor == CoarsePredictor::kParallelogram) {
      EXPECT_EQ(s.ref_count % 3, 0u);
      EXPECT_GE(s.ref_count, 3u);
    }
    seen[s.vertex] = 1;
    firsts += s.predictor == CoarsePredictor::kFirst ? 1 : 0;
  }
  EXPECT_EQ(firsts, 2);  // one per component
  int parallelograms = 0;
  int multi = 0;
  for (const auto& s : order.steps) {
    parallelograms += s.predictor == CoarsePredictor::kParallelogram ? 1 : 0;
    multi += s.ref_count >= 6 ? 1 : 0;
  }
  EXPECT_EQ(parallelograms, 55 - 6);  // all but the three of each root triangle
  // Vertices wait until several parallelograms can predict them: most of a grid's do.
  EXPECT_GT(multi, 25);
}
