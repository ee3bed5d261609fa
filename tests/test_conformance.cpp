// The conformance suite (conformance/README.md): morphpack-validate against its corpus.
//
// - every corpus case re-validated, its whole report compared with the expected one
//   (validatorVersion and validatedAt ignored; without the Khronos validator, its messages are
//   left out of both sides);
// - every rule of spec/README.md section 6 has a passing and a failing case;
// - the rules of the spec and the validator's code table are the same set, and CODES.md is
//   the table's current output;
// - a valid file altered at every byte of its section views, and cut at many lengths, always
//   gives an error and never crashes (the sanitizer build runs the same test under ASan).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <iterator>
#include <vector>
#include <cstring>
#include <iostream>
#include <fstream>
#include <map>
#include <cctype>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "validate.hpp"

using nlohmann::json;

namespace {

const std::string kDir = std::string(MORPHPACK_SOURCE_DIR) + "/conformance/";

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::string s = ReadText(path);
  return std::vector<uint8_t>(s.begin(), s.end());
}

json Manifest() {
  std::string text = ReadText(kDir + "corpus.json");
  if (text.empty()) return json();
  return json::parse(text);
}

bool NoKhronosRequested() {
  const char* e = std::getenv("MORPHPACK_CONFORMANCE_NO_KHRONOS");
  return e && std::string(e) == "1";
}

// A report reduced to what must match: no version or date; without Khronos, only the
// validator's own codes (and not the "Khronos skipped" note); counts recomputed.
json Normalize(json report, bool own_only) {
  report.erase("validatorVersion");
  report.erase("validatedAt");
  json& issues = report["issues"];
  json kept = json::array();
  for (const json& m : issues["messages"]) {
    std::string code = m.value("code", "");
    if (code == "KHRONOS_VALIDATOR_SKIPPED" || code == "KHRONOS_VALIDATOR_FAILED") continue;
    if (own_only && !mpvalidate::FindCode(code)) continue;
    kept.push_back(m);
  }
  int counts[4] = {0, 0, 0, 0};
  for (const json& m : kept) {
    int s = m.value("severity", 0);
    if (s >= 0 && s < 4) ++counts[s];
  }
  issues["messages"] = kept;
  issues["numErrors"] = counts[0];
  issues["numWarnings"] = counts[1];
  issues["numInfos"] = counts[2];
  issues["numHints"] = counts[3];
  return report;
}

bool HasKhronos(const mpvalidate::Report& r) {
  return !r.HasCode("KHRONOS_VALIDATOR_SKIPPED") && !r.HasCode("KHRONOS_VALIDATOR_FAILED");
}

}  // namespace

TEST(ConformanceCorpus, EveryCaseGivesItsExpectedReport) {
  json manifest = Manifest();
  ASSERT_TRUE(manifest.is_object()) << kDir << "corpus.json missing: run conformance/make_corpus.py";
  mpvalidate::Options options;
  options.khronos = !NoKhronosRequested();
  const bool expected_has_khronos = manifest.value("khronos", false);
  int compared = 0;
  for (const json& c : manifest["cases"]) {
    const std::string file = c["file"].get<std::string>();
    SCOPED_TRACE(file);
    mpvalidate::Report r = mpvalidate::ValidateFile(kDir + file, options);
    const bool own_only = !expected_has_khronos || !HasKhronos(r);
    json actual = Normalize(json::parse(mpvalidate::ReportToJson(r)), own_only);
    json expected = Normalize(json::parse(ReadText(kDir + c["report"].get<std::string>())), own_only);
    EXPECT_EQ(actual, expected) << "actual:\n" << actual.dump(2) << "\nexpected:\n" << expected.dump(2);
    ++compared;
  }
  EXPECT_GE(compared, 50);
}

TEST(ConformanceCorpus, EveryRuleHasAPassingAndAFailingCase) {
  json manifest = Manifest();
  ASSERT_TRUE(manifest.is_object());
  mpvalidate::Options options;
  options.khronos = false;
  std::map<std::string, int> passing, failing;
  for (const json& c : manifest["cases"]) {
    const std::string file = c["file"].get<std::string>();
    mpvalidate::Report r = mpvalidate::ValidateFile(kDir + file, options);
    if (c["valid"].get<bool>()) {
      EXPECT_EQ(r.Count(mpvalidate::kError), 0) << file;
      // A valid case passes a rule when the rule was checked against something in it.
      for (const auto& [rule, n] : r.checked)
        if (n > 0) ++passing[rule];
    } else {
      const std::string code = c["code"].get<std::string>();
      EXPECT_TRUE(r.HasCode(code)) << file << " does not report " << code;
      // Exactly the codes the case is meant to break, no other error of the extension.
      std::set<std::string> want = {code};
      for (const json& a : c["also"]) want.insert(a.get<std::string>());
      std::set<std::string> got;
      for (const auto& m : r.messages)
        if (m.severity == mpvalidate::kError) got.insert(m.code);
      EXPECT_EQ(got, want) << file;
      if (r.HasCode(code)) ++failing[code];
    }
  }
  // The coverage table of conformance/README.md.
  std::cout << "rule  code                            passing (valid cases checking it)  failing cases\n";
  for (const mpvalidate::CodeInfo& info : mpvalidate::Codes()) {
    if (!info.rule[0]) continue;
    std::printf("%-5s %-32s %3d %3d\n", info.rule, info.code, passing[info.rule], failing[info.code]);
  }
  for (const mpvalidate::CodeInfo& info : mpvalidate::Codes()) {
    if (!info.rule[0]) continue;
    EXPECT_GE(passing[info.rule], 1) << info.rule << " " << info.code << " has no passing case";
    EXPECT_GE(failing[info.code], 1) << info.rule << " " << info.code << " has no failing case";
  }
}

TEST(ConformanceCodes, SpecRulesAndValidatorCodesAreTheSameSet) {
  const std::string spec = ReadText(std::string(MORPHPACK_SOURCE_DIR) + "/spec/README.md");
  size_t begin = spec.find("\n## 6. Validity rules");
  size_t end = spec.find("\n## 7.", begin);
  ASSERT_NE(begin, std::string::npos);
  const std::string section = spec.substr(begin, end - begin);
  std::set<std::pair<std::string, std::string>> in_spec, in_validator;
  // The items "**Rn `CODE`**" (no std::regex: GCC 12 warns inside it under ASan -Werror).
  for (size_t at = section.find("**R"); at != std::string::npos; at = section.find("**R", at + 3)) {
    size_t p = at + 3, digits = p;
    while (p < section.size() && std::isdigit(static_cast<unsigned char>(section[p]))) ++p;
    if (p == digits || section.compare(p, 2, " `") != 0) continue;
    size_t code_begin = p + 2, code_end = section.find('`', code_begin);
    if (code_end == std::string::npos || section.compare(code_end, 3, "`**") != 0) continue;
    in_spec.insert({section.substr(at + 2, p - at - 2), section.substr(code_begin, code_end - code_begin)});
  }
  for (const mpvalidate::CodeInfo& info : mpvalidate::Codes())
    if (info.rule[0]) in_validator.insert({info.rule, info.code});
  EXPECT_EQ(in_spec.size(), 31u);
  EXPECT_EQ(in_spec, in_validator);
}

TEST(ConformanceCodes, CodesMdIsTheGeneratedTable) {
  EXPECT_EQ(ReadText(kDir + "CODES.md"), mpvalidate::CodesMarkdown())
      << "regenerate: morphpack-validate --list-codes > conformance/CODES.md";
}

namespace {

// The file offsets of the bytes of every section buffer view of a GLB written by pack.
std::vector<size_t> SectionByteOffsets(const std::vector<uint8_t>& glb) {
  uint32_t jlen;
  std::memcpy(&jlen, glb.data() + 12, 4);
  json j = json::parse(glb.begin() + 20, glb.begin() + 20 + jlen);
  const size_t bin = 20 + jlen + 8;
  std::vector<size_t> offsets;
  for (const json& mesh : j["meshes"]) {
    if (!mesh.contains("extensions")) continue;
    const json& s = mesh["extensions"]["EXT_morph_pca_compression"]["sections"];
    std::vector<int> views = {s["header"], s["basis"], s["grouping"], s["coarse"]};
    for (const json& l : s["levels"]) views.push_back(l);
    for (int v : views) {
      const json& bv = j["bufferViews"][size_t(v)];
      size_t o = bin + bv.value("byteOffset", size_t(0));
      for (size_t i = 0; i < bv["byteLength"].get<size_t>(); ++i) offsets.push_back(o + i);
    }
  }
  return offsets;
}

}  // namespace

TEST(ConformanceRobustness, EveryAlteredSectionByteGivesAnError) {
  const std::string name = "valid/blob-required-levels-2.glb";
  const std::vector<uint8_t> glb = ReadBytes(kDir + name);
  ASSERT_GT(glb.size(), 100u);
  mpvalidate::Options options;
  options.khronos = false;
  ASSERT_EQ(mpvalidate::ValidateBytes(glb, name, "", options).Count(mpvalidate::kError), 0);
  std::vector<size_t> offsets = SectionByteOffsets(glb);
  ASSERT_GE(offsets.size(), 200u);
  for (size_t o : offsets) {
    for (uint8_t x : {uint8_t(0x01), uint8_t(0xFF)}) {
      std::vector<uint8_t> v = glb;
      v[o] ^= x;
      mpvalidate::Report r = mpvalidate::ValidateBytes(v, name, "", options);
      EXPECT_GE(r.Count(mpvalidate::kError), 1) << "byte " << o << " ^ " << int(x);
    }
  }
}

TEST(ConformanceRobustness, EveryCutFileGivesAnError) {
  mpvalidate::Options options;
  options.khronos = false;
  for (const std::string name : {"valid/blob-required-levels-2.glb", "valid/multi-required-text.gltf"}) {
    const std::vector<uint8_t> file = ReadBytes(kDir + name);
    ASSERT_GT(file.size(), 100u) << name;
    size_t step = std::max<size_t>(1, file.size() / 250);
    int cuts = 0;
    for (size_t n = 0; n < file.size(); n += (n < 64 ? 1 : step)) {
      std::vector<uint8_t> v(file.begin(), file.begin() + long(n));
      mpvalidate::Report r = mpvalidate::ValidateBytes(v, name, "", options);
      EXPECT_GE(r.Count(mpvalidate::kError), 1) << name << " cut at " << n;
      ++cuts;
    }
    EXPECT_GE(cuts, 250) << name;
  }
}

// Spec section 12: a Draco primitive (R14) and a KHR_animation_pointer channel at the
// weights of a compressed mesh or of its node (R19), each added to a valid file.
TEST(ConformanceRules, DracoOnACompressedPrimitiveAndAnAnimationPointerAtItsWeightsAreErrors) {
  const std::string name = "valid/multi-required-text.gltf";
  const json base = json::parse(ReadText(kDir + name));
  mpvalidate::Options options;
  options.khronos = false;
  auto validate = [&](const json& j) {
    const std::string text = j.dump();
    return mpvalidate::ValidateBytes(std::vector<uint8_t>(text.begin(), text.end()), name, kDir + "valid", options);
  };
  ASSERT_EQ(validate(base).Count(mpvalidate::kError), 0);
  int mesh = -1, node = -1;
  for (size_t m = 0; m < base["meshes"].size() && mesh < 0; ++m)
    if (base["meshes"][m].contains("extensions")) mesh = int(m);
  ASSERT_GE(mesh, 0);
  for (size_t n = 0; n < base["nodes"].size() && node < 0; ++n)
    if (base["nodes"][n].value("mesh", -1) == mesh) node = int(n);
  ASSERT_GE(node, 0);
  {
    json j = base;
    j["meshes"][size_t(mesh)]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"] = {
        {"bufferView", 0}, {"attributes", {{"POSITION", 0}}}};
    mpvalidate::Report r = validate(j);
    EXPECT_TRUE(r.HasCode("TARGET_LAYOUT_INVALID"));
  }
  for (const std::string& pointer : {"/meshes/" + std::to_string(mesh) + "/weights",
                                    "/nodes/" + std::to_string(node) + "/weights/0"}) {
    json j = base;
    json channel = {{"sampler", 0},
                    {"target", {{"path", "pointer"}, {"extensions", {{"KHR_animation_pointer", {{"pointer", pointer}}}}}}}};
    j["animations"][0]["channels"].push_back(channel);
    mpvalidate::Report r = validate(j);
    EXPECT_TRUE(r.HasCode("WEIGHTS_CHANNEL_UNLISTED")) << pointer;
  }
  {
    // A pointer at something else (a node's translation) is no concern of the extension.
    json j = base;
    json channel = {{"sampler", 0},
                    {"target", {{"path", "pointer"},
                                {"extensions", {{"KHR_animation_pointer", {{"pointer", "/nodes/" + std::to_string(node) + "/translation"}}}}}}}};
    j["animations"][0]["channels"].push_back(channel);
    EXPECT_FALSE(validate(j).HasCode("WEIGHTS_CHANNEL_UNLISTED"));
  }
}

TEST(ConformanceRobustness, HostileJsonGivesAnErrorNotACrash) {
  mpvalidate::Options options;
  options.khronos = false;
  const std::vector<std::string> inputs = {
      "", "{", "null", "[]", std::string(200000, '['), "{\"meshes\":[{\"extensions\":{\"EXT_morph_pca_compression\":7}}]}",
      "{\"asset\":{\"version\":\"2.0\"},\"extensionsUsed\":[\"EXT_morph_pca_compression\"],\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0}}],"
      "\"extensions\":{\"EXT_morph_pca_compression\":{\"vertexCount\":4294967296,\"frameCount\":1e300,\"basisCount\":-1,"
      "\"levelCount\":1.5,\"sections\":{\"header\":0,\"basis\":0,\"grouping\":0,\"coarse\":0,\"levels\":[0]},\"primitives\":[{}],"
      "\"clips\":[{\"animation\":0,\"sampler\":0,\"firstFrame\":0,\"frameCount\":1}],\"quantizationStep\":1}}}],"
      "\"accessors\":[{\"count\":4000000000,\"componentType\":5126,\"type\":\"VEC3\"}],\"bufferViews\":[{\"buffer\":0,\"byteLength\":8}],"
      "\"buffers\":[{\"byteLength\":8,\"uri\":\"data:application/octet-stream;base64,AAAAAAAAAAA=\"}]}"};
  for (const std::string& s : inputs) {
    mpvalidate::Report r = mpvalidate::ValidateBytes(std::vector<uint8_t>(s.begin(), s.end()), "hostile.gltf", "", options);
    EXPECT_GE(r.Count(mpvalidate::kError), 1) << s.substr(0, 80);
  }
}

TEST(ConformanceRobustness, RandomJsonEditsNeverCrash) {
  // Bytes of the JSON of a .gltf (digits, brackets, quotes) replaced at random: the result may
  // be valid or not; the validator must finish without a crash (ASan build) or a throw.
  const std::string name = "valid/multi-required-text.gltf";
  const std::vector<uint8_t> file = ReadBytes(kDir + name);
  ASSERT_GT(file.size(), 1000u);
  mpvalidate::Options options;
  options.khronos = false;
  const char alphabet[] = "0123456789-.eE[]{}\",:ntf ";
  uint64_t state = 0x9E3779B97F4A7C15ull;
  auto next = [&]() {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
  };
  // Only the JSON before the data URI: the buffer's base64 is covered by the GLB tests.
  size_t json_end = std::string(file.begin(), file.end()).find("data:application");
  ASSERT_NE(json_end, std::string::npos);
  int with_errors = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<uint8_t> v = file;
    for (int e = 0; e < 1 + i % 3; ++e) v[next() % json_end] = uint8_t(alphabet[next() % (sizeof alphabet - 1)]);
    mpvalidate::Report r = mpvalidate::ValidateBytes(v, name, "", options);
    with_errors += r.Count(mpvalidate::kError) > 0;
  }
  EXPECT_GT(with_errors, 200);
}

// Inputs on which fuzz_gltf once found undefined behaviour in the validator (fuzz/README.md);
// the sanitizer build of CI turns any relapse into a failure.
TEST(ConformanceRobustness, FuzzFindingsOfTheGltfReaderReplay) {
  const std::string dir = std::string(MORPHPACK_SOURCE_DIR) + "/fuzz/regressions/fuzz_gltf";
  size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream f(entry.path(), std::ios::binary);
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    mpvalidate::Options options;
    options.khronos = false;
    mpvalidate::Report report = mpvalidate::ValidateBytes(bytes, entry.path().filename().string(), "", options);
    EXPECT_GE(report.Count(0), 1) << entry.path() << " is invalid and must be reported as such";
    ++count;
  }
  EXPECT_GE(count, 1u);
}
