// Tests of the error measures (lib/src/metrics): KG error, maximum error, bounding box, RMS
// surface distance (CGAL), Draco connectivity bytes.
//
// MORPHPACK_HAVE_CGAL / MORPHPACK_HAVE_DRACO are passed to this test when the metrics library
// was built with them (tests/CMakeLists.txt); without them the tests that need them skip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"

using namespace morphpack;

namespace {

DynamicMesh FromFrames(uint32_t nv, const std::vector<std::vector<float>>& frames,
                       std::vector<uint32_t> tris = {}) {
  DynamicMesh m;
  m.vertex_count = nv;
  m.frame_count = static_cast<uint32_t>(frames.size());
  for (const auto& f : frames) m.positions.insert(m.positions.end(), f.begin(), f.end());
  m.triangles = std::move(tris);
  return m;
}

// The hand-computed example: 3 vertices, 2 frames.
//   frame 0: (0,0,0) (2,0,0) (1,3,0); centroid (1,1,0); sum of squared deviations 8
//   frame 1: (0,0,1) (0,2,1) (0,0,-2); centroid (0,2/3,0); y: 24/9, z: 6 -> 26/3
//   ||A - E(A)||^2 = 8 + 26/3 = 50/3
// The decoded copy moves vertex 1 of frame 0 by +0.5 in x and vertex 2 of frame 1 by -0.25 in
// z: ||A - A'||^2 = 0.25 + 0.0625 = 0.3125, KG = 100 sqrt(0.3125 / (50/3)) = 100 sqrt(0.01875).
// Bounding box over both frames: x [0,2], y [0,3], z [-2,1]: diagonal sqrt(22).
DynamicMesh HandOriginal() {
  return FromFrames(3, {{0, 0, 0, 2, 0, 0, 1, 3, 0}, {0, 0, 1, 0, 2, 1, 0, 0, -2}}, {0, 1, 2});
}
DynamicMesh HandDecoded() {
  return FromFrames(3, {{0, 0, 0, 2.5f, 0, 0, 1, 3, 0}, {0, 0, 1, 0, 2, 1, 0, 0, -2.25f}},
                    {0, 1, 2});
}

// A flat n x n grid over [0,1]^2 in the xz plane at height y.
DynamicMesh FlatSheet(uint32_t n, float y) {
  DynamicMesh m;
  m.vertex_count = (n + 1) * (n + 1);
  m.frame_count = 1;
  for (uint32_t i = 0; i <= n; ++i) {
    for (uint32_t j = 0; j <= n; ++j) {
      m.positions.insert(m.positions.end(), {float(i) / n, y, float(j) / n});
    }
  }
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < n; ++j) {
      const uint32_t a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
      m.triangles.insert(m.triangles.end(), {a, b, c, c, b, d});
    }
  }
  return m;
}

// The same surface with its triangle list in another order (so no shared connectivity).
DynamicMesh ReorderTriangles(DynamicMesh m) {
  std::vector<uint32_t> t = m.triangles;
  const size_t nt = t.size() / 3;
  for (size_t i = 0; i < nt; ++i) {
    const size_t j = (i * 7 + 3) % nt;  // a permutation when gcd(7, nt) == 1
    for (int k = 0; k < 3; ++k) m.triangles[3 * i + k] = t[3 * j + (k + 1) % 3];
  }
  return m;
}

}  // namespace

// --- KG error ------------------------------------------------------------------------------

TEST(KGError, IdenticalSequencesGiveZero) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 12, 10);
  EXPECT_EQ(KGError(m, m), 0.0);
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(m, m, &r).ok());
  EXPECT_EQ(r.kg_error, 0.0);
  EXPECT_EQ(r.max_error, 0.0);
  EXPECT_EQ(r.max_error_abs, 0.0);
  EXPECT_EQ(r.rms_surface, -1.0);  // not requested
}

TEST(KGError, MatchesHandComputedValue) {
  const double expected = 100.0 * std::sqrt(0.01875);  // 13.693063937629...
  EXPECT_NEAR(KGError(HandOriginal(), HandDecoded()), expected, 1e-9);
  EXPECT_NEAR(expected, 13.693063937629153, 1e-12);
}

TEST(KGError, IsInvariantToTranslatingBothSequencesPerFrame) {
  // E(A) is the per-frame centroid: moving a whole frame (of both meshes) changes nothing.
  DynamicMesh a = HandOriginal(), b = HandDecoded();
  for (uint32_t v = 0; v < 3; ++v) {
    a.frame(1)[3 * v + 0] += 10.0f;
    b.frame(1)[3 * v + 0] += 10.0f;
  }
  EXPECT_NEAR(KGError(a, b), 100.0 * std::sqrt(0.01875), 1e-6);
}

TEST(KGError, MismatchedCountsGiveNaN) {
  const DynamicMesh a = MakeSampleSequence(SampleShape::kSheet, 8, 4);
  EXPECT_TRUE(std::isnan(KGError(a, MakeSampleSequence(SampleShape::kSheet, 9, 4))));
  EXPECT_TRUE(std::isnan(KGError(a, MakeSampleSequence(SampleShape::kSheet, 8, 5))));
}

// --- Maximum error, bounding box, argument checks ------------------------------------------

TEST(CompareSequences, MaxErrorIsLargestVertexDistanceOverDiagonal) {
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(HandOriginal(), HandDecoded(), &r).ok());
  EXPECT_NEAR(r.bbox_diagonal, std::sqrt(22.0), 1e-12);
  EXPECT_NEAR(r.max_error_abs, 0.5, 1e-12);
  EXPECT_NEAR(r.max_error, 0.5 / std::sqrt(22.0), 1e-12);
  EXPECT_NEAR(r.kg_error, 100.0 * std::sqrt(0.01875), 1e-9);
}

TEST(CompareSequences, MaxErrorUsesEuclideanDistance) {
  DynamicMesh a = HandOriginal(), b = HandOriginal();
  b.frame(1)[0] += 0.3f;  // vertex 0 of frame 1 moves by (0.3, 0.4, 0): distance 0.5
  b.frame(1)[1] += 0.4f;
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(a, b, &r).ok());
  EXPECT_NEAR(r.max_error_abs, 0.5, 1e-6);
}

TEST(BoundingBoxDiagonal, SpansAllFrames) {
  EXPECT_NEAR(BoundingBoxDiagonal(HandOriginal()), std::sqrt(22.0), 1e-12);
  const DynamicMesh one = FromFrames(1, {{1, 1, 1}, {2, 3, 3}});
  EXPECT_NEAR(BoundingBoxDiagonal(one), 3.0, 1e-12);
  EXPECT_EQ(BoundingBoxDiagonal(DynamicMesh{}), 0.0);
}

TEST(CompareSequences, MismatchedVertexOrFrameCountIsInvalidArgument) {
  const DynamicMesh a = MakeSampleSequence(SampleShape::kSheet, 8, 4);
  ErrorReport r;
  Status s = CompareSequences(a, MakeSampleSequence(SampleShape::kSheet, 9, 4), &r);
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("vertex counts differ"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("81"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("100"), std::string::npos) << s.message;
  s = CompareSequences(a, MakeSampleSequence(SampleShape::kSheet, 8, 5), &r);
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("frame counts differ: original has 4, decoded has 5"),
            std::string::npos)
      << s.message;
  DynamicMesh bad = a;
  bad.positions.pop_back();
  s = CompareSequences(a, bad, &r);
  EXPECT_EQ(s.code, StatusCode::kInvalidArgument);
  EXPECT_NE(s.message.find("decoded"), std::string::npos) << s.message;
}

// --- RMS surface distance ------------------------------------------------------------------

#ifdef MORPHPACK_HAVE_CGAL
#define REQUIRE_CGAL()
#else
#define REQUIRE_CGAL() GTEST_SKIP() << "metrics built without CGAL: rms_surface is -1"
#endif

TEST(RmsSurface, IdenticalMeshesGiveZero) {
  REQUIRE_CGAL();
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 16, 3);
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(m, m, &r, /*with_surface=*/true).ok());
  EXPECT_GE(r.rms_surface, 0.0);
  EXPECT_LT(r.rms_surface, 1e-9);
}

TEST(RmsSurface, SameSurfaceWithReorderedTrianglesGivesZero) {
  REQUIRE_CGAL();
  const DynamicMesh m = MakeSampleSequence(SampleShape::kSheet, 12, 2);
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(m, ReorderTriangles(m), &r, true).ok());
  EXPECT_GE(r.rms_surface, 0.0);
  EXPECT_LT(r.rms_surface, 1e-6);
}

TEST(RmsSurface, UniformlyOffsetSheetGivesTheOffsetWithin2Percent) {
  REQUIRE_CGAL();
  const float d = 0.01f;
  const DynamicMesh a = FlatSheet(24, 0.0f);
  const DynamicMesh b = FlatSheet(24, d);
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(a, b, &r, true).ok());
  EXPECT_NEAR(r.rms_surface, d, 0.02 * d);
  // Without shared connectivity (no hints) the answer is the same.
  ASSERT_TRUE(CompareSequences(a, ReorderTriangles(b), &r, true).ok());
  EXPECT_NEAR(r.rms_surface, d, 0.02 * d);
}

TEST(RmsSurface, AveragesFramesAndStaysBelowMaxVertexError) {
  REQUIRE_CGAL();
  // Two frames offset by 0.01 and 0.03: the average is 0.02.
  DynamicMesh a = FlatSheet(16, 0.0f), b = FlatSheet(16, 0.01f);
  DynamicMesh b2 = FlatSheet(16, 0.03f);
  a.positions.insert(a.positions.end(), a.positions.begin(), a.positions.end());
  b.positions.insert(b.positions.end(), b2.positions.begin(), b2.positions.end());
  a.frame_count = b.frame_count = 2;
  ErrorReport r;
  ASSERT_TRUE(CompareSequences(a, b, &r, true).ok());
  EXPECT_NEAR(r.rms_surface, 0.02, 0.0004);

  // Vertex noise on a closed blob: surface distance is positive but no larger than the
  // largest vertex displacement.
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 16, 2);
  DynamicMesh n = m;
  for (size_t i = 0; i < n.positions.size(); ++i) {
    n.positions[i] += 0.004f * float(std::sin(12.9898 * double(i)));
  }
  ASSERT_TRUE(CompareSequences(m, n, &r, true).ok());
  EXPECT_GT(r.rms_surface, 1e-4);
  EXPECT_LE(r.rms_surface, r.max_error_abs);
}

// --- Draco connectivity --------------------------------------------------------------------

#ifdef MORPHPACK_HAVE_DRACO
#define REQUIRE_DRACO()
#else
#define REQUIRE_DRACO() GTEST_SKIP() << "metrics built without Draco: DracoConnectivityBytes is -1"
#endif

TEST(DracoConnectivity, PositiveAndBelowFourBytesPerTriangle) {
  REQUIRE_DRACO();
  for (SampleShape shape : {SampleShape::kBlob, SampleShape::kSheet, SampleShape::kComponents,
                            SampleShape::kNonManifold}) {
    const DynamicMesh m = MakeSampleSequence(shape, 24, 1);
    const long bytes = DracoConnectivityBytes(m.triangles, m.vertex_count);
    EXPECT_GT(bytes, 0) << int(shape);
    EXPECT_LT(bytes, 4L * long(m.triangle_count())) << int(shape);
    RecordProperty("bytes_shape" + std::to_string(int(shape)), std::to_string(bytes));
  }
}

TEST(DracoConnectivity, RegularClosedMeshCostsFewBitsPerTriangle) {
  REQUIRE_DRACO();
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 32, 1);  // 2562 v, 5120 t
  const long bytes = DracoConnectivityBytes(m.triangles, m.vertex_count);
  // Valence edgebreaker on a near-regular mesh: well under 2 bits per triangle plus a header.
  EXPECT_LT(double(bytes) * 8.0 / m.triangle_count(), 2.0) << bytes << " bytes";
  EXPECT_GT(bytes, 20);
}

TEST(DracoConnectivity, InvalidTriangleListGivesMinusOne) {
  EXPECT_EQ(DracoConnectivityBytes({0, 1, 5}, 3), -1);
  EXPECT_EQ(DracoConnectivityBytes({0, 1}, 3), -1);
}

TEST(DracoConnectivity, DanceMeshFromSharedData) {
  REQUIRE_DRACO();
  const std::string file = std::string(MORPHPACK_SHARED_DATA) + "/small-off/dance_mesh/output0001.off";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "shared data not found: " << file;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(file, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  const long bytes = DracoConnectivityBytes(tri, static_cast<uint32_t>(pos.size() / 3));
  EXPECT_GT(bytes, 100);
  EXPECT_LT(bytes, 1500);  // 3000 triangles: well under 4 bits per triangle
  RecordProperty("dance_bytes", std::to_string(bytes));
  std::printf("dance_mesh: Draco connectivity %ld bytes for %zu triangles (%.2f bits/triangle)\n",
              bytes, tri.size() / 3, 8.0 * bytes / (tri.size() / 3));
}
