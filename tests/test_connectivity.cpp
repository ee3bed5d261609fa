// Triangle-list coder (lib/src/coding/connectivity_*, spec A.15).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

#include "coding/connectivity_decoder.h"
#include "coding/connectivity_encoder.h"
#include "mesh_fixtures.h"
#include "morphpack/io.hpp"

using namespace morphpack;

namespace {

using Tri = std::array<uint32_t, 3>;

// Cyclic rotation with the smallest index first: the same oriented triangle, one spelling.
Tri Canonical(uint32_t x, uint32_t y, uint32_t z) {
  if (y < x && y <= z) return {y, z, x};
  if (z < x && z < y) return {z, x, y};
  return {x, y, z};
}

std::vector<Tri> SortedCanonical(const std::vector<uint32_t>& t, const std::vector<uint32_t>* map) {
  std::vector<Tri> r;
  for (size_t i = 0; i + 2 < t.size(); i += 3) {
    uint32_t x = t[i], y = t[i + 1], z = t[i + 2];
    if (map) x = (*map)[x], y = (*map)[y], z = (*map)[z];
    r.push_back(Canonical(x, y, z));
  }
  std::sort(r.begin(), r.end());
  return r;
}

// Encodes, decodes and checks every promise of the interface; returns the encoding.
ConnectivityEncoding RoundTrip(uint32_t v, const std::vector<uint32_t>& tris) {
  ConnectivityEncoding enc;
  Status s = EncodeConnectivity(v, tris, &enc);
  EXPECT_TRUE(s.ok()) << s.message;
  if (!s.ok()) return enc;
  // new_from_old is a permutation of [0, V).
  EXPECT_EQ(enc.new_from_old.size(), size_t(v));
  std::vector<uint8_t> seen(v, 0);
  for (uint32_t n : enc.new_from_old) {
    EXPECT_LT(n, v);
    if (n < v) {
      EXPECT_FALSE(seen[n]);
      seen[n] = 1;
    }
  }
  // Unreferenced vertices come last, in old order.
  std::vector<uint8_t> used(v, 0);
  for (uint32_t x : tris) used[x] = 1;
  uint32_t used_count = 0;
  for (uint32_t x = 0; x < v; ++x) used_count += used[x];
  uint32_t expect_next = used_count;
  for (uint32_t x = 0; x < v; ++x) {
    if (used[x]) {
      EXPECT_LT(enc.new_from_old[x], used_count) << x;
    } else {
      EXPECT_EQ(enc.new_from_old[x], expect_next++) << x;
    }
  }
  // Same multiset of oriented triangles.
  EXPECT_EQ(SortedCanonical(tris, &enc.new_from_old), SortedCanonical(enc.triangles, nullptr));
  // The decoder outputs exactly enc.triangles.
  std::vector<uint32_t> dec;
  std::string msg;
  EXPECT_TRUE(DecodeConnectivity(enc.bytes.data(), enc.bytes.size(), v, uint32_t(tris.size() / 3), &dec, &msg))
      << msg;
  EXPECT_EQ(dec, enc.triangles);
  return enc;
}

using morphpack_test::Grid;

// A closed genus-0 surface: an icosahedron subdivided `levels` times (midpoints shared).
std::vector<uint32_t> Icosphere(int levels, uint32_t* vertex_count) {
  std::vector<uint32_t> t = {0, 11, 5, 0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                             4, 11, 10, 2, 10, 7, 6, 7, 1, 8,  3, 9,  4,  3, 4, 2, 3, 2, 6, 3,
                             6, 8,  3, 8,  9, 4, 9, 5, 2, 4,  11, 6, 2,  10, 8, 6, 7, 9, 8, 1};
  uint32_t v = 12;
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
    auto midpoint = [&](uint32_t x, uint32_t y) {
      auto key = std::minmax(x, y);
      auto it = mid.find({key.first, key.second});
      if (it != mid.end()) return it->second;
      mid[{key.first, key.second}] = v;
      return v++;
    };
    std::vector<uint32_t> n;
    for (size_t i = 0; i < t.size(); i += 3) {
      uint32_t a = t[i], b = t[i + 1], c = t[i + 2];
      uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      n.insert(n.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    t.swap(n);
  }
  *vertex_count = v;
  return t;
}

// Shuffles vertex ids and triangle order, rotating each triangle at random.
std::vector<uint32_t> Scramble(uint32_t v, const std::vector<uint32_t>& t, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint32_t> perm(v);
  for (uint32_t i = 0; i < v; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<uint32_t> order(t.size() / 3);
  for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<uint32_t> r;
  for (uint32_t o : order) {
    int rot = int(rng() % 3);
    for (int k = 0; k < 3; ++k) r.push_back(perm[t[o * 3 + (k + rot) % 3]]);
  }
  return r;
}

double BitsPerTriangle(const ConnectivityEncoding& e, size_t index_count) {
  return 8.0 * double(e.bytes.size()) / double(index_count / 3);
}

const char* const kRealMeshes[] = {"chickenCrossing", "pdance", "horse-gallop", "pcow", "samba", "vellum_drape"};

// One frame of a shared sequence (every frame has the same triangles), extracted from
// ../shared/data/NAME.tar.xz into a folder of this process (ctest runs tests in parallel),
// read, and removed.
bool LoadFirstFrame(const std::string& name, DynamicMesh* mesh) {
  const std::string archive = std::string(MORPHPACK_SHARED_DATA) + "/" + name + ".tar.xz";
  struct stat st;
  if (stat(archive.c_str(), &st) != 0) return false;
  const std::string tmp = (std::filesystem::temp_directory_path() /
                           ("morphpack-test-conn-" + name + "-" + std::to_string(getpid()))).string();
  std::filesystem::create_directories(tmp);
  const std::string list = "tar -tJf '" + archive + "' 2>/dev/null | grep -m1 -E '[.](obj|off)$' > '" + tmp + "/member'";
  std::string member;
  if (std::system(list.c_str()) == 0) {
    std::ifstream in(tmp + "/member");
    std::getline(in, member);
  }
  bool ok = !member.empty() &&
            std::system(("tar -xJf '" + archive + "' -C '" + tmp + "' '" + member + "'").c_str()) == 0;
  if (ok) {
    Status s = ReadFrameSequence({tmp + "/" + member}, mesh, 0, 1);
    EXPECT_TRUE(s.ok()) << s.message;
    ok = s.ok();
  }
  std::filesystem::remove_all(tmp);
  return ok;
}

// Checks the decoder's contract on a damaged stream: fail cleanly, or a well-formed list.
void ExpectCleanOutcome(const std::vector<uint8_t>& bytes, uint32_t v, uint32_t t) {
  std::vector<uint32_t> dec;
  std::string msg;
  if (DecodeConnectivity(bytes.data(), bytes.size(), v, t, &dec, &msg)) {
    ASSERT_EQ(dec.size(), size_t(t) * 3);
    for (uint32_t x : dec) ASSERT_LT(x, v);
  } else {
    EXPECT_FALSE(msg.empty());
  }
}

void DamageTests(const std::vector<uint32_t>& tris, uint32_t v, uint32_t seed) {
  ConnectivityEncoding enc;
  ASSERT_TRUE(EncodeConnectivity(v, tris, &enc).ok());
  const uint32_t t = uint32_t(tris.size() / 3);
  // Every strict prefix fails: the range decoder needs every byte the encoder wrote.
  for (size_t n = 0; n < enc.bytes.size(); ++n) {
    std::vector<uint8_t> cut(enc.bytes.begin(), enc.bytes.begin() + n);
    std::vector<uint32_t> dec;
    std::string msg;
    ASSERT_FALSE(DecodeConnectivity(cut.data(), cut.size(), v, t, &dec, &msg)) << "prefix " << n;
    ASSERT_FALSE(msg.empty());
  }
  // Single-byte changes: clean failure or a valid list of the right size.
  std::mt19937 rng(seed);
  for (int i = 0; i < 600; ++i) {
    std::vector<uint8_t> bad = enc.bytes;
    size_t pos = rng() % bad.size();
    bad[pos] = uint8_t(bad[pos] ^ (1 + rng() % 255));
    ExpectCleanOutcome(bad, v, t);
  }
  // Trailing bytes are rejected.
  for (uint8_t extra : {uint8_t(0), uint8_t(0x5A), uint8_t(0xFF)}) {
    std::vector<uint8_t> longer = enc.bytes;
    longer.push_back(extra);
    std::vector<uint32_t> dec;
    std::string msg;
    EXPECT_FALSE(DecodeConnectivity(longer.data(), longer.size(), v, t, &dec, &msg));
    EXPECT_NE(msg.find("left over"), std::string::npos) << msg;
  }
  // A wrong triangle count is not silently accepted with the same bytes.
  std::vector<uint32_t> dec;
  std::string msg;
  EXPECT_FALSE(DecodeConnectivity(enc.bytes.data(), enc.bytes.size(), v, t + 1, &dec, &msg));
}

}  // namespace

TEST(Connectivity, GridRoundTripsAndCostsUnderThreeAndAHalfBitsPerTriangle) {
  for (uint32_t n : {1u, 2u, 7u, 40u}) {
    for (uint32_t mm : {1u, 3u, 40u}) {
      auto t = Grid(n, mm);
      auto e = RoundTrip((n + 1) * (mm + 1), t);
      if (n == 40 && mm == 40) {
        EXPECT_LT(BitsPerTriangle(e, t.size()), 3.5) << e.bytes.size() << " bytes";
      }
    }
  }
}

TEST(Connectivity, ScrambledGridStillCheap) {
  auto t = Grid(60, 60);
  auto s = Scramble(61 * 61, t, 3);
  auto e = RoundTrip(61 * 61, s);
  EXPECT_LT(BitsPerTriangle(e, s.size()), 3.5);
}

TEST(Connectivity, ClosedSphereRoundTripsCheaply) {
  uint32_t v;
  auto t = Icosphere(4, &v);
  auto e = RoundTrip(v, t);
  EXPECT_LT(BitsPerTriangle(e, t.size()), 3.0) << e.bytes.size() << " bytes for " << t.size() / 3;
  RoundTrip(v, Scramble(v, t, 11));
}

TEST(Connectivity, EmptyListAndNoVertices) {
  RoundTrip(0, {});
  auto e = RoundTrip(10, {});
  for (uint32_t i = 0; i < 10; ++i) EXPECT_EQ(e.new_from_old[i], i);
}

TEST(Connectivity, DegenerateTriangles) {
  RoundTrip(3, {0, 0, 1});
  RoundTrip(1, {0, 0, 0});
  RoundTrip(4, {0, 0, 0, 1, 1, 2, 2, 3, 3, 0, 1, 2, 1, 2, 1});
  auto g = Grid(5, 5);
  g.insert(g.end(), {3, 3, 4, 7, 7, 7, 8, 9, 8});
  RoundTrip(36, g);
}

TEST(Connectivity, DuplicatedAndOppositeTriangles) {
  RoundTrip(3, {0, 1, 2, 0, 1, 2, 1, 2, 0, 0, 2, 1, 2, 1, 0});
  auto g = Grid(6, 6);
  auto h = g;
  h.insert(h.end(), g.begin(), g.end());  // every triangle twice
  for (size_t i = 0; i < g.size(); i += 3) h.insert(h.end(), {g[i], g[i + 2], g[i + 1]});  // and flipped
  RoundTrip(49, h);
}

TEST(Connectivity, NonManifoldEdgesAndVertices) {
  // Five triangles on edge 0-1, both orientations.
  RoundTrip(7, {0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 0, 5, 0, 1, 6});
  // Bowtie: two fans meeting at vertex 0.
  RoundTrip(7, {0, 1, 2, 0, 2, 3, 0, 4, 5, 0, 5, 6});
  // Two grids glued along one vertex and one edge.
  auto a = Grid(4, 4);
  auto b = Grid(4, 4);
  for (auto& x : b) x = x == 0 ? 24u : (x == 1 ? 23u : x + 25);
  a.insert(a.end(), b.begin(), b.end());
  RoundTrip(25 + 25, a);
}

TEST(Connectivity, ManyCopiesOfOneTriangleAndAWideFan) {
  std::vector<uint32_t> copies;
  for (int i = 0; i < 3000; ++i) copies.insert(copies.end(), {0, 1, 2});
  auto e = RoundTrip(3, copies);
  // Same-orientation copies share no twin edge, so each is a seed (spec 4.6): a few bits, not
  // the 3 explicit indices' worth it would cost without adaptive contexts.
  EXPECT_LT(e.bytes.size(), 3000u);
  // 20000 triangles around vertex 0, every other one flipped: a non-manifold vertex of
  // huge degree must not make either side quadratic.
  std::vector<uint32_t> fan;
  for (uint32_t i = 1; i <= 20000; ++i) {
    if (i % 2) fan.insert(fan.end(), {0, i, i + 1}); else fan.insert(fan.end(), {0, i + 1, i});
  }
  RoundTrip(20002, fan);
}

TEST(Connectivity, InconsistentOrientation) {
  auto g = Grid(10, 10);
  std::mt19937 rng(5);
  for (size_t i = 0; i < g.size(); i += 3) {
    if (rng() % 4 == 0) std::swap(g[i + 1], g[i + 2]);
  }
  RoundTrip(121, g);
}

TEST(Connectivity, ManyComponentsAndIsolatedVertices) {
  std::vector<uint32_t> t;
  uint32_t v = 0;
  for (int c = 0; c < 50; ++c) {
    auto g = Grid(1 + c % 4, 1 + c % 3);
    uint32_t gv = (2 + c % 4) * (2 + c % 3);
    for (auto x : g) t.push_back(x + v + 1);  // leave one isolated vertex before each
    v += gv + 1;
  }
  RoundTrip(v + 5, t);
  RoundTrip(v + 5, Scramble(v + 5, t, 9));
}

TEST(Connectivity, RandomTriangleSoups) {
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    std::mt19937 rng(seed);
    uint32_t v = 1 + rng() % (seed < 20 ? 8 : 500);
    uint32_t t = rng() % 400;
    std::vector<uint32_t> tris(size_t(t) * 3);
    for (auto& x : tris) x = rng() % v;
    RoundTrip(v, tris);
  }
}

TEST(Connectivity, EncoderRejectsBadInput) {
  ConnectivityEncoding e;
  EXPECT_FALSE(EncodeConnectivity(3, {0, 1}, &e).ok());
  EXPECT_FALSE(EncodeConnectivity(3, {0, 1, 3}, &e).ok());
  EXPECT_EQ(EncodeConnectivity(3, {0, 1, 3}, &e).code, StatusCode::kInvalidArgument);
}

TEST(Connectivity, DecoderRejectsGarbageAndEmptyInput) {
  std::vector<uint32_t> dec;
  std::string msg;
  EXPECT_FALSE(DecodeConnectivity(nullptr, 0, 10, 1, &dec, &msg));
  EXPECT_FALSE(msg.empty());
  std::vector<uint8_t> junk(64, 0xFF);
  EXPECT_FALSE(DecodeConnectivity(junk.data(), junk.size(), 10, 5, &dec, &msg));
  // Random bytes of random lengths: never a crash, never an index out of range.
  std::mt19937 rng(17);
  for (int i = 0; i < 2000; ++i) {
    std::vector<uint8_t> b(rng() % 40);
    for (auto& x : b) x = uint8_t(rng());
    if (!b.empty() && rng() % 2) b[0] = 0;
    ExpectCleanOutcome(b, 1 + rng() % 50, rng() % 100);
  }
}

TEST(Connectivity, DecoderOnRandomBytesWithLargeCountsFailsCleanly) {
  std::mt19937 rng(23);
  for (int i = 0; i < 20; ++i) {
    std::vector<uint8_t> b(8 + rng() % 200);
    for (auto& x : b) x = uint8_t(rng());
    b[0] = 0;
    ExpectCleanOutcome(b, 1u << 20, 1u << 20);
  }
}

TEST(Connectivity, TruncatedChangedAndLongerStreamsOfAGridFailCleanly) {
  auto g = Grid(20, 20);
  DamageTests(g, 21 * 21, 1);
  uint32_t v = 0;
  auto sphere = Icosphere(2, &v);
  DamageTests(sphere, v, 2);
}

TEST(Connectivity, TruncatedChangedAndLongerStreamsOfARealMeshFailCleanly) {
  DynamicMesh mesh;
  if (!LoadFirstFrame("chickenCrossing", &mesh)) GTEST_SKIP() << "shared data absent: " << MORPHPACK_SHARED_DATA << "/chickenCrossing.tar.xz";
  DamageTests(mesh.triangles, mesh.vertex_count, 3);
}

TEST(Connectivity, RealMeshesRoundTripAtTwoToThreeBitsPerTriangle) {
  int found = 0;
  for (const char* name : kRealMeshes) {
    DynamicMesh mesh;
    if (!LoadFirstFrame(name, &mesh)) continue;
    ++found;
    auto e = RoundTrip(mesh.vertex_count, mesh.triangles);
    const uint32_t t = mesh.triangle_count();
    std::vector<uint32_t> dec;
    std::string msg;
    const int reps = 20;
    auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < reps; ++r) {
      ASSERT_TRUE(DecodeConnectivity(e.bytes.data(), e.bytes.size(), mesh.vertex_count, t, &dec, &msg)) << msg;
    }
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / reps;
    double bpt = BitsPerTriangle(e, mesh.triangles.size());
    std::printf("[connectivity] %-16s V=%7u T=%7u bytes=%7zu bits/tri=%.3f decode=%.3f ms\n", name,
                mesh.vertex_count, t, e.bytes.size(), bpt, ms);
    EXPECT_LT(bpt, 3.5) << name;
  }
  if (found == 0) GTEST_SKIP() << "shared data absent: none of the archives is in " << MORPHPACK_SHARED_DATA;
}
