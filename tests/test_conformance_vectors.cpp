// The decoder against the committed conformance vectors of conformance/vectors/ (spec A.13):
// bit-exact quantized coefficients after every level prefix, positions within tolerance.
// These golden files pin bitstream version 1.0.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "conformance/vectors.hpp"

using namespace morphpack;

namespace {

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::vector<std::string> VectorNames() {
  std::vector<std::string> names;
  const std::string dir = std::string(MORPHPACK_SOURCE_DIR) + "/conformance/vectors";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(ConformanceVectors, EveryVectorDecodesBitExactAtEveryLevelPrefix) {
  const std::string dir = std::string(MORPHPACK_SOURCE_DIR) + "/conformance/vectors/";
  auto names = VectorNames();
  ASSERT_GE(names.size(), 8u) << "vectors missing from " << dir;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    std::ifstream jf(dir + name + ".json");
    std::stringstream ss;
    ss << jf.rdbuf();
    const std::string json = ss.str();
    // The hashes: the 16-hex-digit strings of the "quantizedHashFnv1a64" array.
    const std::string field = "\"quantizedHashFnv1a64\": [";
    const size_t start = json.find(field);
    ASSERT_NE(start, std::string::npos);
    const size_t end = json.find(']', start);
    ASSERT_NE(end, std::string::npos);
    std::vector<uint64_t> hashes;
    for (size_t q = json.find('"', start + field.size()); q < end; q = json.find('"', q + 18)) {
      ASSERT_LT(q + 17, json.size());
      hashes.push_back(std::stoull(json.substr(q + 1, 16), nullptr, 16));
    }
    VectorExpectation e;
    Status st = ComputeExpectation(ReadBytes(dir + name + ".mpk"), &e);
    ASSERT_TRUE(st.ok()) << st.message;
    ASSERT_EQ(e.prefix_hashes.size(), e.level_count + 1);
    EXPECT_EQ(e.prefix_hashes, hashes);
    auto q = ReadBytes(dir + name + ".q.bin");
    ASSERT_EQ(q.size(), e.quantized.size() * 4);
    EXPECT_EQ(std::memcmp(q.data(), e.quantized.data(), q.size()), 0);
    EXPECT_EQ(Fnv1a64(e.quantized), hashes.back());
    auto pos = ReadBytes(dir + name + ".pos.bin");
    ASSERT_EQ(pos.size(), e.positions.size() * 4);
    std::vector<float> expected(e.positions.size());
    std::memcpy(expected.data(), pos.data(), pos.size());
    double worst = 0;
    for (size_t i = 0; i < expected.size(); ++i) worst = std::max(worst, double(std::fabs(expected[i] - e.positions[i])));
    EXPECT_LE(worst, e.position_tolerance);
    // Version 1.1 vectors: the decoded CONNECTIVITY triangle list (u32 little-endian).
    const std::string tfield = "\"trianglesHashFnv1a64\": \"";
    const size_t t = json.find(tfield);
    if (t != std::string::npos) {
      EXPECT_EQ(Fnv1a64(e.triangles), std::stoull(json.substr(t + tfield.size(), 16), nullptr, 16));
    }
  }
}

TEST(ConformanceVectors, TheHashDistinguishesOneChangedCoefficient) {
  std::vector<int32_t> a = {1, -2, 3, 0, 5};
  auto b = a;
  b[3] = 1;
  EXPECT_NE(Fnv1a64(a), Fnv1a64(b));
  EXPECT_EQ(Fnv1a64(std::vector<int32_t>{}), 0xcbf29ce484222325ull);
}
