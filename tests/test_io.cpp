// Tests of frame-sequence input and output (lib/src/io): natural order, OBJ / OFF parsing,
// error messages, write-read round trips, the generated sample shapes, the shared data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "morphpack/io.hpp"

namespace fs = std::filesystem;
using namespace morphpack;

namespace {

// A fresh temporary folder, removed with its content at the end of the test.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("morphpack_io_") + (info ? info->name() : "x") + "_" +
                       std::to_string(::getpid()) + "_" + std::to_string(counter++);
    path_ = fs::temp_directory_path() / name;
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string Write(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::string Path(const std::string& name = "") const {
    return name.empty() ? path_.string() : (path_ / name).string();
  }

 private:
  fs::path path_;
};

// Expects a parse error whose message contains "NAME:LINE:".
void ExpectParseErrorAt(const Status& s, const std::string& file, int line,
                        const std::string& what = "") {
  EXPECT_EQ(s.code, StatusCode::kParseError) << s.message;
  const std::string where = file + ":" + std::to_string(line) + ":";
  EXPECT_NE(s.message.find(where), std::string::npos)
      << "message '" << s.message << "' does not name " << where;
  if (!what.empty()) {
    EXPECT_NE(s.message.find(what), std::string::npos)
        << "message '" << s.message << "' does not say '" << what << "'";
  }
}

// --- Topology helpers for the sample-shape tests ---------------------------------------------

using Edge = std::pair<uint32_t, uint32_t>;

// Number of triangles on each undirected edge.
std::map<Edge, int> EdgeTriangleCounts(const std::vector<uint32_t>& tris) {
  std::map<Edge, int> m;
  for (size_t t = 0; t < tris.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      uint32_t a = tris[t + k], b = tris[t + (k + 1) % 3];
      ++m[{std::min(a, b), std::max(a, b)}];
    }
  }
  return m;
}

// Number of times each directed edge occurs: consistent orientation means at most once.
std::map<Edge, int> DirectedEdgeCounts(const std::vector<uint32_t>& tris) {
  std::map<Edge, int> m;
  for (size_t t = 0; t < tris.size(); t += 3) {
    for (int k = 0; k < 3; ++k) ++m[{tris[t + k], tris[t + (k + 1) % 3]}];
  }
  return m;
}

uint32_t Find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Connected components of the vertices used by triangles (edge connectivity).
size_t ComponentCount(const std::vector<uint32_t>& tris, uint32_t nv) {
  std::vector<uint32_t> parent(nv);
  for (uint32_t i = 0; i < nv; ++i) parent[i] = i;
  for (size_t t = 0; t < tris.size(); t += 3) {
    for (int k = 1; k < 3; ++k) parent[Find(parent, tris[t])] = Find(parent, tris[t + k]);
  }
  std::set<uint32_t> roots;
  for (uint32_t t : tris) roots.insert(Find(parent, t));
  return roots.size();
}

// Vertices whose incident triangles do not form a single fan (edge-connected through
// manifold edges): non-manifold vertices.
std::vector<uint32_t> NonManifoldVertices(const std::vector<uint32_t>& tris, uint32_t nv) {
  std::vector<std::vector<size_t>> incident(nv);
  for (size_t t = 0; t < tris.size() / 3; ++t) {
    for (int k = 0; k < 3; ++k) incident[tris[3 * t + k]].push_back(t);
  }
  std::vector<uint32_t> result;
  for (uint32_t v = 0; v < nv; ++v) {
    const auto& inc = incident[v];
    if (inc.size() < 2) continue;
    // Union triangles around v that share an edge (v, w).
    std::vector<uint32_t> parent(inc.size());
    for (uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    std::map<uint32_t, std::vector<uint32_t>> by_other;
    for (uint32_t i = 0; i < inc.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        uint32_t w = tris[3 * inc[i] + k];
        if (w != v) by_other[w].push_back(i);
      }
    }
    for (const auto& kv : by_other) {
      for (size_t j = 1; j < kv.second.size(); ++j) {
        parent[Find(parent, kv.second[0])] = Find(parent, kv.second[j]);
      }
    }
    std::set<uint32_t> roots;
    for (uint32_t i = 0; i < inc.size(); ++i) roots.insert(Find(parent, i));
    if (roots.size() > 1) result.push_back(v);
  }
  return result;
}

// Signed volume of a closed triangle mesh (positive if outward CCW).
double SignedVolume(const std::vector<uint32_t>& tris, const float* p) {
  double vol = 0;
  for (size_t t = 0; t < tris.size(); t += 3) {
    const float* a = p + 3 * tris[t];
    const float* b = p + 3 * tris[t + 1];
    const float* c = p + 3 * tris[t + 2];
    vol += (a[0] * (double(b[1]) * c[2] - double(b[2]) * c[1]) -
            a[1] * (double(b[0]) * c[2] - double(b[2]) * c[0]) +
            a[2] * (double(b[0]) * c[1] - double(b[1]) * c[0])) /
           6.0;
  }
  return vol;
}

// Signed volume of each edge-connected component, in order of its first triangle.
std::vector<double> ComponentVolumes(const std::vector<uint32_t>& tris, const float* p, uint32_t nv) {
  std::vector<uint32_t> parent(nv);
  for (uint32_t i = 0; i < nv; ++i) parent[i] = i;
  for (size_t t = 0; t < tris.size(); t += 3) {
    for (int k = 1; k < 3; ++k) parent[Find(parent, tris[t])] = Find(parent, tris[t + k]);
  }
  std::map<uint32_t, std::vector<uint32_t>> by_root;
  std::vector<uint32_t> order;
  for (size_t t = 0; t < tris.size(); t += 3) {
    const uint32_t r = Find(parent, tris[t]);
    if (!by_root.count(r)) order.push_back(r);
    auto& v = by_root[r];
    v.insert(v.end(), tris.begin() + t, tris.begin() + t + 3);
  }
  std::vector<double> vols;
  for (uint32_t r : order) vols.push_back(SignedVolume(by_root[r], p));
  return vols;
}

bool AllEdgesHaveTwoTriangles(const std::vector<uint32_t>& tris) {
  for (const auto& kv : EdgeTriangleCounts(tris)) {
    if (kv.second != 2) return false;
  }
  return true;
}

bool EveryDirectedEdgeOnce(const std::vector<uint32_t>& tris) {
  for (const auto& kv : DirectedEdgeCounts(tris)) {
    if (kv.second != 1) return false;
  }
  return true;
}

}  // namespace

// --- Natural order -------------------------------------------------------------------------

TEST(NaturalSort, OrdersDigitRunsByNumericValue) {
  std::vector<std::string> v = {"10.obj", "2.obj", "1.obj", "100.obj", "20.obj", "3.obj"};
  NaturalSort(&v);
  EXPECT_EQ(v, (std::vector<std::string>{"1.obj", "2.obj", "3.obj", "10.obj", "20.obj",
                                         "100.obj"}));
}

TEST(NaturalSort, ComparesEveryDigitRunAndKeepsTextOrder) {
  std::vector<std::string> v = {"frame10_b.obj", "frame2_b.obj", "frame2_a.obj", "a2b10.off",
                                "a2b9.off", "frame.obj"};
  NaturalSort(&v);
  EXPECT_EQ(v, (std::vector<std::string>{"a2b9.off", "a2b10.off", "frame.obj", "frame2_a.obj",
                                         "frame2_b.obj", "frame10_b.obj"}));
}

TEST(NaturalSort, LeadingZerosTieBrokenByRunLength) {
  EXPECT_TRUE(NaturalLess("f1.obj", "f01.obj"));
  EXPECT_FALSE(NaturalLess("f01.obj", "f1.obj"));
  EXPECT_TRUE(NaturalLess("f001.obj", "f2.obj"));   // value first, then run length
  EXPECT_TRUE(NaturalLess("output0004.off", "output0010.off"));
  EXPECT_TRUE(NaturalLess("9", "10"));
  EXPECT_FALSE(NaturalLess("10", "9"));
  EXPECT_TRUE(NaturalLess("12345678901234567890", "123456789012345678901"));  // no overflow
}

TEST(NaturalSort, IsAStrictWeakOrder) {
  const std::vector<std::string> s = {"", "a", "a1", "a01", "a001", "a1b", "a01b", "a2", "a10",
                                      "b", "1", "01", "10", "x9y", "x09y", "x9z", "A1", "a1."};
  for (const auto& a : s) {
    EXPECT_FALSE(NaturalLess(a, a)) << a;
    for (const auto& b : s) {
      if (a != b) {
        EXPECT_NE(NaturalLess(a, b), NaturalLess(b, a)) << a << " vs " << b;
      }
      for (const auto& c : s) {
        if (NaturalLess(a, b) && NaturalLess(b, c)) {
          EXPECT_TRUE(NaturalLess(a, c)) << a << " < " << b << " < " << c;
        }
      }
    }
  }
}

// --- OBJ -----------------------------------------------------------------------------------

TEST(ReadObj, ParsesVerticesAndTriangles) {
  TempDir dir;
  const std::string p = dir.Write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1.5e-1\n"
                                             "f 1 2 3\nf 1 3 4\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  ASSERT_TRUE(ReadMeshFile(p, &pos, &tri).ok());
  EXPECT_EQ(pos, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.15f}));
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(ReadObj, SplitsQuadsAndPolygonsIntoFans) {
  TempDir dir;
  const std::string p = dir.Write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n"
                                              "f 1 2 3 4\nf 1 4 5 2 3\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  ASSERT_TRUE(ReadMeshFile(p, &pos, &tri).ok());
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3,  // quad
                                        0, 3, 4, 0, 4, 1, 0, 1, 2}));  // pentagon
}

TEST(ReadObj, AcceptsSlashFormsAndNegativeIndices) {
  TempDir dir;
  const std::string p = dir.Write("slash.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                  "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                                  "f 1/1 2/2 3/3\n"
                                  "f 1/1/1 2/2/1 3/3/1\n"
                                  "f 1//1 2//1 3//1\n"
                                  "v 1 1 0\n"
                                  "f -4 -3 -1\n"          // 1 2 4
                                  "f -2/2/1 -1//1 -4\n");  // 3 4 1
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(p, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(pos.size(), 12u);
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 3, 2, 3, 0}));
}

TEST(ReadObj, IgnoresCommentsGroupsMaterialsAndCrLf) {
  TempDir dir;
  const std::string p = dir.Write("misc.obj",
                                  "# a comment\r\nmtllib a.mtl\r\no thing\r\ng group\r\n"
                                  "s 1\r\nusemtl red\r\n\r\n   \r\n"
                                  "v 0 0 0 # trailing comment\r\nv 1 0 0 1.0\r\nv 0 1 0 1 0.5 0.2 \r\n"
                                  "vn 0 0 1\r\nf 1 2 3\r\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(p, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(pos, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ReadObj, AcceptsFaceReferencingLaterVertex) {
  TempDir dir;
  const std::string p = dir.Write("fwd.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(p, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ReadObj, ExtensionIsCaseInsensitive) {
  TempDir dir;
  const std::string p = dir.Write("UPPER.OBJ", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  EXPECT_TRUE(ReadMeshFile(p, &pos, &tri).ok());
}

// --- OFF -----------------------------------------------------------------------------------

TEST(ReadOff, ParsesHeaderCommentsCountsAndIgnoresFaceColours) {
  TempDir dir;
  const std::string p = dir.Write("a.off",
                                  "OFF\n# comment line\n4 2 0   # counts\n\n"
                                  "0 0 0\n1 0 0\n1 1 0 # c\n0 1 0\n"
                                  "3 0 1 2 255 0 0\n3 0 2 3 0.1 0.2 0.3 1.0\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(p, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(pos, (std::vector<float>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

TEST(ReadOff, SplitsPolygonsIntoFans) {
  TempDir dir;
  const std::string p = dir.Write("quad.off", "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 2 2\n"
                                              "4 0 1 2 3\n5 4 3 2 1 0\n");
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(p, &pos, &tri);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 3, 2, 4, 2, 1, 4, 1, 0}));
}

TEST(ReadOff, AcceptsCoffNoffCountsOnHeaderLineAndMissingHeader) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string coff = dir.Write("c.off", "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                              "0 1 0 0 0 255 255\n3 0 1 2\n");
  ASSERT_TRUE(ReadMeshFile(coff, &pos, &tri).ok());
  EXPECT_EQ(pos, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  const std::string noff = dir.Write("n.off", "NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n"
                                              "0 1 0 0 0 1\n3 0 1 2\n");
  ASSERT_TRUE(ReadMeshFile(noff, &pos, &tri).ok());
  EXPECT_EQ(pos, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  const std::string one_line = dir.Write("o.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(ReadMeshFile(one_line, &pos, &tri).ok());
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2}));
  const std::string headerless = dir.Write("h.off", "3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  ASSERT_TRUE(ReadMeshFile(headerless, &pos, &tri).ok());
  EXPECT_EQ(tri, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ReadOff, BinaryAnd4DOffAreUnsupported) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(dir.Write("b.off", "OFF BINARY\n"), &pos, &tri);
  EXPECT_EQ(s.code, StatusCode::kUnsupported) << s.message;
  EXPECT_NE(s.message.find("b.off:1:"), std::string::npos) << s.message;
  s = ReadMeshFile(dir.Write("4.off", "4OFF\n1 0 0\n0 0 0 1\n"), &pos, &tri);
  EXPECT_EQ(s.code, StatusCode::kUnsupported) << s.message;
}

// --- Errors --------------------------------------------------------------------------------

TEST(ReadErrors, NanCoordinateNamesFileAndLine) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string p = dir.Write("x.obj", "v 0 0 0\nv 1 0 0\n# c\nv 0 1 0\nv 0 nan 0\nf 1 2 3\n");
  ExpectParseErrorAt(ReadMeshFile(p, &pos, &tri), "x.obj", 5, "NaN");
  const std::string q = dir.Write("y.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n");
  ExpectParseErrorAt(ReadMeshFile(q, &pos, &tri), "y.off", 4, "infinite");
  const std::string r = dir.Write("z.obj", "v 0 0 1e60\n");  // finite double, not a float
  ExpectParseErrorAt(ReadMeshFile(r, &pos, &tri), "z.obj", 1, "float");
}

TEST(ReadErrors, FaceIndexOutOfRangeNamesFileLineAndCounts) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string p = dir.Write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 4\n");
  Status s = ReadMeshFile(p, &pos, &tri);
  ExpectParseErrorAt(s, "r.obj", 5, "face index 4 out of range (3 vertices)");
  const std::string n = dir.Write("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n");
  ExpectParseErrorAt(ReadMeshFile(n, &pos, &tri), "neg.obj", 4, "-4");
  const std::string z = dir.Write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  ExpectParseErrorAt(ReadMeshFile(z, &pos, &tri), "zero.obj", 4, "index 0");
  const std::string o = dir.Write("r.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  ExpectParseErrorAt(ReadMeshFile(o, &pos, &tri), "r.off", 6, "face index 3 out of range (3 vertices)");
}

TEST(ReadErrors, FaceWithTwoVerticesNamesFileAndLine) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string p = dir.Write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  ExpectParseErrorAt(ReadMeshFile(p, &pos, &tri), "two.obj", 5, "2 vertices");
  const std::string o = dir.Write("two.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n");
  ExpectParseErrorAt(ReadMeshFile(o, &pos, &tri), "two.off", 7, "2 vertices");
}

TEST(ReadErrors, GarbageLineNamesFileAndLine) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string p = dir.Write("g.obj", "v 0 0 0\nv 1 0 0\nhello world\n");
  ExpectParseErrorAt(ReadMeshFile(p, &pos, &tri), "g.obj", 3, "hello");
  const std::string c = dir.Write("c.obj", "v 0 0 0\nv 1 0x 0\n");
  ExpectParseErrorAt(ReadMeshFile(c, &pos, &tri), "c.obj", 2, "0x");
  const std::string f = dir.Write("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 three\n");
  ExpectParseErrorAt(ReadMeshFile(f, &pos, &tri), "f.obj", 4, "three");
  const std::string s = dir.Write("short.obj", "v 0 0\n");
  ExpectParseErrorAt(ReadMeshFile(s, &pos, &tri), "short.obj", 1, "2 coordinates");
}

TEST(ReadErrors, OffBadHeaderCountsAndTruncation) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  ExpectParseErrorAt(ReadMeshFile(dir.Write("x.off", "OFF\nthree 1 0\n"), &pos, &tri), "x.off", 2,
                     "expected 'V F E' counts");
  ExpectParseErrorAt(ReadMeshFile(dir.Write("h.off", "PLY\n"), &pos, &tri), "h.off", 1, "OFF");
  ExpectParseErrorAt(ReadMeshFile(dir.Write("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n"), &pos, &tri),
                     "t.off", 4, "2 of 3 vertices");
  ExpectParseErrorAt(
      ReadMeshFile(dir.Write("e.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n"), &pos,
                   &tri),
      "e.off", 7, "after the 1 faces");
  ExpectParseErrorAt(
      ReadMeshFile(dir.Write("m.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"), &pos, &tri),
      "m.off", 6, "declares 4 vertices but lists 3");
}

TEST(ReadErrors, MissingFileIsIoErrorNamingPath) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  const std::string p = dir.Path("does_not_exist.obj");
  Status s = ReadMeshFile(p, &pos, &tri);
  EXPECT_EQ(s.code, StatusCode::kIoError) << s.message;
  EXPECT_NE(s.message.find(p), std::string::npos) << s.message;
  DynamicMesh m;
  s = ReadFrameSequence({dir.Path("no_such_folder")}, &m);
  EXPECT_EQ(s.code, StatusCode::kIoError) << s.message;
  EXPECT_NE(s.message.find("no_such_folder"), std::string::npos) << s.message;
}

TEST(ReadErrors, FileWithoutVerticesIsError) {
  TempDir dir;
  std::vector<float> pos;
  std::vector<uint32_t> tri;
  Status s = ReadMeshFile(dir.Write("empty.obj", "# nothing\n"), &pos, &tri);
  EXPECT_EQ(s.code, StatusCode::kParseError);
  EXPECT_NE(s.message.find("empty.obj"), std::string::npos) << s.message;
}

// --- Sequences -----------------------------------------------------------------------------

namespace {
std::string TriangleObj(float z, const char* faces = "f 1 2 3\nf 1 3 4\n") {
  return "v 0 0 " + std::to_string(z) + "\nv 1 0 0\nv 1 1 0\nv 0 1 0\n" + faces;
}
}  // namespace

TEST(ReadFrameSequence, FolderIsReadInNaturalOrder) {
  TempDir dir;
  // Written in an order that differs from natural and from plain string order.
  for (int f : {10, 2, 1, 9, 0}) dir.Write(std::to_string(f) + ".obj", TriangleObj(float(f)));
  dir.Write("notes.txt", "not a mesh");
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(m.frame_count, 5u);
  EXPECT_EQ(m.vertex_count, 4u);
  EXPECT_EQ(m.triangles, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  const float expected_z[] = {0, 1, 2, 9, 10};
  for (uint32_t f = 0; f < 5; ++f) EXPECT_EQ(m.frame(f)[2], expected_z[f]) << "frame " << f;
}

TEST(ReadFrameSequence, MixedCaseExtensionsAndOffFramesInOneFolder) {
  TempDir dir;
  dir.Write("f1.OBJ", TriangleObj(1));
  dir.Write("f2.Off", "OFF\n4 2 0\n0 0 2\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(m.frame_count, 2u);
  EXPECT_EQ(m.frame(1)[2], 2.0f);
}

TEST(ReadFrameSequence, FrameRangeSelectsHalfOpenInterval) {
  TempDir dir;
  for (int f = 0; f < 6; ++f) dir.Write("f" + std::to_string(f) + ".obj", TriangleObj(float(f)));
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m, 2, 5);
  ASSERT_TRUE(s.ok()) << s.message;
  ASSERT_EQ(m.frame_count, 3u);
  EXPECT_EQ(m.frame(0)[2], 2.0f);
  EXPECT_EQ(m.frame(2)[2], 4.0f);
  ASSERT_TRUE(ReadFrameSequence({dir.Path()}, &m, 4).ok());
  EXPECT_EQ(m.frame_count, 2u);
  EXPECT_EQ(ReadFrameSequence({dir.Path()}, &m, 3, 7).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(ReadFrameSequence({dir.Path()}, &m, 6).code, StatusCode::kInvalidArgument);
}

TEST(ReadFrameSequence, FileListSortedOnlyWhenAsked) {
  TempDir dir;
  const std::string a = dir.Write("10.obj", TriangleObj(10));
  const std::string b = dir.Write("9.obj", TriangleObj(9));
  DynamicMesh m;
  ASSERT_TRUE(ReadFrameSequence({a, b}, &m, 0, 0, /*sort=*/true).ok());
  EXPECT_EQ(m.frame(0)[2], 9.0f);
  ASSERT_TRUE(ReadFrameSequence({a, b}, &m, 0, 0, /*sort=*/false).ok());
  EXPECT_EQ(m.frame(0)[2], 10.0f);
}

TEST(ReadFrameSequence, FrameWithDifferentFacesNamesFileAndLine) {
  TempDir dir;
  dir.Write("1.obj", TriangleObj(0));
  dir.Write("2.obj", TriangleObj(0));
  dir.Write("3.obj", TriangleObj(0, "f 1 2 3\nf 1 4 3\n"));
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  ExpectParseErrorAt(s, "3.obj", 6, "differs from the first frame");
  EXPECT_NE(s.message.find("1.obj:6"), std::string::npos) << s.message;
}

TEST(ReadFrameSequence, FrameWithDifferentVertexCountNamesFile) {
  TempDir dir;
  dir.Write("a1.obj", TriangleObj(0));
  dir.Write("a2.obj", TriangleObj(0) + "v 5 5 5\n");
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  EXPECT_EQ(s.code, StatusCode::kParseError);
  EXPECT_NE(s.message.find("a2.obj"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("5 vertices"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("has 4"), std::string::npos) << s.message;
}

TEST(ReadFrameSequence, FrameWithDifferentTriangleCountNamesFile) {
  TempDir dir;
  dir.Write("a1.obj", TriangleObj(0));
  dir.Write("a2.obj", TriangleObj(0, "f 1 2 3 4\nf 1 2 4\n"));  // 3 triangles
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  EXPECT_EQ(s.code, StatusCode::kParseError);
  EXPECT_NE(s.message.find("a2.obj: 3 triangles"), std::string::npos) << s.message;
}

TEST(ReadFrameSequence, BrokenFrameReportsItsOwnFileAndLine) {
  TempDir dir;
  dir.Write("1.obj", TriangleObj(0));
  dir.Write("12.obj", TriangleObj(0, "f 1 2 3\nf 1 3 5\n"));
  DynamicMesh m;
  ExpectParseErrorAt(ReadFrameSequence({dir.Path()}, &m), "12.obj", 6,
                     "face index 5 out of range (4 vertices)");
}

TEST(ReadFrameSequence, EmptyFolderIsError) {
  TempDir dir;
  dir.Write("readme.txt", "x");
  DynamicMesh m;
  Status s = ReadFrameSequence({dir.Path()}, &m);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find(dir.Path()), std::string::npos) << s.message;
  EXPECT_FALSE(ReadFrameSequence({}, &m).ok());
}

// --- Writing -------------------------------------------------------------------------------

TEST(WriteMesh, ObjAndOffRoundTripBitExact) {
  DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 8, 3);
  // Awkward values: tiny, huge, negative zero, many digits.
  m.positions[0] = 1e-30f;
  m.positions[1] = -3.4e38f;
  m.positions[2] = -0.0f;
  m.positions[3] = 0.1f;
  m.positions[4] = 16777217.0f;
  m.positions[5] = std::nextafter(1.0f, 2.0f);
  TempDir dir;
  for (const char* ext : {".obj", ".off"}) {
    const std::string p = dir.Path(std::string("frame") + ext);
    ASSERT_TRUE(WriteMeshFile(p, m, 0).ok());
    EXPECT_FALSE(fs::exists(p + ".tmp"));
    std::vector<float> pos;
    std::vector<uint32_t> tri;
    Status s = ReadMeshFile(p, &pos, &tri);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(tri, m.triangles) << ext;
    ASSERT_EQ(pos.size(), size_t(m.vertex_count) * 3);
    for (size_t i = 0; i < pos.size(); ++i) {
      ASSERT_EQ(std::memcmp(&pos[i], &m.positions[i], sizeof(float)), 0)
          << ext << " value " << i << ": " << pos[i] << " vs " << m.positions[i];
    }
  }
}

TEST(WriteMesh, WriteFrameSequenceThenReadFolderIsExact) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kSheet, 10, 12);
  TempDir dir;
  const std::string folder = dir.Path("seq/nested");
  ASSERT_TRUE(WriteFrameSequence(folder, m, "frame", ".off").ok());
  EXPECT_TRUE(fs::exists(folder + "/frame0000.off"));
  EXPECT_TRUE(fs::exists(folder + "/frame0011.off"));
  for (const auto& e : fs::directory_iterator(folder)) {
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
  DynamicMesh r;
  Status s = ReadFrameSequence({folder}, &r);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(r.vertex_count, m.vertex_count);
  EXPECT_EQ(r.frame_count, m.frame_count);
  EXPECT_EQ(r.triangles, m.triangles);
  EXPECT_EQ(r.positions, m.positions);

  ASSERT_TRUE(WriteFrameSequence(dir.Path("obj"), m, "f_", "obj").ok());
  ASSERT_TRUE(ReadFrameSequence({dir.Path("obj")}, &r).ok());
  EXPECT_EQ(r.positions, m.positions);
}

TEST(WriteMesh, RejectsBadFrameAndInconsistentMesh) {
  DynamicMesh m = MakeSampleSequence(SampleShape::kSheet, 4, 2);
  TempDir dir;
  EXPECT_EQ(WriteMeshFile(dir.Path("a.obj"), m, 2).code, StatusCode::kInvalidArgument);
  EXPECT_EQ(WriteMeshFile(dir.Path("a.stl"), m, 0).code, StatusCode::kInvalidArgument);
  m.triangles[0] = m.vertex_count;
  EXPECT_EQ(WriteMeshFile(dir.Path("a.obj"), m, 0).code, StatusCode::kInvalidArgument);
  EXPECT_FALSE(fs::exists(dir.Path("a.obj")));
  EXPECT_EQ(WriteMeshFile(dir.Path("missing_dir/a.obj"), MakeSampleSequence(SampleShape::kSheet, 4, 1), 0).code,
            StatusCode::kIoError);
}

// --- Sample shapes -------------------------------------------------------------------------

TEST(SampleShapes, AreDeterministicAndSizedByResolution) {
  for (SampleShape shape : {SampleShape::kBlob, SampleShape::kSheet, SampleShape::kComponents,
                            SampleShape::kNonManifold}) {
    const DynamicMesh a = MakeSampleSequence(shape, 16, 20);
    const DynamicMesh b = MakeSampleSequence(shape, 16, 20);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.frame_count, 20u);
    EXPECT_EQ(a.positions.size(), size_t(a.vertex_count) * 20 * 3);
    EXPECT_GE(a.vertex_count, 150u) << int(shape);
    EXPECT_LE(a.vertex_count, 1000u) << int(shape);
    for (uint32_t i : a.triangles) ASSERT_LT(i, a.vertex_count);
    // A longer sequence starts with the same frames.
    const DynamicMesh c = MakeSampleSequence(shape, 16, 30);
    EXPECT_TRUE(std::equal(a.positions.begin(), a.positions.end(), c.positions.begin()));
    // Larger resolution, more vertices.
    EXPECT_GT(MakeSampleSequence(shape, 32, 1).vertex_count, a.vertex_count);
  }
}

TEST(SampleShapes, MotionIsSmoothAndOfUnitScale) {
  for (SampleShape shape : {SampleShape::kBlob, SampleShape::kSheet, SampleShape::kComponents,
                            SampleShape::kNonManifold}) {
    const DynamicMesh m = MakeSampleSequence(shape, 16, 60);
    double max_abs = 0, max_step = 0, total_motion = 0;
    for (uint32_t f = 0; f < m.frame_count; ++f) {
      for (uint32_t i = 0; i < m.vertex_count * 3; ++i) {
        ASSERT_TRUE(std::isfinite(m.frame(f)[i]));
        max_abs = std::max(max_abs, double(std::fabs(m.frame(f)[i])));
        if (f > 0) {
          const double d = std::fabs(m.frame(f)[i] - m.frame(f - 1)[i]);
          max_step = std::max(max_step, d);
          total_motion += d;
        }
      }
    }
    EXPECT_GT(max_abs, 0.3) << int(shape);
    EXPECT_LT(max_abs, 3.0) << int(shape);
    EXPECT_LT(max_step, 0.15) << int(shape);      // no jumps between frames
    EXPECT_GT(total_motion, 1.0) << int(shape);   // but it does move
  }
}

TEST(SampleShapes, BlobIsClosedConsistentlyOrientedOutwardGenusZero) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 16, 5);
  EXPECT_TRUE(AllEdgesHaveTwoTriangles(m.triangles));
  EXPECT_TRUE(EveryDirectedEdgeOnce(m.triangles));
  EXPECT_EQ(ComponentCount(m.triangles, m.vertex_count), 1u);
  EXPECT_TRUE(NonManifoldVertices(m.triangles, m.vertex_count).empty());
  const size_t e = EdgeTriangleCounts(m.triangles).size();
  EXPECT_EQ(long(m.vertex_count) - long(e) + long(m.triangle_count()), 2);  // Euler: genus 0
  for (uint32_t f = 0; f < m.frame_count; ++f) EXPECT_GT(SignedVolume(m.triangles, m.frame(f)), 0.5);
}

TEST(SampleShapes, SheetHasBoundaryAndIsOrientedManifold) {
  const uint32_t res = 16;
  const DynamicMesh m = MakeSampleSequence(SampleShape::kSheet, res, 5);
  size_t boundary = 0;
  for (const auto& kv : EdgeTriangleCounts(m.triangles)) {
    EXPECT_LE(kv.second, 2);
    if (kv.second == 1) ++boundary;
  }
  EXPECT_EQ(boundary, 4u * res);
  EXPECT_TRUE(EveryDirectedEdgeOnce(m.triangles));
  EXPECT_EQ(ComponentCount(m.triangles, m.vertex_count), 1u);
  EXPECT_TRUE(NonManifoldVertices(m.triangles, m.vertex_count).empty());
}

TEST(SampleShapes, ComponentsHasThreeClosedComponents) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kComponents, 16, 5);
  EXPECT_EQ(ComponentCount(m.triangles, m.vertex_count), 3u);
  EXPECT_TRUE(AllEdgesHaveTwoTriangles(m.triangles));
  EXPECT_TRUE(EveryDirectedEdgeOnce(m.triangles));
  EXPECT_TRUE(NonManifoldVertices(m.triangles, m.vertex_count).empty());
  for (uint32_t f = 0; f < m.frame_count; ++f) {
    for (double v : ComponentVolumes(m.triangles, m.frame(f), m.vertex_count)) {
      EXPECT_GT(v, 0.01) << "component inverted or flat in frame " << f;
    }
  }
}

TEST(SampleShapes, NonManifoldHasSharedVertexAndThreeTriangleEdge) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kNonManifold, 16, 5);
  const auto nm = NonManifoldVertices(m.triangles, m.vertex_count);
  EXPECT_FALSE(nm.empty());
  size_t three = 0;
  for (const auto& kv : EdgeTriangleCounts(m.triangles)) {
    EXPECT_LE(kv.second, 3);
    if (kv.second == 3) ++three;
  }
  EXPECT_EQ(three, 1u);  // the fin's edge
  EXPECT_EQ(ComponentCount(m.triangles, m.vertex_count), 1u);  // joined at the shared vertex
  // The shared vertex (the hinge at the origin) has two separate fans and does not move.
  bool found_hinge = false;
  for (uint32_t v : nm) {
    const float* p0 = m.frame(0) + 3 * v;
    if (std::fabs(p0[0]) + std::fabs(p0[1]) + std::fabs(p0[2]) < 1e-6f) found_hinge = true;
  }
  EXPECT_TRUE(found_hinge);
}

// --- Shared data ---------------------------------------------------------------------------

TEST(SharedData, DanceMeshHas1502Vertices3000Triangles11Frames) {
  const std::string folder = std::string(MORPHPACK_SHARED_DATA) + "/small-off/dance_mesh";
  if (!fs::is_directory(folder)) GTEST_SKIP() << "shared data not found: " << folder;
  DynamicMesh m;
  const auto t0 = std::chrono::steady_clock::now();
  Status s = ReadFrameSequence({folder}, &m);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.vertex_count, 1502u);
  EXPECT_EQ(m.triangle_count(), 3000u);
  EXPECT_EQ(m.frame_count, 11u);
  RecordProperty("read_ms", std::to_string(ms));
  // Coordinates are in millimetres: a body of about 2 m.
  float lo = m.positions[1], hi = m.positions[1];
  for (size_t i = 1; i < m.positions.size(); i += 3) {
    lo = std::min(lo, m.positions[i]);
    hi = std::max(hi, m.positions[i]);
  }
  EXPECT_GT(hi - lo, 500.0f);
  EXPECT_LT(hi - lo, 3000.0f);
}

TEST(SharedData, HandstandMeshReadsDespiteNonManifoldEdge) {
  const std::string folder = std::string(MORPHPACK_SHARED_DATA) + "/small-off/handstand_mesh";
  if (!fs::is_directory(folder)) GTEST_SKIP() << "shared data not found: " << folder;
  DynamicMesh m;
  Status s = ReadFrameSequence({folder}, &m, 0, 3);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(m.vertex_count, 2501u);
  EXPECT_EQ(m.triangle_count(), 5000u);
  EXPECT_EQ(m.frame_count, 3u);
}
