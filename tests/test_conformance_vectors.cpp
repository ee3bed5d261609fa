// The decoder against the committed conformance vectors of conformance/vectors/ (spec A.13),
// data-driven from the folder and its two manifests (formats: conformance/README.md):
// - every valid vector: bit-exact quantized coefficients after every level prefix, the full
//   q array, positions within tolerance, the triangles after every prefix, the full-resolution
//   list and the dequantized basis (manifests/valid.json), and the decoder paths its manifest entry
//   claims, measured again from its bytes;
// - every invalid vector: the result code of manifests/invalid.json from mpk_decode_container and from
//   a section-by-section replay, which must stop at the stage, section and message recorded;
// - every numbered rule of spec/bitstream.md (A.x-y, and C-n of A.15.6) has an invalid vector
//   or a reason why no stream reaches it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "conformance/vectors.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;
using Json = nlohmann::ordered_json;

namespace {

const std::string kDir = std::string(MORPHPACK_SOURCE_DIR) + "/conformance/vectors/";

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

std::string ReadText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

Json ReadJson(const std::string& path) {
  const std::string text = ReadText(path);
  EXPECT_FALSE(text.empty()) << path;
  return Json::parse(text.empty() ? "{}" : text);
}

// The valid vectors: NAME.json beside NAME.mpk.
std::vector<std::string> VectorNames() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(kDir)) {
    if (e.path().extension() == ".json" && std::filesystem::exists(kDir + e.path().stem().string() + ".mpk")) {
      names.push_back(e.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> Hashes(const Json& a) {
  std::vector<std::string> h;
  for (const auto& x : a) h.push_back(x.get<std::string>());
  return h;
}

}  // namespace

TEST(ConformanceVectors, EveryVectorDecodesBitExactAtEveryLevelPrefix) {
  auto names = VectorNames();
  ASSERT_GE(names.size(), 40u) << "vectors missing from " << kDir;
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Json j = ReadJson(kDir + name + ".json");
    ASSERT_EQ(j["stream"], name + ".mpk");
    std::vector<uint64_t> hashes;
    for (const auto& h : j["quantizedHashFnv1a64"]) hashes.push_back(std::stoull(h.get<std::string>(), nullptr, 16));
    VectorExpectation e;
    Status st = ComputeExpectation(ReadBytes(kDir + name + ".mpk"), &e);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(e.vertex_count, j["vertexCount"].get<uint32_t>());
    EXPECT_EQ(e.frame_count, j["frameCount"].get<uint32_t>());
    EXPECT_EQ(e.basis_count, j["basisCount"].get<uint32_t>());
    EXPECT_EQ(e.level_count, j["levelCount"].get<uint32_t>());
    ASSERT_EQ(e.prefix_hashes.size(), e.level_count + 1);
    EXPECT_EQ(e.prefix_hashes, hashes);
    auto q = ReadBytes(kDir + j["quantized"].get<std::string>());
    ASSERT_EQ(q.size(), e.quantized.size() * 4);
    EXPECT_TRUE(q.empty() || std::memcmp(q.data(), e.quantized.data(), q.size()) == 0);
    EXPECT_EQ(Fnv1a64(e.quantized), hashes.back());
    auto pos = ReadBytes(kDir + j["positions"].get<std::string>());
    ASSERT_EQ(pos.size(), e.positions.size() * 4);
    std::vector<float> expected(e.positions.size());
    std::memcpy(expected.data(), pos.data(), pos.size());
    double worst = 0;
    for (size_t i = 0; i < expected.size(); ++i) worst = std::max(worst, double(std::fabs(expected[i] - e.positions[i])));
    EXPECT_LE(worst, j["positionTolerance"].get<double>());
    // The decoded full-resolution triangle list (u32 little-endian), where the JSON gives it.
    if (j.contains("trianglesHashFnv1a64")) {
      EXPECT_EQ(e.triangles.size() / 3, j["triangleCount"].get<size_t>());
      EXPECT_EQ(Hex64(Fnv1a64(e.triangles)), j["trianglesHashFnv1a64"].get<std::string>());
    }
  }
}

TEST(ConformanceVectors, TheManifestListsEveryVectorWithItsTrianglesAndMeasuredCoverage) {
  const Json m = ReadJson(kDir + "manifests/valid.json");
  std::set<std::string> listed;
  for (const auto& v : m["vectors"]) {
    const std::string name = v["name"];
    SCOPED_TRACE(name);
    listed.insert(name);
    const auto bytes = ReadBytes(kDir + name + ".mpk");
    ASSERT_FALSE(bytes.empty());
    VectorExtras x;
    Status st = ComputeExtras(bytes, &x);
    ASSERT_TRUE(st.ok()) << st.message;
    std::vector<std::string> mesh;
    std::vector<uint64_t> counts;
    for (size_t i = 0; i < x.mesh_hashes.size(); ++i) mesh.push_back(Hex64(x.mesh_hashes[i]));
    for (const auto& c : v["meshTriangleCounts"]) counts.push_back(c.get<uint64_t>());
    EXPECT_EQ(mesh, Hashes(v["meshTrianglesHashFnv1a64"]));
    EXPECT_EQ(x.mesh_triangle_counts, counts);
    EXPECT_EQ(Hex64(x.indices_hash), v["indicesHashFnv1a64"].get<std::string>());
    EXPECT_EQ(Hex64(x.basis_hash), v["basisHashFnv1a64"].get<std::string>());
    // After every LEVEL section the full-resolution list is what the decoder shows.
    EXPECT_EQ(mesh.back(), v["indicesHashFnv1a64"].get<std::string>());
    Json covers;
    st = AnalyzeCoverage(bytes, &covers);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(covers, v["covers"]) << covers.dump(1);
  }
  EXPECT_EQ(listed.size(), m["vectors"].size()) << "a vector is listed twice";
  for (const std::string& name : VectorNames()) EXPECT_TRUE(listed.count(name)) << name << " is not in manifests/valid.json";
}

// The decoder paths (of A.5 .. A.8, A.16) that the vector set must reach, checked on
// the measured coverage of manifests/valid.json (the test above ties it to the bytes), in each of
// the bitstream versions 1.0, 1.1 and 1.2.
TEST(ConformanceVectors, TheVectorsReachEveryDecoderPathInEveryVersion) {
  const Json m = ReadJson(kDir + "manifests/valid.json");
  for (const std::string version : {"1.0", "1.1", "1.2"}) {
    SCOPED_TRACE(version);
    std::set<std::string> reached;
    for (const auto& v : m["vectors"]) {
      const Json& c = v["covers"];
      if (c["version"] != version) continue;
      for (int o = 0; o < 3; ++o) {
        if (c["basisOrders"][size_t(o)].get<int>() > 0) reached.insert("basis order " + std::to_string(o));
      }
      for (const auto& a : c["levelAlphas"]) reached.insert("alpha " + std::to_string(a.get<int>()));
      for (const auto& d : c["removalDegrees"].items()) {
        const int deg = std::stoi(d.key());
        if (deg == 3) reached.insert("removal of degree 3");
        if (deg == 32) reached.insert("removal of degree 32");
        if (deg >= 7 && deg < 32) reached.insert("removal of degree 7 .. 31");
      }
      if (c["basisCount"] == 0) reached.insert("K = 0");
      if (c["stepSubnormal"].get<bool>()) reached.insert("subnormal HEADER step");
      if (c["basisStepsSubnormal"].get<int>() > 0) reached.insert("subnormal basis step");
      if (c["hubPredictors"].contains("delta")) reached.insert("hub without a gate (DELTA)");
      if (c["hubPredictors"].contains("parallelogram")) reached.insert("hub with parallelograms");
      if (c["degenerateTriangles"].get<int>() > 0) reached.insert("degenerate triangle");
      if (c["degenerateRootTriangles"].get<int>() > 0) reached.insert("degenerate root triangle");
      if (c["duplicateTriangles"].get<int>() > 0) reached.insert("duplicate triangle");
      if (c["nonManifoldEdges"].get<int>() > 0) reached.insert("non-manifold edge");
      if (c["isolatedCoarseVertices"].get<int>() > 0) reached.insert("isolated vertex");
      if (c["triangleCount"] == 1) reached.insert("single triangle");
      if (c["components"].get<int>() > 1) reached.insert("several components");
      if (c["coarsePredictors"]["firstFromPreviousRoot"].get<int>() > 0) reached.insert("FIRST from the previous root");
      if (c["coarsePredictors"]["maxParallelograms"].get<int>() > 1) reached.insert("several parallelograms");
      if (c["levelCount"] == 0) reached.insert("no level");
      if (c["levelCount"].get<int>() >= 5) reached.insert("five or more levels");
      if (c["maxAbsCoefficientResidual"].get<int>() >= 1024) reached.insert("coefficient residual >= 1024");
      if (c["maxAbsBasisResidual"].get<int>() >= 1024) reached.insert("basis residual >= 1024");
      if (c["energyClasses"].size() > 2) reached.insert("three or more energy classes");
    }
    for (const char* path :
         {"basis order 0", "basis order 1", "basis order 2", "alpha 0", "alpha 1", "alpha 2", "alpha 3", "alpha 4",
          "removal of degree 3", "removal of degree 32", "removal of degree 7 .. 31", "K = 0", "subnormal HEADER step",
          "subnormal basis step", "hub without a gate (DELTA)", "hub with parallelograms", "degenerate triangle",
          "degenerate root triangle", "duplicate triangle", "non-manifold edge", "isolated vertex", "single triangle",
          "several components", "FIRST from the previous root", "several parallelograms", "no level",
          "five or more levels", "coefficient residual >= 1024", "basis residual >= 1024",
          "three or more energy classes"}) {
      EXPECT_TRUE(reached.count(path)) << "no vector of version " << version << " reaches: " << path;
    }
  }
}

TEST(ConformanceVectors, EveryInvalidVectorIsRejectedWhereAndHowTheManifestSays) {
  const Json m = ReadJson(kDir + "manifests/invalid.json");
  ASSERT_GE(m["vectors"].size(), 90u);
  std::set<std::string> listed;
  for (const auto& v : m["vectors"]) {
    const std::string file = v["file"];
    SCOPED_TRACE(file);
    listed.insert(file);
    const auto bytes = ReadBytes(kDir + file);
    ASSERT_FALSE(bytes.empty());
    // The base is a valid vector of the set.
    EXPECT_TRUE(std::filesystem::exists(kDir + v["base"].get<std::string>()));
    const ReplayOutcome o = ReplayContainer(bytes);
    EXPECT_EQ(o.container_result, v["result"].get<int>()) << mpk_result_string(mpk_result(o.container_result));
    EXPECT_EQ(o.result, v["result"].get<int>());
    EXPECT_EQ(std::string(mpk_result_string(mpk_result(o.result))), v["resultName"].get<std::string>());
    static const std::map<int, std::string> kNames = {
        {MPK_ERROR_TRUNCATED, "MPK_ERROR_TRUNCATED"}, {MPK_ERROR_MAGIC, "MPK_ERROR_MAGIC"},
        {MPK_ERROR_VERSION, "MPK_ERROR_VERSION"},     {MPK_ERROR_CHECKSUM, "MPK_ERROR_CHECKSUM"},
        {MPK_ERROR_CORRUPT, "MPK_ERROR_CORRUPT"},     {MPK_ERROR_TOPOLOGY, "MPK_ERROR_TOPOLOGY"},
        {MPK_ERROR_LIMIT, "MPK_ERROR_LIMIT"},         {MPK_ERROR_TRAILING, "MPK_ERROR_TRAILING"},
        {MPK_ERROR_ORDER, "MPK_ERROR_ORDER"}};
    ASSERT_TRUE(kNames.count(o.result)) << o.result;
    EXPECT_EQ(v["code"].get<std::string>(), kNames.at(o.result));
    EXPECT_EQ(o.stage, v["stage"].get<std::string>());
    EXPECT_EQ(o.section, v.contains("section") ? v["section"].get<int>() : -1);
    // The decoder's messages do not name rule ids; the message recorded pins the check that
    // fired (the rule) for this decoder.
    EXPECT_EQ(o.message, v.contains("message") ? v["message"].get<std::string>() : std::string());
  }
  for (const auto& e : std::filesystem::directory_iterator(kDir + "invalid")) {
    EXPECT_TRUE(listed.count("invalid/" + e.path().filename().string())) << e.path() << " is not in manifests/invalid.json";
  }
}

// The rule ids the spec writes in bold: **A.<section>-<n>[a]** and **C-<n>**. Scanned by hand:
// GCC 12's <regex> trips -Werror=maybe-uninitialized in the sanitizer build.
static std::vector<std::string> BoldRuleIds(const std::string& text) {
  std::vector<std::string> ids;
  auto digits = [&](size_t& i) {
    const size_t start = i;
    while (i < text.size() && text[i] >= '0' && text[i] <= '9') i++;
    return i > start;
  };
  for (size_t at = text.find("**"); at != std::string::npos; at = text.find("**", at + 2)) {
    size_t i = at + 2;
    if (text.compare(i, 2, "A.") == 0) {
      i += 2;
      if (!digits(i) || i >= text.size() || text[i] != '-') continue;
      i++;
      if (!digits(i)) continue;
      if (i < text.size() && text[i] == 'a') i++;
    } else if (text.compare(i, 2, "C-") == 0) {
      i += 2;
      if (!digits(i)) continue;
    } else {
      continue;
    }
    if (text.compare(i, 2, "**") != 0) continue;
    ids.push_back(text.substr(at + 2, i - at - 2));
    at = i;  // the closing ** is not the next opening one
  }
  return ids;
}

TEST(ConformanceVectors, EveryRuleOfTheSpecHasAnInvalidVectorOrAReason) {
  const Json m = ReadJson(kDir + "manifests/invalid.json");
  std::set<std::string> covered;
  for (const auto& v : m["vectors"]) {
    covered.insert(v["rule"].get<std::string>());
    if (v.contains("connectivityRule")) covered.insert(v["connectivityRule"].get<std::string>());
  }
  for (const auto& u : m["unreachable"]) {
    const std::string rule = u["rule"];
    EXPECT_FALSE(u["why"].get<std::string>().empty());
    if (rule.find(' ') == std::string::npos) covered.insert(rule);  // the whole rule
  }
  size_t rules = 0;
  // spec/connectivity.md was merged into the bitstream appendix (A.15), C-n ids included.
  for (const char* doc : {"spec/bitstream.md"}) {
    const std::string text = ReadText(std::string(MORPHPACK_SOURCE_DIR) + "/" + doc);
    ASSERT_FALSE(text.empty()) << doc;
    for (const std::string& rule : BoldRuleIds(text)) {
      rules++;
      EXPECT_TRUE(covered.count(rule)) << doc << ": rule " << rule << " has no invalid vector";
    }
  }
  EXPECT_GE(rules, 60u) << "the rule ids were not found in the spec";
}

TEST(ConformanceVectors, TheHashDistinguishesOneChangedCoefficient) {
  std::vector<int32_t> a = {1, -2, 3, 0, 5};
  auto b = a;
  b[3] = 1;
  EXPECT_NE(Fnv1a64(a), Fnv1a64(b));
  EXPECT_EQ(Fnv1a64(std::vector<int32_t>{}), 0xcbf29ce484222325ull);
}
