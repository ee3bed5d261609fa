// Point caches (lib/src/io/point_cache.cpp): PC2 and MDD written by the project's writer and read
// back exactly; truncated, padded and lying headers, bad signatures and non-finite values are
// errors naming the file and the field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "morphpack/io.hpp"

namespace fs = std::filesystem;
using namespace morphpack;

namespace {

std::string TempPath(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  fs::path dir = fs::temp_directory_path() /
                 ("morphpack_pc_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}
void WriteAll(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void ExpectError(const Status& s, const std::string& path, const std::string& field) {
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find(path), std::string::npos) << s.message;
  EXPECT_NE(s.message.find(field), std::string::npos) << s.message;
}

void PutLe32(std::string* b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + i] = char(v >> (8 * i));
}
void PutBe32(std::string* b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + i] = char(v >> (8 * (3 - i)));
}

DynamicMesh Sample() { return MakeSampleSequence(SampleShape::kBlob, 4, 7); }

}  // namespace

TEST(PointCache, Pc2AndMddRoundTripBitExact) {
  const DynamicMesh m = Sample();
  for (const char* ext : {".pc2", ".mdd", ".PC2"}) {
    const std::string path = TempPath(std::string("cache") + ext);
    ASSERT_TRUE(WritePointCache(path, m, 24.0).ok());
    PointCache c;
    Status s = ReadPointCache(path, &c);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_EQ(c.point_count, m.vertex_count);
    EXPECT_EQ(c.frame_count, m.frame_count);
    ASSERT_EQ(c.positions.size(), m.positions.size());
    EXPECT_EQ(std::memcmp(c.positions.data(), m.positions.data(), m.positions.size() * 4), 0) << ext;
    if (std::string(ext) == ".mdd") {
      EXPECT_NEAR(c.fps, 24.0, 1e-3);  // from the frame times
    } else {
      EXPECT_EQ(c.fps, 0.0);  // PC2 stores no rate
    }
  }
}

TEST(PointCache, WriterProducesTheDocumentedLayout) {
  const DynamicMesh m = Sample();
  const std::string pc2 = TempPath("a.pc2"), mdd = TempPath("a.mdd");
  ASSERT_TRUE(WritePointCache(pc2, m, 30.0).ok());
  ASSERT_TRUE(WritePointCache(mdd, m, 30.0).ok());
  const std::string a = ReadAll(pc2), b = ReadAll(mdd);
  EXPECT_EQ(a.size(), 32 + size_t(m.vertex_count) * m.frame_count * 12);
  EXPECT_EQ(a.compare(0, 12, std::string("POINTCACHE2\0", 12)), 0);
  EXPECT_EQ(b.size(), 8 + 4 * size_t(m.frame_count) + size_t(m.vertex_count) * m.frame_count * 12);
  EXPECT_EQ(uint8_t(b[3]), m.frame_count);  // big-endian frame count
  // The first coordinate, in each byte order.
  float x;
  std::memcpy(&x, a.data() + 32, 4);
  EXPECT_EQ(x, m.positions[0]);
  uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u = u << 8 | uint8_t(b[8 + 4 * m.frame_count + i]);
  std::memcpy(&x, &u, 4);
  EXPECT_EQ(x, m.positions[0]);
}

TEST(PointCache, EveryTruncationIsAnErrorNamingTheFile) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 2, 3);
  for (const char* ext : {".pc2", ".mdd"}) {
    const std::string path = TempPath(std::string("full") + ext), cut = TempPath(std::string("cut") + ext);
    ASSERT_TRUE(WritePointCache(path, m, 30.0).ok());
    const std::string bytes = ReadAll(path);
    for (size_t n = 0; n < bytes.size(); n += (n < 64 ? 1 : 37)) {
      WriteAll(cut, bytes.substr(0, n));
      PointCache c;
      Status s = ReadPointCache(cut, &c);
      EXPECT_FALSE(s.ok()) << ext << " cut at " << n;
      EXPECT_NE(s.message.find(cut), std::string::npos) << s.message;
    }
    WriteAll(cut, bytes + "x");
    PointCache c;
    ExpectError(ReadPointCache(cut, &c), cut, "trailing bytes");
  }
}

TEST(PointCache, LyingHeadersAreRefusedBeforeAllocating) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 2, 3);
  const std::string pc2 = TempPath("l.pc2"), mdd = TempPath("l.mdd");
  ASSERT_TRUE(WritePointCache(pc2, m, 30.0).ok());
  ASSERT_TRUE(WritePointCache(mdd, m, 30.0).ok());
  // Counts near 2^31: honouring them would mean allocating terabytes; the reader compares the
  // size they imply with the file's size first.
  std::string b = ReadAll(pc2);
  PutLe32(&b, 16, 0x7fffffffu);
  PutLe32(&b, 28, 0x7fffffffu);
  WriteAll(pc2, b);
  PointCache c;
  ExpectError(ReadPointCache(pc2, &c), pc2, "PC2 header");
  EXPECT_TRUE(c.positions.empty());
  b = ReadAll(mdd);
  PutBe32(&b, 0, 0x7ffffff0u);
  WriteAll(mdd, b);
  ExpectError(ReadPointCache(mdd, &c), mdd, "MDD header");
  PutBe32(&b, 0, 0xffffffffu);  // negative as int32
  WriteAll(mdd, b);
  ExpectError(ReadPointCache(mdd, &c), mdd, "frame count");
  EXPECT_TRUE(c.positions.empty());
}

TEST(PointCache, BadSignatureVersionRateAndValuesNameTheField) {
  const DynamicMesh m = MakeSampleSequence(SampleShape::kBlob, 2, 3);
  const std::string path = TempPath("b.pc2");
  ASSERT_TRUE(WritePointCache(path, m, 30.0).ok());
  const std::string good = ReadAll(path);
  PointCache c;
  std::string b = good;
  b[0] = 'X';
  WriteAll(path, b);
  ExpectError(ReadPointCache(path, &c), path, "signature");
  b = good;
  PutLe32(&b, 12, 2);
  WriteAll(path, b);
  ExpectError(ReadPointCache(path, &c), path, "fileVersion");
  b = good;
  PutLe32(&b, 24, 0);  // sample rate 0
  WriteAll(path, b);
  ExpectError(ReadPointCache(path, &c), path, "sampleRate");
  b = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  uint32_t u;
  std::memcpy(&u, &nan, 4);
  PutLe32(&b, 32 + 12 * m.vertex_count + 4, u);  // frame 1, point 0, y
  WriteAll(path, b);
  ExpectError(ReadPointCache(path, &c), path, "frame 1, point 0: coordinate y");
  EXPECT_FALSE(ReadPointCache(TempPath("missing.mdd"), &c).ok());
  ExpectError(ReadPointCache(TempPath("x.abc"), &c), "x.abc", "extension");
}

TEST(PointCache, SequenceNeedsTheMeshVertexCountAndSelectsFrames) {
  const DynamicMesh m = Sample();
  const std::string obj = TempPath("rest.obj"), cache = TempPath("anim.mdd");
  ASSERT_TRUE(WriteMeshFile(obj, m, 0).ok());
  ASSERT_TRUE(WritePointCache(cache, m, 30.0).ok());
  DynamicMesh d;
  double fps = 0;
  Status s = ReadPointCacheSequence(obj, cache, &d, 2, 5, &fps);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_EQ(d.frame_count, 3u);
  EXPECT_EQ(d.triangles, m.triangles);
  EXPECT_EQ(std::memcmp(d.frame(0), m.frame(2), size_t(m.vertex_count) * 12), 0);
  EXPECT_NEAR(fps, 30.0, 1e-3);
  const DynamicMesh other = MakeSampleSequence(SampleShape::kBlob, 2, 3);
  const std::string wrong = TempPath("other.pc2");
  ASSERT_TRUE(WritePointCache(wrong, other, 30.0).ok());
  ExpectError(ReadPointCacheSequence(obj, wrong, &d), wrong, "points, the mesh");
  ExpectError(ReadPointCacheSequence(obj, cache, &d, 7, 9), cache, "select nothing");
}
