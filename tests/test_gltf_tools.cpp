// The morphpack command-line tool, run as a program on real conversions:
// sample -> pack -> unpack round trips, every glTF of ../shared/data/gltf, and hostile input
// that must fail with a message, a non-zero exit and no output file. When the Khronos
// validator is installed (tools/node/node_modules/gltf-validator), outputs are validated too.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <set>
#include <string>
#include <vector>
#include <algorithm>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kTool = MORPHPACK_TOOL;
const std::string kData = MORPHPACK_SHARED_DATA;
const std::string kSource = MORPHPACK_SOURCE_DIR;

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

bool Exists(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0;
}

class GltfTools : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = (fs::temp_directory_path() / ("mp_gltf_" + std::to_string(getpid()) + "_" + info->name())).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string P(const std::string& name) const { return dir_ + "/" + name; }

  // Runs the tool with `args` (already quoted where needed); stdout and stderr captured.
  ToolRun Tool(const std::string& args) const {
    ToolRun r;
    std::string o = P(".stdout"), e = P(".stderr");
    std::string cmd = Quote(kTool) + " " + args + " >" + Quote(o) + " 2>" + Quote(e);
    int st = std::system(cmd.c_str());
    r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    r.out = ReadText(o);
    r.err = ReadText(e);
    return r;
  }
  json ToolJson(const std::string& args) const {
    ToolRun r = Tool(args + " --json");
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    json j = json::parse(r.out, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << r.out;
    return j;
  }
  // The Khronos validator's report, or null when it is not installed.
  json Validate(const std::string& file) const {
    std::string validator = kSource + "/tools/node/node_modules/gltf-validator/package.json";
    if (!Exists(validator) || std::system("command -v node >/dev/null 2>&1") != 0) return nullptr;
    std::string out = P(".validator.json");
    std::string cmd = "node " + Quote(kSource + "/tools/validate.js") + " " + Quote(file) + " >" + Quote(out) + " 2>/dev/null";
    int rc = std::system(cmd.c_str());
    (void)rc;
    json j = json::parse(ReadText(out), nullptr, false);
    return j.is_discarded() ? json(nullptr) : j;
  }
  // No errors and no warnings (infos are explained by the spec: UNSUPPORTED_EXTENSION,
  // UNUSED_OBJECT for the section buffer views).
  void ExpectValid(const std::string& file) const {
    json rep = Validate(file);
    if (rep.is_null()) {
      std::printf("[ skip validator ] gltf-validator not installed under %s/tools/node\n", kSource.c_str());
      return;
    }
    EXPECT_EQ(rep["issues"]["numErrors"], 0) << file << ": " << rep["issues"]["messages"].dump(1);
    EXPECT_EQ(rep["issues"]["numWarnings"], 0) << file << ": " << rep["issues"]["messages"].dump(1);
  }
  std::string dir_;
};

json GltfJson(const std::string& path) {
  std::string bytes = ReadText(path);
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    return json::parse(bytes.substr(20, len));
  }
  return json::parse(bytes);
}

// The model folders of ../shared/data/gltf and their main file.
std::string ModelPath(const std::string& name) {
  std::string p = kData + "/gltf/" + name + "/glTF/" + name + ".gltf";
  return Exists(p) ? p : "";
}

#define SKIP_IF_MISSING(path, what)                                                  \
  if ((path).empty() || !Exists(path)) {                                             \
    GTEST_SKIP() << "shared data absent: " << kData << "/gltf/" << (what) << " not found"; \
  }

}  // namespace

TEST_F(GltfTools, EveryCommandHasHelpAndExitsZero) {
  for (const char* cmd : {"pack", "unpack", "info", "eval", "sample"}) {
    ToolRun r = Tool(std::string(cmd) + " --help");
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("usage: morphpack"), std::string::npos) << cmd;
  }
  EXPECT_EQ(Tool("--help").exit_code, 0);
  EXPECT_EQ(Tool("frobnicate").exit_code, 2);
  EXPECT_EQ(Tool("pack --fallback --no-such-option x.glb -o y.glb").exit_code, 2);
}

// info checks the rules of spec section 6 through the validator's library: every valid corpus
// case passes, every case that breaks a rule fails with that rule's code in the message.
TEST_F(GltfTools, InfoReportsTheRuleOfEveryCorpusCase) {
  const json corpus = json::parse(ReadText(kSource + "/conformance/corpus.json"));
  int rules = 0;
  for (const json& c : corpus["cases"]) {
    const std::string file = kSource + "/conformance/" + c["file"].get<std::string>();
    const std::string rule = c.value("rule", "-");
    if (!c["valid"].get<bool>()) {
      if (rule.empty() || rule[0] != 'R') continue;  // unreadable files: the loader's own errors
      ToolRun r = Tool("info " + Quote(file));
      EXPECT_EQ(r.exit_code, 1) << file;
      EXPECT_NE(r.err.find(c["code"].get<std::string>() + " (" + rule + ")"), std::string::npos) << file << "\n" << r.err;
      rules++;
    } else {
      ToolRun r = Tool("info " + Quote(file));
      EXPECT_EQ(r.exit_code, 0) << file << "\n" << r.err;
    }
  }
  EXPECT_GE(rules, 60) << "too few rule cases found in the corpus";
}

TEST_F(GltfTools, SamplePackUnpackRoundTripWithinReportedError) {
  ASSERT_EQ(Tool("sample --frames 40 --resolution 16 -o " + Quote(P("s.glb"))).exit_code, 0);
  ExpectValid(P("s.glb"));
  json pack = ToolJson("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("p.glb")));
  ASSERT_EQ(pack["meshes"].size(), 1u);
  double kg = pack["meshes"][0]["kgError"];
  EXPECT_LE(kg, 0.1428 + 1e-9);
  ExpectValid(P("p.glb"));

  json info = ToolJson("info " + Quote(P("p.glb")));
  ASSERT_EQ(info["meshes"].size(), 1u);
  EXPECT_EQ(info["meshes"][0]["frames"], 40);
  EXPECT_GT(info["meshes"][0]["bytes"]["stream"].get<size_t>(), 0u);

  ASSERT_EQ(Tool("unpack " + Quote(P("p.glb")) + " -o " + Quote(P("u.glb"))).exit_code, 0);
  ExpectValid(P("u.glb"));
  json src = GltfJson(P("s.glb")), out = GltfJson(P("u.glb"));
  EXPECT_FALSE(out.contains("extensionsUsed"));
  ASSERT_EQ(out["meshes"].size(), 1u);
  const json& sp = src["meshes"][0]["primitives"][0];
  const json& op = out["meshes"][0]["primitives"][0];
  for (auto& kv : sp["attributes"].items()) {
    ASSERT_TRUE(op["attributes"].contains(kv.key())) << kv.key();
    EXPECT_EQ(out["accessors"][op["attributes"][kv.key()].get<int>()]["count"],
              src["accessors"][kv.value().get<int>()]["count"]);
  }
  EXPECT_EQ(out["animations"].size(), src["animations"].size());

  json ev = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("u.glb")));
  EXPECT_NEAR(ev["meshes"][0]["kgError"].get<double>(), kg, 1e-3);
  EXPECT_LE(ev["meshes"][0]["maxError"].get<double>(), pack["meshes"][0]["maxError"].get<double>() * 1.01 + 1e-7);
}

TEST_F(GltfTools, RequiredHasNoFallbackAndDecodesTheSame) {
  ASSERT_EQ(Tool("sample --frames 30 --resolution 12 -o " + Quote(P("s.glb"))).exit_code, 0);
  json fb = ToolJson("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("f.glb")));
  json rq = ToolJson("pack --quiet --required " + Quote(P("s.glb")) + " -o " + Quote(P("r.glb")));
  EXPECT_LT(rq["bytes"].get<size_t>(), fb["bytes"].get<size_t>());
  json j = GltfJson(P("r.glb"));
  ASSERT_TRUE(j.contains("extensionsRequired"));
  EXPECT_EQ(j["extensionsRequired"][0], "EXT_morph_pca_compression");
  ExpectValid(P("r.glb"));
  // With the input's vertex order kept, the required form holds the very stream of the
  // fallback form; by default it holds the stream of the renumbered mesh (spec A.15), a
  // different encode that meets the same target.
  json kq = ToolJson("pack --quiet --required --keep-vertex-order " + Quote(P("s.glb")) + " -o " + Quote(P("k.glb")));
  json a = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("k.glb")));
  json b = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("f.glb")));
  EXPECT_NEAR(a["meshes"][0]["kgError"].get<double>(), b["meshes"][0]["kgError"].get<double>(), 1e-6);
  json c = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("r.glb")));
  EXPECT_LE(c["meshes"][0]["kgError"].get<double>(), 0.1428 + 1e-6);
  EXPECT_NEAR(c["meshes"][0]["kgError"].get<double>(), rq["meshes"][0]["kgError"].get<double>(), 1e-3);
}

// spec 3.2 / A.15: --required puts the triangles into the stream (no index bytes in the
// file), reorders the vertices with every attribute, and eval lines the result up with the
// source; --keep-vertex-order keeps plain indices and the input order.
TEST_F(GltfTools, RequiredCarriesTheTrianglesInTheStream) {
  ASSERT_EQ(Tool("sample --frames 20 --resolution 12 -o " + Quote(P("s.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("src/"))).exit_code, 0);
  json rq = ToolJson("pack --quiet --required " + Quote(P("src")) + " -o " + Quote(P("r.glb")));
  json kp = ToolJson("pack --quiet --required --keep-vertex-order " + Quote(P("src")) + " -o " + Quote(P("k.glb")));
  json ir = ToolJson("info " + Quote(P("r.glb")));
  json ik = ToolJson("info " + Quote(P("k.glb")));
  EXPECT_EQ(ir["meshes"][0]["bytes"]["indices"], 0);
  EXPECT_GT(ir["meshes"][0]["bytes"]["connectivity"].get<size_t>(), 0u);
  EXPECT_EQ(ik["meshes"][0]["bytes"]["connectivity"], 0);
  EXPECT_GT(ik["meshes"][0]["bytes"]["indices"].get<size_t>(), ir["meshes"][0]["bytes"]["connectivity"].get<size_t>());
  EXPECT_LT(rq["bytes"].get<size_t>(), kp["bytes"].get<size_t>());
  json j = GltfJson(P("r.glb"));
  const json& ext = j["meshes"][0]["extensions"]["EXT_morph_pca_compression"];
  ASSERT_TRUE(ext["sections"].contains("connectivity"));
  const json& idx = j["accessors"][j["meshes"][0]["primitives"][0]["indices"].get<size_t>()];
  EXPECT_FALSE(idx.contains("bufferView"));
  EXPECT_FALSE(GltfJson(P("k.glb"))["meshes"][0]["extensions"]["EXT_morph_pca_compression"]["sections"].contains("connectivity"));
  ExpectValid(P("r.glb"));
  ExpectValid(P("k.glb"));
  // Same error either way, measured against the source frames in their own order.
  json er = ToolJson("eval " + Quote(P("src")) + " " + Quote(P("r.glb")));
  json ek = ToolJson("eval " + Quote(P("src")) + " " + Quote(P("k.glb")));
  EXPECT_EQ(er["meshes"][0]["vertexOrder"], "stream");
  EXPECT_EQ(ek["meshes"][0]["vertexOrder"], "same");
  EXPECT_NEAR(er["meshes"][0]["kgError"].get<double>(), rq["meshes"][0]["kgError"].get<double>(), 1e-3);
  EXPECT_LE(er["meshes"][0]["kgError"].get<double>(), 0.1428 + 1e-6);
  // Unpacked to standard glTF: plain indices again, valid, same result.
  ASSERT_EQ(Tool("unpack " + Quote(P("r.glb")) + " -o " + Quote(P("u.glb"))).exit_code, 0);
  ExpectValid(P("u.glb"));
  json eu = ToolJson("eval " + Quote(P("src")) + " " + Quote(P("u.glb")));
  EXPECT_NEAR(eu["meshes"][0]["kgError"].get<double>(), er["meshes"][0]["kgError"].get<double>(), 1e-6);
  // A degenerate face in every frame: left out of the stream's triangles (spec section 4);
  // eval still lines the vertices up.
  for (auto& e : fs::directory_iterator(P("src")))
    if (e.path().extension() == ".obj") {
      std::ofstream f(e.path(), std::ios::app);
      f << "f 1 1 2\n";
    }
  json dq = ToolJson("pack --quiet --required " + Quote(P("src")) + " -o " + Quote(P("d.glb")));
  json ed = ToolJson("eval " + Quote(P("src")) + " " + Quote(P("d.glb")));
  EXPECT_EQ(ed["meshes"][0]["vertexOrder"], "stream");
  EXPECT_NEAR(ed["meshes"][0]["kgError"].get<double>(), dq["meshes"][0]["kgError"].get<double>(), 1e-3);
}

// --fast-decode (spec A.16): a valid bitstream 1.2 file with no levels unless asked for,
// within its target, a few percent larger than the default, unpacking to standard glTF.
TEST_F(GltfTools, FastDecodeWritesAStaticTableStreamWithinTheTarget) {
  ASSERT_EQ(Tool("sample --frames 30 --resolution 12 -o " + Quote(P("s.glb"))).exit_code, 0);
  json d = ToolJson("pack --quiet --required " + Quote(P("s.glb")) + " -o " + Quote(P("d.glb")));
  json f = ToolJson("pack --quiet --required --fast-decode " + Quote(P("s.glb")) + " -o " + Quote(P("f.glb")));
  json l = ToolJson("pack --quiet --required --fast-decode --levels 2 " + Quote(P("s.glb")) + " -o " + Quote(P("l.glb")));
  ExpectValid(P("f.glb"));
  ExpectValid(P("l.glb"));
  EXPECT_EQ(f["meshes"][0]["levelCount"], 0);
  EXPECT_GT(l["meshes"][0]["levelCount"].get<int>(), 0);
  json info = ToolJson("info " + Quote(P("f.glb")));
  EXPECT_EQ(info["meshes"][0]["bitstreamVersion"], "1.2");
  EXPECT_EQ(info["meshes"][0]["staticTables"], true);
  EXPECT_EQ(ToolJson("info " + Quote(P("d.glb")))["meshes"][0]["staticTables"], false);
  EXPECT_LT(f["bytes"].get<double>(), 1.15 * d["bytes"].get<double>());
  for (const char* name : {"f.glb", "l.glb"}) {
    json e = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P(name)));
    EXPECT_LE(e["meshes"][0]["kgError"].get<double>(), 0.1428 + 1e-6) << name;
  }
  ASSERT_EQ(Tool("unpack " + Quote(P("f.glb")) + " -o " + Quote(P("u.glb"))).exit_code, 0);
  ExpectValid(P("u.glb"));
  json eu = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("u.glb")));
  json ef = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("f.glb")));
  EXPECT_NEAR(eu["meshes"][0]["kgError"].get<double>(), ef["meshes"][0]["kgError"].get<double>(), 1e-6);
}

// --max-targets N (spec section 2: the decoded form has 3K + 3 targets per primitive): the
// search stays at K <= (N - 3) / 3 and still meets the target; a cap the best stream fits in
// changes nothing; a cap no stream fits in is an error naming it, with nothing written.
TEST_F(GltfTools, MaxTargetsCapsTheDecodedTargetCount) {
  ASSERT_EQ(Tool("sample --shape sheet --frames 40 --resolution 16 -o " + Quote(P("s.glb"))).exit_code, 0);
  json free = ToolJson("pack --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("free.glb")));
  const uint32_t k0 = free["meshes"][0]["basisCount"];
  ASSERT_GE(k0, 2u) << "the sample needs a basis large enough to cap";
  auto targets = [&](const std::string& file) {
    return GltfJson(P(file))["meshes"][0]["primitives"][0]["targets"].size();
  };
  EXPECT_EQ(targets("free.glb"), 3 * k0 + 3);

  // Capped below the free choice, down to where the target can no longer be met: each cap
  // either gives K within it (one target of slack: K = floor((N - 3) / 3)), the target met,
  // 3K + 3 targets, or fails naming the cap and writes nothing.
  bool capped_ok = false;
  for (uint32_t k1 = k0 - 1; k1 >= 1; --k1) {
    const std::string n1 = std::to_string(3 * k1 + 4);
    const std::string out = "cap" + std::to_string(k1) + ".glb";
    ToolRun r = Tool("pack --quiet --json --max-targets " + n1 + " " + Quote(P("s.glb")) + " -o " + Quote(P(out)));
    if (r.exit_code != 0) {
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_NE(r.err.find("--max-targets " + n1), std::string::npos) << r.err;
      EXPECT_FALSE(Exists(P(out)));
      break;
    }
    capped_ok = true;
    json capped = json::parse(r.out);
    const uint32_t kc = capped["meshes"][0]["basisCount"];
    EXPECT_LE(kc, k1);
    EXPECT_EQ(targets(out), 3 * kc + 3);
    json ec = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P(out)));
    EXPECT_LE(ec["meshes"][0]["kgError"].get<double>(), 0.1428 + 1e-6);
    ExpectValid(P(out));
  }
  EXPECT_TRUE(capped_ok) << "no cap below K = " << k0 << " met the target on the sample";

  // A cap the free choice fits in exactly: the same file, byte for byte.
  json same = ToolJson("pack --quiet --max-targets " + std::to_string(3 * k0 + 3) + " " + Quote(P("s.glb")) +
                       " -o " + Quote(P("same.glb")));
  EXPECT_EQ(same["meshes"][0]["basisCount"], k0);
  EXPECT_EQ(ReadText(P("same.glb")), ReadText(P("free.glb")));

  // No K <= 1 meets KG 0.001: exit 1, the cap named, no output.
  ToolRun r = Tool("pack --quiet --max-targets 6 --target-kg 0.001 " + Quote(P("s.glb")) + " -o " + Quote(P("no.glb")));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("--max-targets 6"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("no.glb")));

  // Usage errors: fewer than the 6 targets of K = 1, not a number, a fixed basis over the cap.
  for (const std::string& bad : {std::string("--max-targets 5"), std::string("--max-targets many"),
                                 std::string("--max-targets -1"), std::string("--basis 3 --max-targets 11")}) {
    ToolRun u = Tool("pack --quiet " + bad + " " + Quote(P("s.glb")) + " -o " + Quote(P("u.glb")));
    EXPECT_EQ(u.exit_code, 2) << bad << "\n" << u.err;
    EXPECT_NE(u.err.find("--max-targets"), std::string::npos) << bad << "\n" << u.err;
    EXPECT_FALSE(Exists(P("u.glb"))) << bad;
  }
  json fixed = ToolJson("pack --quiet --basis 3 --max-targets 12 " + Quote(P("s.glb")) + " -o " + Quote(P("f.glb")));
  EXPECT_EQ(fixed["meshes"][0]["basisCount"], 3);
}

TEST_F(GltfTools, UnpackToObjFramesKeepsVertexOrder) {
  ASSERT_EQ(Tool("sample --frames 12 --resolution 10 -o " + Quote(P("s.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("p.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("p.glb")) + " -o " + Quote(P("frames/"))).exit_code, 0);
  size_t n = 0;
  for (auto& e : fs::directory_iterator(P("frames"))) n += e.path().extension() == ".obj";
  EXPECT_EQ(n, 12u);
  json ev = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(P("frames")));
  EXPECT_LT(ev["meshes"][0]["kgError"].get<double>(), 0.2);
}

TEST_F(GltfTools, UnpackLevelByLevelRefines) {
  ASSERT_EQ(Tool("sample --frames 10 --resolution 8 -o " + Quote(P("s.glb"))).exit_code, 0);
  json pack = ToolJson("pack --quiet --required --levels 2 " + Quote(P("s.glb")) + " -o " + Quote(P("p.glb")));
  uint32_t n = pack["meshes"][0]["levelCount"];
  double previous = 1e9;
  for (uint32_t level = 0; level <= n; ++level) {
    std::string out = P("u" + std::to_string(level) + ".glb");
    ASSERT_EQ(Tool("unpack --level " + std::to_string(level) + " " + Quote(P("p.glb")) + " -o " + Quote(out)).exit_code, 0);
    ExpectValid(out);
    double kg = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(out))["meshes"][0]["kgError"];
    EXPECT_LE(kg, previous + 1e-9) << "level " << level;
    previous = kg;
  }
  EXPECT_NEAR(previous, pack["meshes"][0]["kgError"].get<double>(), 1e-3);
}

TEST_F(GltfTools, ExtrasAndUnknownExtensionsPassThrough) {
  ASSERT_EQ(Tool("sample --frames 6 --resolution 6 -o " + Quote(P("s.gltf"))).exit_code, 0);
  json d = json::parse(ReadText(P("s.gltf")));
  d["extras"] = {{"pipeline", "test"}, {"n", 3}};
  d["meshes"][0]["extras"] = {{"targetNames", json::array({"a"})}, {"keep", true}};
  d["nodes"][0]["extensions"]["VENDOR_thing"] = {{"value", 42}};
  d["extensionsUsed"] = json::array({"VENDOR_thing"});
  d["materials"] = json::array({{{"name", "m"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}}}}});
  d["meshes"][0]["primitives"][0]["material"] = 0;
  WriteText(P("s.gltf"), d.dump());
  ASSERT_EQ(Tool("pack --fallback --quiet " + Quote(P("s.gltf")) + " -o " + Quote(P("p.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("p.glb")) + " -o " + Quote(P("u.gltf"))).exit_code, 0);
  for (const char* f : {"p.glb", "u.gltf"}) {
    json o = GltfJson(P(f));
    EXPECT_EQ(o["extras"]["pipeline"], "test") << f;
    EXPECT_EQ(o["nodes"][0]["extensions"]["VENDOR_thing"]["value"], 42) << f;
    EXPECT_EQ(o["meshes"][0]["extras"]["keep"], true) << f;
    // targetNames named the source targets, which the decoded form replaces.
    EXPECT_FALSE(o["meshes"][0]["extras"].contains("targetNames")) << f;
    EXPECT_EQ(o["materials"][0]["name"], "m") << f;
    EXPECT_EQ(o["meshes"][0]["primitives"][0]["material"], 0) << f;
    bool vendor = false;
    for (auto& e : o["extensionsUsed"]) vendor |= e == "VENDOR_thing";
    EXPECT_TRUE(vendor) << f;
  }
}

TEST_F(GltfTools, PackListOfFrameFiles) {
  std::string dog = kData + "/small-off/dog_mesh";
  SKIP_IF_MISSING(dog, "../small-off/dog_mesh");
  std::vector<std::string> files;
  for (auto& e : fs::directory_iterator(dog))
    if (e.path().extension() == ".off") files.push_back(e.path().string());
  ASSERT_GE(files.size(), 4u);
  std::sort(files.begin(), files.end());
  std::string args;
  for (size_t i = 0; i < 4; ++i) args += " " + Quote(files[i]);
  json pack = ToolJson("pack --fallback --quiet" + args + " -o " + Quote(P("dog.glb")));
  EXPECT_EQ(pack["meshes"][0]["frames"], 4);
}

TEST_F(GltfTools, PackFrameFolder) {
  std::string dance = kData + "/small-off/dance_mesh";
  SKIP_IF_MISSING(dance, "../small-off/dance_mesh");
  json pack = ToolJson("pack --quiet --required " + Quote(dance) + " -o " + Quote(P("d.glb")));
  EXPECT_EQ(pack["meshes"][0]["frames"], 11);
  ExpectValid(P("d.glb"));
  json ev = ToolJson("eval " + Quote(dance) + " " + Quote(P("d.glb")));
  EXPECT_NEAR(ev["meshes"][0]["kgError"].get<double>(), pack["meshes"][0]["kgError"].get<double>(), 1e-3);
}

// Issue 3's rate target: chickenCrossing, frames 0:350, --target-kg 0.1428, the whole .glb
// (JSON included) at most the paper's 1.2455 bpfv, and eval against the frames confirms KG.
TEST_F(GltfTools, ChickenCrossingWholeFileWithinPaperRate) {
  std::string archive = kData + "/chickenCrossing.tar.xz";
  if (!Exists(archive)) GTEST_SKIP() << "shared data absent: " << archive << " not found";
  ASSERT_EQ(std::system(("tar -xJf " + Quote(archive) + " -C " + Quote(dir_)).c_str()), 0);
  std::string frames = P("chickenCrossing");
  json pack = ToolJson("pack --quiet --required --frames 0:350 --target-kg 0.1428 " + Quote(frames) + " -o " + Quote(P("c.glb")));
  double fv = 350.0 * 3030.0;
  size_t bytes = pack["bytes"];
  std::printf("chickenCrossing 0:350: %zu bytes, %.4f bpfv (whole .glb), KG %.4f\n", bytes, 8.0 * bytes / fv,
              pack["meshes"][0]["kgError"].get<double>());
  EXPECT_LE(8.0 * bytes / fv, 1.2455);
  json ev = ToolJson("eval --frames 0:350 " + Quote(frames) + " " + Quote(P("c.glb")));
  EXPECT_LE(ev["meshes"][0]["kgError"].get<double>(), 0.1428 + 1e-6);
  ExpectValid(P("c.glb"));
}

TEST_F(GltfTools, PackEveryModelOfTheSharedData) {
  std::string root = kData + "/gltf";
  if (!Exists(root)) GTEST_SKIP() << "shared data absent: " << root << " not found";
  int packed = 0;
  for (auto& e : fs::directory_iterator(root)) {
    for (auto& f : fs::recursive_directory_iterator(e.path())) {
      if (f.path().extension() != ".gltf" && f.path().extension() != ".glb") continue;
      std::string name = e.path().filename().string();
      std::string out = P(name + ".glb"), unp = P(name + ".unpacked.glb");
      ToolRun r = Tool("pack --fallback --quiet " + Quote(f.path().string()) + " -o " + Quote(out));
      ASSERT_EQ(r.exit_code, 0) << f.path() << "\n" << r.err;
      ExpectValid(out);
      r = Tool("info " + Quote(out));  // checks every rule of spec section 6
      EXPECT_EQ(r.exit_code, 0) << out << "\n" << r.err;
      r = Tool("unpack " + Quote(out) + " -o " + Quote(unp));
      ASSERT_EQ(r.exit_code, 0) << out << "\n" << r.err;
      ExpectValid(unp);
      json in = GltfJson(f.path().string()), o = GltfJson(unp);
      ASSERT_EQ(o["meshes"].size(), in["meshes"].size()) << name;
      for (size_t m = 0; m < in["meshes"].size(); ++m)
        EXPECT_EQ(o["meshes"][m]["primitives"].size(), in["meshes"][m]["primitives"].size()) << name;
      EXPECT_EQ(o.value("animations", json::array()).size(), in.value("animations", json::array()).size()) << name;
      EXPECT_EQ(o.value("materials", json::array()).size(), in.value("materials", json::array()).size()) << name;
      EXPECT_EQ(o.value("images", json::array()).size(), in.value("images", json::array()).size()) << name;
      ++packed;
    }
  }
  EXPECT_GE(packed, 1);
}

// ---------------------------------------------------------------------------------------------
// The decoded form's bounds (spec section 2.1): the box an engine derives from
// accessor min/max by three.js's computeBounds rule (base POSITION box grown per axis by the
// largest |min|, |max| over the targets) against the box of the positions the file plays.

namespace {

struct GltfFile {
  json doc;
  std::vector<std::string> buffers;
};

GltfFile LoadGltfFile(const std::string& path) {
  GltfFile g;
  std::string bytes = ReadText(path);
  std::string bin;
  if (bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0) {
    uint32_t len = 0, blen = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    g.doc = json::parse(bytes.substr(20, len));
    if (bytes.size() >= 28 + size_t(len)) {
      std::memcpy(&blen, bytes.data() + 20 + len, 4);
      bin = bytes.substr(28 + len, blen);
    }
  } else {
    g.doc = json::parse(bytes);
  }
  const std::string dir = fs::path(path).parent_path().string();
  for (const json& b : g.doc.value("buffers", json::array()))
    g.buffers.push_back(b.contains("uri") ? ReadText(dir + "/" + b["uri"].get<std::string>()) : bin);
  return g;
}

// Float accessor data (tightly packed or strided), empty when it has no bufferView.
std::vector<float> Floats(const GltfFile& g, int index) {
  const json& a = g.doc["accessors"][size_t(index)];
  if (!a.contains("bufferView")) return {};
  const json& bv = g.doc["bufferViews"][a["bufferView"].get<size_t>()];
  const size_t n = a["type"] == "SCALAR" ? 1 : a["type"] == "VEC3" ? 3 : 0;
  EXPECT_EQ(a["componentType"], 5126);
  const size_t stride = bv.value("byteStride", size_t(4 * n));
  const size_t off = bv.value("byteOffset", size_t(0)) + a.value("byteOffset", size_t(0));
  const std::string& buf = g.buffers[bv["buffer"].get<size_t>()];
  std::vector<float> out(a["count"].get<size_t>() * n);
  for (size_t i = 0; i < a["count"].get<size_t>(); ++i) std::memcpy(&out[i * n], buf.data() + off + i * stride, 4 * n);
  return out;
}

struct AxisBounds {
  size_t mesh = 0, primitive = 0, primitives = 1;  // primitives: of its mesh
  double derived_lo[3], derived_hi[3], lo[3], hi[3];
  double magnitude = 0;
  std::vector<double> animated_box;  // the extension's animatedMin, animatedMax when given
};

// Per primitive of every mesh with targets and accessor data: the derived box and the box of
// base + sum w_t target_t at the rest weights and at every keyframe of every weights sampler
// that drives the mesh (LINEAR interpolation stays within them).
std::vector<AxisBounds> MeasureBounds(const std::string& path) {
  GltfFile g = LoadGltfFile(path);
  std::vector<AxisBounds> out;
  const json& doc = g.doc;
  for (size_t mi = 0; mi < doc.value("meshes", json::array()).size(); ++mi) {
    const json& mesh = doc["meshes"][mi];
    const size_t nt = mesh["primitives"][0].value("targets", json::array()).size();
    if (nt == 0) continue;
    std::vector<std::vector<float>> weights;
    std::vector<float> rest(nt, 0.0f);
    if (mesh.contains("weights"))
      for (size_t t = 0; t < nt; ++t) rest[t] = mesh["weights"][t].get<float>();
    weights.push_back(rest);
    for (const json& an : doc.value("animations", json::array()))
      for (const json& ch : an["channels"]) {
        if (ch["target"].value("path", "") != "weights") continue;
        const json& node = doc["nodes"][ch["target"]["node"].get<size_t>()];
        if (node.value("mesh", -1) != int(mi)) continue;
        std::vector<float> w = Floats(g, an["samplers"][ch["sampler"].get<size_t>()]["output"].get<int>());
        for (size_t f = 0; f + nt <= w.size(); f += nt) weights.emplace_back(w.begin() + long(f), w.begin() + long(f + nt));
      }
    for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
      const json& prim = mesh["primitives"][pi];
      AxisBounds b;
      b.mesh = mi;
      b.primitive = pi;
      b.primitives = mesh["primitives"].size();
      if (mesh.contains("extensions") && mesh["extensions"].contains("EXT_morph_pca_compression")) {
        const json& pe = mesh["extensions"]["EXT_morph_pca_compression"]["primitives"][pi];
        if (pe.contains("animatedMin"))
          for (const char* k : {"animatedMin", "animatedMax"})
            for (int a = 0; a < 3; ++a) b.animated_box.push_back(pe[k][a].get<double>());
      }
      const json& pa = doc["accessors"][prim["attributes"]["POSITION"].get<size_t>()];
      std::vector<float> base = Floats(g, prim["attributes"]["POSITION"].get<int>());
      std::vector<std::vector<float>> targets;
      double grow[3] = {0, 0, 0};
      for (const json& t : prim["targets"]) {
        const json& ta = doc["accessors"][t["POSITION"].get<size_t>()];
        for (int a = 0; a < 3; ++a)
          grow[a] = std::max({grow[a], std::fabs(ta["min"][a].get<double>()), std::fabs(ta["max"][a].get<double>())});
        targets.push_back(Floats(g, t["POSITION"].get<int>()));
      }
      for (int a = 0; a < 3; ++a) {
        b.derived_lo[a] = pa["min"][a].get<double>() - grow[a];
        b.derived_hi[a] = pa["max"][a].get<double>() + grow[a];
        b.lo[a] = INFINITY;
        b.hi[a] = -INFINITY;
      }
      EXPECT_FALSE(base.empty()) << path << ": the base POSITION has no data";
      const size_t n = base.size() / 3;
      for (const std::vector<float>& w : weights)
        for (size_t i = 0; i < n; ++i)
          for (int a = 0; a < 3; ++a) {
            float p = base[i * 3 + a];  // float32, target after target, as a CPU morph
            for (size_t t = 0; t < nt; ++t) p += w[t] * targets[t][i * 3 + a];
            b.lo[a] = std::min(b.lo[a], double(p));
            b.hi[a] = std::max(b.hi[a], double(p));
            b.magnitude = std::max(b.magnitude, std::fabs(double(p)));
          }
      out.push_back(b);
    }
  }
  return out;
}

// Contains, and at most twice as large per axis (an axis that does not move at all may be
// up to four position tolerances of spec section 10 wide). In a mesh of several primitives the
// weights and so the mean targets are shared (spec 2.1): there the union of the primitives'
// boxes is held to twice, each primitive to containment, and the extension's per-primitive
// animated box (when given) to the primitive's own motion.
void ExpectHonestBounds(const std::string& path, const std::string& what) {
  std::vector<AxisBounds> bounds = MeasureBounds(path);
  ASSERT_FALSE(bounds.empty()) << what << ": no primitive with targets";
  auto check_ratio = [&](const double* dlo, const double* dhi, const double* lo, const double* hi, double tol,
                         const std::string& which) {
    for (int a = 0; a < 3; ++a) {
      const double size = hi[a] - lo[a], derived = dhi[a] - dlo[a];
      EXPECT_LE(derived, std::max(2.0 * size, 4.0 * tol)) << what << " " << which << " axis " << a
                                                          << ": derived " << derived << ", animated " << size;
    }
  };
  for (size_t i = 0; i < bounds.size(); ++i) {
    const AxisBounds& b = bounds[i];
    const std::string which = "mesh " + std::to_string(b.mesh) + " primitive " + std::to_string(b.primitive);
    const double tol = std::ldexp(1.0, -16) * (1.0 + b.magnitude);
    for (int a = 0; a < 3; ++a) {
      // The float32 evaluation may step past the f64 decoded positions by a rounding.
      EXPECT_LE(b.derived_lo[a], b.lo[a] + 1e-3 * tol) << what << " " << which << " axis " << a;
      EXPECT_GE(b.derived_hi[a], b.hi[a] - 1e-3 * tol) << what << " " << which << " axis " << a;
      if (!b.animated_box.empty()) {
        EXPECT_NEAR(b.animated_box[size_t(a)], b.lo[a], tol) << what << " " << which << " animatedMin " << a;
        EXPECT_NEAR(b.animated_box[size_t(a) + 3], b.hi[a], tol) << what << " " << which << " animatedMax " << a;
      }
    }
    if (b.primitives == 1) check_ratio(b.derived_lo, b.derived_hi, b.lo, b.hi, tol, which);
  }
  for (size_t i = 0; i < bounds.size(); ++i) {
    if (bounds[i].primitives == 1 || bounds[i].primitive != 0) continue;
    double dlo[3], dhi[3], lo[3], hi[3], magnitude = 0;
    for (int a = 0; a < 3; ++a) dlo[a] = lo[a] = INFINITY, dhi[a] = hi[a] = -INFINITY;
    for (size_t k = i; k < bounds.size() && bounds[k].mesh == bounds[i].mesh; ++k) {
      magnitude = std::max(magnitude, bounds[k].magnitude);
      for (int a = 0; a < 3; ++a) {
        dlo[a] = std::min(dlo[a], bounds[k].derived_lo[a]);
        dhi[a] = std::max(dhi[a], bounds[k].derived_hi[a]);
        lo[a] = std::min(lo[a], bounds[k].lo[a]);
        hi[a] = std::max(hi[a], bounds[k].hi[a]);
      }
    }
    check_ratio(dlo, dhi, lo, hi, std::ldexp(1.0, -16) * (1.0 + magnitude),
                "mesh " + std::to_string(bounds[i].mesh) + " (union of its primitives)");
  }
}

}  // namespace

TEST_F(GltfTools, DecodedFormBoundsAreHonestOnGeneratedSamples) {
  for (const char* shape : {"blob", "sheet", "components", "nonmanifold"}) {
    const std::string s = P(std::string(shape) + ".glb"), fb = P(std::string(shape) + "-fb.glb"),
                      un = P(std::string(shape) + "-un.glb"), rq = P(std::string(shape) + "-rq.glb");
    ASSERT_EQ(Tool(std::string("sample --shape ") + shape + " --frames 12 --resolution 6 -o " + Quote(s)).exit_code, 0);
    // The source itself (one target per frame, weights 0/1) is honest already; the packed
    // fallback and the unpacked file must stay so.
    ToolRun r = Tool("pack --quiet --fallback --levels 2 " + Quote(s) + " -o " + Quote(fb));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectHonestBounds(fb, std::string(shape) + " fallback");
    ExpectValid(fb);
    ASSERT_EQ(Tool("pack --quiet --required " + Quote(s) + " -o " + Quote(rq)).exit_code, 0);
    r = Tool("unpack " + Quote(rq) + " -o " + Quote(un));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectHonestBounds(un, std::string(shape) + " unpacked");
    ExpectValid(un);
    // The required form has no data, but the same min/max rule (R29: info checks it).
    EXPECT_EQ(Tool("info " + Quote(rq)).exit_code, 0);
  }
}

// Every shared model and sequence (sequences cut to their first 20 frames to keep the test
// short; spec/rationale.md section 7 has the whole sequences), packed with the fallback and unpacked.
TEST_F(GltfTools, DecodedFormBoundsAreHonestOnTheSharedData) {
  if (!Exists(kData)) GTEST_SKIP() << "shared data absent: " << kData << " not found";
  std::vector<std::pair<std::string, std::string>> inputs;  // name, pack input and options
  for (const char* m : {"AnimatedMorphCube", "AnimatedMorphSphere", "MorphStressTest", "SimpleMorph"})
    if (!ModelPath(m).empty()) inputs.push_back({m, Quote(ModelPath(m))});
  if (Exists(kData + "/gltf/MorphStressTest-blender-reexport/MorphStressTest.gltf"))
    inputs.push_back({"MorphStressTest-blender", Quote(kData + "/gltf/MorphStressTest-blender-reexport/MorphStressTest.gltf")});
  for (const char* s : {"dance_mesh", "dog_mesh", "handstand_mesh"})
    if (Exists(kData + "/small-off/" + s)) inputs.push_back({s, Quote(kData + "/small-off/" + s)});
  for (const char* s : {"chickenCrossing", "horse-gallop", "pcow", "pdance", "samba", "vellum_drape"}) {
    const std::string archive = kData + "/" + s + ".tar.xz";
    if (!Exists(archive)) continue;
    ASSERT_EQ(std::system(("tar -xJf " + Quote(archive) + " -C " + Quote(dir_)).c_str()), 0);
    inputs.push_back({s, Quote(P(s)) + " --frames 0:20"});
  }
  if (inputs.empty()) GTEST_SKIP() << "shared data absent: no model or sequence under " << kData;
  for (const auto& in : inputs) {
    const std::string fb = P(in.first + "-fb.glb"), un = P(in.first + "-un.glb");
    ToolRun r = Tool("pack --quiet --fallback " + in.second + " -o " + Quote(fb));
    ASSERT_EQ(r.exit_code, 0) << in.first << "\n" << r.err;
    ExpectHonestBounds(fb, in.first + " fallback");
    ExpectValid(fb);
    r = Tool("unpack " + Quote(fb) + " -o " + Quote(un));
    ASSERT_EQ(r.exit_code, 0) << in.first << "\n" << r.err;
    ExpectHonestBounds(un, in.first + " unpacked");
    ExpectValid(un);
    fs::remove(fb);
    fs::remove(un);
  }
}

// Spec 8.3: sections in stream order after everything else the first display needs, the
// LEVEL sections after every COARSE, the fallback data last and marked; a loader with the
// extension needs only the bytes before the marker.
TEST_F(GltfTools, FallbackDataLastAndMarked) {
  const std::string s = P("s.glb"), fb = P("fb.gltf"), rq = P("rq.glb");
  ASSERT_EQ(Tool("sample --frames 10 --resolution 6 -o " + Quote(s)).exit_code, 0);
  ASSERT_EQ(Tool("pack --quiet --fallback --levels 2 " + Quote(s) + " -o " + Quote(fb)).exit_code, 0);
  json j = GltfJson(fb);
  ASSERT_TRUE(j["buffers"][0].contains("extensions")) << j["buffers"].dump();
  const size_t marker = j["buffers"][0]["extensions"]["EXT_morph_pca_compression"]["fallbackByteOffset"];
  const json& e = j["meshes"][0]["extensions"]["EXT_morph_pca_compression"];
  const json& views = j["bufferViews"];
  auto begin = [&](size_t v) { return views[v].value("byteOffset", size_t(0)); };
  auto end = [&](size_t v) { return begin(v) + views[v]["byteLength"].get<size_t>(); };
  std::vector<size_t> stream = {e["sections"]["header"], e["sections"]["basis"], e["sections"]["grouping"],
                                e["sections"]["coarse"]};
  for (const json& l : e["sections"]["levels"]) stream.push_back(l.get<size_t>());
  ASSERT_EQ(stream.size(), 6u);
  for (size_t i = 1; i < stream.size(); ++i) EXPECT_LE(end(stream[i - 1]), begin(stream[i])) << i;
  EXPECT_LE(end(stream.back()), marker);
  // Every view that is not a decoded-form accessor's lies before the marker (and before the
  // HEADER); every decoded-form accessor's at or after it.
  std::set<size_t> decoded;
  const json& prim = j["meshes"][0]["primitives"][0];
  decoded.insert(prim["attributes"]["POSITION"].get<size_t>());
  for (const json& t : prim["targets"]) decoded.insert(t["POSITION"].get<size_t>());
  decoded.insert(j["animations"][0]["samplers"][0]["output"].get<size_t>());
  for (size_t a = 0; a < j["accessors"].size(); ++a) {
    if (!j["accessors"][a].contains("bufferView")) continue;
    const size_t v = j["accessors"][a]["bufferView"];
    if (decoded.count(a)) EXPECT_GE(begin(v), marker) << "accessor " << a;
    else EXPECT_LE(end(v), begin(stream[0])) << "accessor " << a;
  }
  EXPECT_LT(marker, j["buffers"][0]["byteLength"].get<size_t>());
  // The bytes before the marker decode the whole stream: cut the .bin there, drop the
  // fallback, and unpack from what is left.
  GltfFile g = LoadGltfFile(fb);
  std::string prefix = g.buffers[0].substr(0, marker);
  json cut = j;
  cut["buffers"][0]["byteLength"] = marker;
  cut["buffers"][0]["uri"] = "cut.bin";
  cut["buffers"][0].erase("extensions");
  cut["extensionsRequired"] = json::array({"EXT_morph_pca_compression"});
  for (size_t a : decoded) cut["accessors"][a].erase("bufferView");
  WriteText(P("cut.bin"), prefix);
  // Views past the marker would point outside the cut buffer: make them empty.
  for (size_t v = 0; v < views.size(); ++v)
    if (end(v) > marker) cut["bufferViews"][v] = {{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 4}};
  WriteText(P("cut.gltf"), cut.dump());
  ToolRun r = Tool("unpack " + Quote(P("cut.gltf")) + " -o " + Quote(P("from-prefix.glb")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = Tool("unpack " + Quote(fb) + " -o " + Quote(P("from-whole.glb")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ToolRun ev = Tool("eval " + Quote(P("from-whole.glb")) + " " + Quote(P("from-prefix.glb")) + " --json");
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  EXPECT_EQ(json::parse(ev.out)["meshes"][0]["maxError"].get<double>(), 0.0) << ev.out;
  // The required form has no fallback data and no marker.
  ASSERT_EQ(Tool("pack --quiet " + Quote(s) + " --required -o " + Quote(rq)).exit_code, 0);
  EXPECT_FALSE(GltfJson(rq)["buffers"][0].contains("extensions"));
}

// Files of the earlier form (no decodedForm: integer targets) still unpack and pass info;
// the unpacked result has the new scaling and honest bounds.
TEST_F(GltfTools, EarlierFormStillDecodes) {
  const std::string s = P("s.glb"), old = P("old.glb"), un = P("un.glb"), fresh = P("fresh.glb");
  ASSERT_EQ(Tool("sample --frames 10 --resolution 6 -o " + Quote(s)).exit_code, 0);
  ASSERT_EQ(Tool("pack --quiet --fallback --legacy-form " + Quote(s) + " -o " + Quote(old)).exit_code, 0);
  json e = GltfJson(old)["meshes"][0]["extensions"]["EXT_morph_pca_compression"];
  EXPECT_FALSE(e.contains("decodedForm"));
  EXPECT_FALSE(e.contains("streamFeatures"));
  EXPECT_EQ(Tool("info " + Quote(old)).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(old) + " -o " + Quote(un)).exit_code, 0);
  ExpectHonestBounds(un, "unpacked earlier form");
  ASSERT_EQ(Tool("pack --quiet --fallback " + Quote(s) + " -o " + Quote(fresh)).exit_code, 0);
  ToolRun ev = Tool("eval " + Quote(un) + " " + Quote(fresh) + " --json");
  ASSERT_EQ(ev.exit_code, 0) << ev.err;
  // The same stream: the two decoded forms play the same positions up to float32 rounding.
  EXPECT_LT(json::parse(ev.out)["meshes"][0]["maxError"].get<double>(), 1e-5) << ev.out;
}

TEST_F(GltfTools, AnimatedMorphSphereKeeps1876VerticesAndWelds482) {
  std::string in = ModelPath("AnimatedMorphSphere");
  SKIP_IF_MISSING(in, "AnimatedMorphSphere");
  json pack = ToolJson("pack --fallback --quiet " + Quote(in) + " -o " + Quote(P("s.glb")));
  EXPECT_EQ(pack["meshes"][0]["gltfVertices"], 1876);
  EXPECT_EQ(pack["meshes"][0]["weldedVertices"], 482);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("u.glb"))).exit_code, 0);
  json o = GltfJson(P("u.glb"));
  const json& p = o["meshes"][0]["primitives"][0];
  for (const char* attr : {"POSITION", "NORMAL", "TANGENT"}) {
    ASSERT_TRUE(p["attributes"].contains(attr)) << attr;
    EXPECT_EQ(o["accessors"][p["attributes"][attr].get<int>()]["count"], 1876) << attr;
  }
  json ev = ToolJson("eval " + Quote(in) + " " + Quote(P("u.glb")));
  EXPECT_EQ(ev["meshes"][0]["vertices"], 1876);
  // The target holds where eval measures it, over the 1876 glTF vertices, because the
  // encoder weighs each welded vertex by the glTF vertices it stands for (spec A.12.8); pack
  // reports that same figure.
  EXPECT_LE(ev["meshes"][0]["kgError"].get<double>(), 0.1428);
  EXPECT_NEAR(ev["meshes"][0]["kgError"].get<double>(), pack["meshes"][0]["kgError"].get<double>(), 1e-6);
}

TEST_F(GltfTools, MorphStressTestKeepsTwoPrimitivesAndThreeClips) {
  std::string in = ModelPath("MorphStressTest");
  SKIP_IF_MISSING(in, "MorphStressTest");
  json pack = ToolJson("pack --fallback --quiet " + Quote(in) + " -o " + Quote(P("m.glb")));
  EXPECT_EQ(pack["meshes"][0]["primitives"], 2);
  EXPECT_EQ(pack["meshes"][0]["clips"], 3);
  json info = ToolJson("info " + Quote(P("m.glb")));
  EXPECT_EQ(info["meshes"][0]["clips"].size(), 3u);
  ASSERT_EQ(Tool("unpack " + Quote(P("m.glb")) + " -o " + Quote(P("u.gltf"))).exit_code, 0);
  EXPECT_TRUE(Exists(P("u.bin")));
  json o = GltfJson(P("u.gltf"));
  EXPECT_EQ(o["meshes"][0]["primitives"].size(), 2u);
  EXPECT_EQ(o["animations"].size(), 3u);
  EXPECT_EQ(o["materials"].size(), GltfJson(in)["materials"].size());
  json ev = ToolJson("eval " + Quote(in) + " " + Quote(P("u.gltf")));
  EXPECT_LT(ev["meshes"][0]["kgError"].get<double>(), 0.2);
}

// ---------------------------------------------------------------------------------------------
// Hostile input: non-zero exit, a message naming the problem, no output file.

class GltfToolsHostile : public GltfTools {
 protected:
  // A small valid .gltf + .bin to corrupt: the generated sample (a vertex cache).
  void MakeSample() {
    ASSERT_EQ(Tool("sample --frames 6 --resolution 6 -o " + Quote(P("in.gltf"))).exit_code, 0);
    doc_ = json::parse(ReadText(P("in.gltf")));
    bin_ = ReadText(P("in.bin"));
  }
  void Save(json doc, const std::string& bin) {
    if (doc["buffers"][0]["uri"] == "in.bin") doc["buffers"][0]["uri"] = "bad.bin";
    WriteText(P("bad.gltf"), doc.dump());
    WriteText(P("bad.bin"), bin);
  }
  // Every command that reads the file fails cleanly and writes nothing.
  void ExpectRejected(const std::string& input, const std::string& needle) {
    ToolRun r = Tool("pack --fallback --quiet " + Quote(input) + " -o " + Quote(P("out.glb")));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << "message: " << r.err;
    EXPECT_FALSE(Exists(P("out.glb")));
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    r = Tool("eval " + Quote(input) + " " + Quote(input));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    // info reads no geometry of a file without the extension: it must only not crash.
    r = Tool("info " + Quote(input));
    EXPECT_LT(r.exit_code, 128) << "crashed: " << r.err;
  }
  json doc_;
  std::string bin_;
};

TEST_F(GltfToolsHostile, TruncatedGlb) {
  ASSERT_EQ(Tool("sample --frames 6 --resolution 6 -o " + Quote(P("s.glb"))).exit_code, 0);
  std::string bytes = ReadText(P("s.glb"));
  for (size_t cut : {size_t(0), size_t(11), size_t(40), bytes.size() / 2, bytes.size() - 1}) {
    WriteText(P("t.glb"), bytes.substr(0, cut));
    ToolRun r = Tool("pack --fallback --quiet " + Quote(P("t.glb")) + " -o " + Quote(P("out.glb")));
    EXPECT_EQ(r.exit_code, 1) << "cut " << cut << ": " << r.err;
    EXPECT_NE(r.err.find("t.glb"), std::string::npos) << r.err;
    EXPECT_FALSE(Exists(P("out.glb")));
  }
}

TEST_F(GltfToolsHostile, WrongAccessorCount) {
  MakeSample();
  json d = doc_;
  int target = d["meshes"][0]["primitives"][0]["targets"][2]["POSITION"];
  d["accessors"][target]["count"] = d["accessors"][target]["count"].get<int>() - 1;
  Save(d, bin_);
  ExpectRejected(P("bad.gltf"), "targets[2].POSITION");
}

TEST_F(GltfToolsHostile, AccessorCountBeyondItsBufferView) {
  MakeSample();
  json d = doc_;
  int pos = d["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  d["accessors"][pos]["count"] = d["accessors"][pos]["count"].get<int>() * 4;
  Save(d, bin_);
  ToolRun r = Tool("pack --fallback --quiet " + Quote(P("bad.gltf")) + " -o " + Quote(P("out.glb")));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_FALSE(Exists(P("out.glb")));
}

TEST_F(GltfToolsHostile, NaNPosition) {
  MakeSample();
  int pos = doc_["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
  int view = doc_["accessors"][pos]["bufferView"];
  size_t off = doc_["bufferViews"][view].value("byteOffset", 0) + doc_["accessors"][pos].value("byteOffset", 0) + 12 * 3;
  std::string bin = bin_;
  float nan = std::nanf("");
  std::memcpy(&bin[off], &nan, 4);
  Save(doc_, bin);
  ExpectRejected(P("bad.gltf"), "not finite");
}

TEST_F(GltfToolsHostile, MissingBufferFile) {
  MakeSample();
  json d = doc_;
  d["buffers"][0]["uri"] = "does-not-exist.bin";
  Save(d, bin_);
  ExpectRejected(P("bad.gltf"), "does-not-exist.bin");
}

TEST_F(GltfToolsHostile, IndexOutOfRange) {
  MakeSample();
  int idx = doc_["meshes"][0]["primitives"][0]["indices"];
  int view = doc_["accessors"][idx]["bufferView"];
  int ct = doc_["accessors"][idx]["componentType"];
  size_t off = doc_["bufferViews"][view].value("byteOffset", 0) + doc_["accessors"][idx].value("byteOffset", 0) + (ct == 5123 ? 2 : 4) * 7;
  std::string bin = bin_;
  if (ct == 5123) {
    uint16_t v = 65000;
    std::memcpy(&bin[off], &v, 2);
  } else {
    uint32_t v = 4000000000u;
    std::memcpy(&bin[off], &v, 4);
  }
  Save(doc_, bin);
  ExpectRejected(P("bad.gltf"), "out of range");
}

TEST_F(GltfToolsHostile, InfoChecksTheFallbackAgainstTheStream) {
  ASSERT_EQ(Tool("sample --frames 8 --resolution 6 -o " + Quote(P("s.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("p.gltf"))).exit_code, 0);
  ASSERT_EQ(Tool("info " + Quote(P("p.gltf"))).exit_code, 0);
  json d = json::parse(ReadText(P("p.gltf")));
  std::string bin = ReadText(P("p.bin"));
  int acc = d["meshes"][0]["primitives"][0]["targets"][0]["POSITION"];
  size_t off = d["bufferViews"][d["accessors"][acc]["bufferView"].get<int>()].value("byteOffset", 0);
  float v;
  std::memcpy(&v, &bin[off], 4);
  v += 1.0f;
  std::memcpy(&bin[off], &v, 4);
  WriteText(P("p.bin"), bin);
  ToolRun r = Tool("info " + Quote(P("p.gltf")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("FALLBACK_MISMATCH"), std::string::npos) << r.err;
  d["extensionsUsed"] = json::array();
  WriteText(P("p.gltf"), d.dump());
  r = Tool("info " + Quote(P("p.gltf")));
  EXPECT_NE(r.err.find("EXT_NOT_DECLARED"), std::string::npos) << r.err;
}

TEST_F(GltfToolsHostile, RefusesToOverwriteTheInput) {
  ASSERT_EQ(Tool("sample --frames 4 --resolution 6 -o " + Quote(P("s.glb"))).exit_code, 0);
  std::string before = ReadText(P("s.glb"));
  ToolRun r = Tool("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("s.glb")));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(ReadText(P("s.glb")), before);
}

TEST_F(GltfToolsHostile, CorruptStreamIsRejectedByUnpack) {
  ASSERT_EQ(Tool("sample --frames 10 --resolution 8 -o " + Quote(P("s.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("pack --quiet --required " + Quote(P("s.glb")) + " -o " + Quote(P("p.gltf"))).exit_code, 0);
  json d = json::parse(ReadText(P("p.gltf")));
  std::string bin = ReadText(P("p.bin"));
  int coarse = d["meshes"][0]["extensions"]["EXT_morph_pca_compression"]["sections"]["coarse"];
  size_t off = d["bufferViews"][coarse].value("byteOffset", 0);
  size_t len = d["bufferViews"][coarse]["byteLength"];
  for (size_t i = 0; i < len; i += 7) bin[off + i] = char(bin[off + i] ^ 0x5a);
  d["buffers"][0]["uri"] = "bad.bin";
  WriteText(P("bad.gltf"), d.dump());
  WriteText(P("bad.bin"), bin);
  ToolRun r = Tool("unpack " + Quote(P("bad.gltf")) + " -o " + Quote(P("u.glb")));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("STREAM_INVALID"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("u.glb")));
  // A wrong vertexCount is caught before the stream is decoded.
  d["meshes"][0]["extensions"]["EXT_morph_pca_compression"]["vertexCount"] = 3;
  d["buffers"][0]["uri"] = "p.bin";
  WriteText(P("bad2.gltf"), d.dump());
  r = Tool("info " + Quote(P("bad2.gltf")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("HEADER_MISMATCH"), std::string::npos) << r.err;
}

// The bad-input contract of README.md ("Bad input"), case by case: what each command does on
// files it cannot use. Errors exit 1 (2 for usage) with a message naming the file and the
// field, and leave no output; inputs the codec can use as they are (duplicate, degenerate or
// non-manifold triangles, one frame) pack; meshes it cannot use pass through with a warning.
class BadInputContract : public GltfTools {
 protected:
  void WriteObjFrames(const std::string& dir, const std::vector<std::string>& frames) const {
    fs::create_directories(P(dir));
    for (size_t f = 0; f < frames.size(); ++f) WriteText(P(dir + "/" + std::to_string(f) + ".obj"), frames[f]);
  }
  // An error: status 1, the message names `needle`, no output file, no temporary left.
  void ExpectError(const std::string& args, const std::string& needle) const {
    ToolRun r = Tool(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    EXPECT_FALSE(Exists(P("out.glb"))) << args;
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
};

TEST_F(BadInputContract, MissingUnreadableAndUnwritablePaths) {
  const std::string missing = Quote(P("missing.glb"));
  ExpectError("pack --fallback " + missing + " -o " + Quote(P("out.glb")), "missing.glb: no such file");
  ExpectError("unpack " + missing + " -o " + Quote(P("out.glb")), "missing.glb: no such file");
  ExpectError("eval " + missing + " " + missing, "missing.glb: no such file");
  ToolRun r = Tool("info " + missing);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("missing.glb"), std::string::npos) << r.err;
  fs::create_directories(P("folder.glb"));
  ExpectError("pack --fallback " + Quote(P("folder.glb")) + " -o " + Quote(P("out.glb")), "not a regular file");
  ASSERT_EQ(Tool("sample --frames 4 --resolution 6 -o " + Quote(P("s.glb"))).exit_code, 0);
  ExpectError("pack --fallback --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("no-such-dir/out.glb")), "no-such-dir");
  EXPECT_FALSE(Exists(P("no-such-dir")));
}

TEST_F(BadInputContract, FramesTheCodecCannotUseAreErrorsNamingFileAndLine) {
  const std::string tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  WriteObjFrames("zero", {"# no vertices\n", "# no vertices\n"});
  ExpectError("pack --fallback --quiet " + Quote(P("zero")) + " -o " + Quote(P("out.glb")), "0.obj: file has no vertices");
  WriteObjFrames("inf", {tet, "v 0 0 0\nv 1 0 inf\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"});
  ExpectError("pack --fallback --quiet " + Quote(P("inf")) + " -o " + Quote(P("out.glb")), "1.obj:2: coordinate is infinite");
  WriteObjFrames("nan", {tet, "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"});
  ExpectError("pack --fallback --quiet " + Quote(P("nan")) + " -o " + Quote(P("out.glb")), "1.obj:3");
  WriteObjFrames("faces", {tet, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"});
  ExpectError("pack --fallback --quiet " + Quote(P("faces")) + " -o " + Quote(P("out.glb")), "1.obj");
  WriteObjFrames("quad2", {tet, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"});
  ExpectError("pack --fallback --quiet " + Quote(P("quad2")) + " -o " + Quote(P("out.glb")), "1.obj:4");
}

TEST_F(BadInputContract, AwkwardButUsableMeshesPack) {
  // Duplicate and degenerate triangles, a non-manifold edge, a single frame: all usable.
  std::vector<std::string> frames;
  for (int f = 0; f < 3; ++f) {
    frames.push_back("v 0 0 0\nv 1 0 " + std::to_string(0.1 * f) +
                     "\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 3 2\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 1 2\nf 1 2 5\n");
  }
  WriteObjFrames("odd", frames);
  ToolRun r = Tool("pack --fallback --quiet " + Quote(P("odd")) + " -o " + Quote(P("odd.glb")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectValid(P("odd.glb"));
  r = Tool("eval " + Quote(P("odd")) + " " + Quote(P("odd.glb")) + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  WriteObjFrames("single", {frames[0]});
  r = Tool("pack --fallback --quiet " + Quote(P("single")) + " -o " + Quote(P("single.glb")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ExpectValid(P("single.glb"));
}

TEST_F(BadInputContract, MeshesWithoutMorphAnimationOrTrianglesPassThroughWithAWarning) {
  ASSERT_EQ(Tool("sample --frames 4 --resolution 6 -o " + Quote(P("s.glb"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("s.gltf"))).exit_code, 0);
  json d = json::parse(ReadText(P("s.gltf")));
  json lines = d;
  lines["meshes"][0]["primitives"][0]["mode"] = 1;
  WriteText(P("lines.gltf"), lines.dump());
  ToolRun r = Tool("pack --fallback --quiet " + Quote(P("lines.gltf")) + " -o " + Quote(P("lines.glb")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("primitives[0]: mode 1 is not TRIANGLES"), std::string::npos) << r.err;
  EXPECT_FALSE(GltfJson(P("lines.glb")).contains("extensionsUsed"));
  json still = d;
  still["animations"] = json::array();
  WriteText(P("still.gltf"), still.dump());
  r = Tool("pack --fallback --quiet " + Quote(P("still.gltf")) + " -o " + Quote(P("still.glb")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no mesh with morph-target animation"), std::string::npos) << r.err;
  ExpectValid(P("still.glb"));
}

// ---------------------------------------------------------------------------------------------
// Point caches: pack MESH CACHE, unpack -o OUT.pc2|OUT.mdd

namespace {

// A static glTF (one mesh, one primitive, a material, no targets) of frame 0 of OBJ `obj`,
// with its buffer in NAME.bin beside it.
void WriteStaticGltf(const std::string& obj, const std::string& gltf) {
  std::vector<float> p;
  std::vector<uint32_t> t;
  std::ifstream in(obj);
  std::string tag;
  while (in >> tag) {
    if (tag == "v") {
      float x, y, z;
      in >> x >> y >> z;
      p.insert(p.end(), {x, y, z});
    } else if (tag == "f") {
      for (int k = 0; k < 3; ++k) {
        std::string v;
        in >> v;
        t.push_back(uint32_t(std::stoul(v)) - 1);
      }
    } else {
      std::getline(in, tag);
    }
  }
  std::string bin(reinterpret_cast<const char*>(p.data()), p.size() * 4);
  bin.append(reinterpret_cast<const char*>(t.data()), t.size() * 4);
  const std::string bin_name = fs::path(gltf).stem().string() + ".bin";
  WriteText((fs::path(gltf).parent_path() / bin_name).string(), bin);
  std::vector<float> lo(3, 1e30f), hi(3, -1e30f);
  for (size_t i = 0; i < p.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], p[i]);
    hi[i % 3] = std::max(hi[i % 3], p[i]);
  }
  json j = {{"asset", {{"version", "2.0"}}},
            {"buffers", {{{"uri", bin_name}, {"byteLength", bin.size()}}}},
            {"bufferViews", {{{"buffer", 0}, {"byteLength", p.size() * 4}},
                             {{"buffer", 0}, {"byteOffset", p.size() * 4}, {"byteLength", t.size() * 4}}}},
            {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", p.size() / 3}, {"type", "VEC3"},
                            {"min", lo}, {"max", hi}},
                           {{"bufferView", 1}, {"componentType", 5125}, {"count", t.size()}, {"type", "SCALAR"}}}},
            {"materials", {{{"name", "keep-me"}}}},
            {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}}},
            {"nodes", {{{"mesh", 0}}}},
            {"scenes", {{{"nodes", {0}}}}},
            {"scene", 0}};
  WriteText(gltf, j.dump());
}

}  // namespace

TEST_F(GltfTools, PackReadsAnObjRestMeshWithAPointCacheAndUnpackWritesOne) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("s.glb")) + " --frames 12").exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("frames/"))).exit_code, 0);
  for (const char* ext : {"pc2", "mdd"}) {
    const std::string cache = P(std::string("s.") + ext), packed = P(std::string("p-") + ext + ".glb");
    ToolRun u = Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(cache));
    ASSERT_EQ(u.exit_code, 0) << u.err;
    ToolRun r = Tool("pack --fallback " + Quote(P("frames/frame0000.obj")) + " " + Quote(cache) + " -o " + Quote(packed) +
                     " --target-kg 0.3 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    json e = ToolJson("eval " + Quote(P("s.glb")) + " " + Quote(packed));
    EXPECT_LE(e["meshes"][0]["kgError"].get<double>(), 0.3) << e.dump();
    EXPECT_EQ(GltfJson(packed)["animations"].size(), 1u);
    // And back out as a cache of the same shape.
    const std::string back = P(std::string("back.") + ext);
    ASSERT_EQ(Tool("unpack " + Quote(packed) + " -o " + Quote(back)).exit_code, 0);
    EXPECT_EQ(fs::file_size(back), fs::file_size(cache)) << ext;
  }
}

TEST_F(GltfTools, PackAnimatesAStaticGltfWithAPointCacheKeepingItsMaterial) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("s.glb")) + " --frames 10").exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("frames/"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("s.mdd"))).exit_code, 0);
  WriteStaticGltf(P("frames/frame0000.obj"), P("rest.gltf"));
  ToolRun r = Tool("pack --fallback " + Quote(P("rest.gltf")) + " " + Quote(P("s.mdd")) + " -o " + Quote(P("p.glb")) +
                   " --target-kg 0.3 --frames 2:9 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  json j = GltfJson(P("p.glb"));
  EXPECT_EQ(j["materials"][0]["name"], "keep-me");
  EXPECT_EQ(j["meshes"][0]["extensions"]["EXT_morph_pca_compression"]["frameCount"], 7);
  ExpectValid(P("p.glb"));
  // A cache of another vertex count names both counts; nothing is written.
  ASSERT_EQ(Tool("sample -o " + Quote(P("small.glb")) + " --frames 4 --resolution 3").exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("small.glb")) + " -o " + Quote(P("small.pc2"))).exit_code, 0);
  r = Tool("pack --fallback " + Quote(P("rest.gltf")) + " " + Quote(P("small.pc2")) + " -o " + Quote(P("q.glb")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("rest.gltf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("point cache's point count"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("q.glb")));
}

TEST_F(GltfTools, ABrokenPointCacheIsAnErrorNamingTheFieldAndWritesNothing) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("s.glb")) + " --frames 6").exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("frames/"))).exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("s.glb")) + " -o " + Quote(P("s.pc2"))).exit_code, 0);
  std::string bytes = ReadText(P("s.pc2"));
  WriteText(P("cut.pc2"), bytes.substr(0, bytes.size() - 5));
  ToolRun r = Tool("pack --fallback " + Quote(P("frames/frame0000.obj")) + " " + Quote(P("cut.pc2")) + " -o " + Quote(P("o.glb")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("cut.pc2: PC2 header"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("o.glb")));
  r = Tool("pack --fallback " + Quote(P("s.pc2")) + " -o " + Quote(P("o.glb")));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("rest mesh first"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("o.glb")));
}

// ---------------------------------------------------------------------------------------------
// Batches: pack IN... -o DIR/ [-j N]

TEST_F(GltfTools, ABatchPacksTheGoodFilesNamesTheBrokenOnesAndExitsNonZero) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("a.glb")) + " --frames 8").exit_code, 0);
  ASSERT_EQ(Tool("sample -o " + Quote(P("b.gltf")) + " --frames 6 --shape sheet").exit_code, 0);
  ASSERT_EQ(Tool("unpack " + Quote(P("a.glb")) + " -o " + Quote(P("frames/"))).exit_code, 0);
  const std::string glb = ReadText(P("a.glb"));
  WriteText(P("cut.glb"), glb.substr(0, glb.size() / 2));
  WriteText(P("garbage.gltf"), "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [{\"primitives\": [{\"attributes\": {\"POSITION\": 7}}]}]");
  const std::string inputs = Quote(P("a.glb")) + " " + Quote(P("cut.glb")) + " " + Quote(P("b.gltf")) + " " +
                             Quote(P("missing.glb")) + " " + Quote(P("frames")) + " " + Quote(P("garbage.gltf"));
  ToolRun r = Tool("pack --fallback " + inputs + " -o " + Quote(P("out/")) + " -j 2 --target-kg 0.5 --json");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  json s = json::parse(r.out);
  ASSERT_EQ(s["files"].size(), 6u);
  EXPECT_EQ(s["packed"], 3);
  EXPECT_EQ(s["failed"], 3);
  std::set<std::string> bad;
  for (const auto& f : s["files"]) {
    const std::string in = f["input"];
    if (f["ok"].get<bool>()) {
      EXPECT_TRUE(Exists(f["output"].get<std::string>())) << in;
      EXPECT_GT(f["meshes"][0]["basisCount"].get<int>(), 0) << in;
      EXPECT_LE(f["meshes"][0]["kgError"].get<double>(), 0.5) << in;
    } else {
      bad.insert(fs::path(in).filename().string());
      EXPECT_NE(f["error"].get<std::string>().find(fs::path(in).filename().string()), std::string::npos) << f.dump();
    }
  }
  EXPECT_EQ(bad, (std::set<std::string>{"cut.glb", "missing.glb", "garbage.gltf"}));
  // One progress line per file, the broken ones named.
  for (const char* name : {"cut.glb", "missing.glb", "garbage.gltf", "a.glb", "b.gltf", "frames"})
    EXPECT_NE(r.err.find(name), std::string::npos) << name << "\n" << r.err;
  // Nothing partial: exactly the three outputs.
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(P("out"))) written.insert(e.path().filename().string());
  EXPECT_EQ(written, (std::set<std::string>{"a.glb", "b.glb", "frames.glb"}));
  ExpectValid(P("out/b.glb"));
}

TEST_F(GltfTools, ABatchRefusesTwoInputsThatWouldWriteOneOutput) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("a.glb")) + " --frames 4").exit_code, 0);
  fs::create_directories(P("x"));
  fs::copy_file(P("a.glb"), P("x/a.glb"));
  ToolRun r = Tool("pack --fallback " + Quote(P("a.glb")) + " " + Quote(P("x/a.glb")) + " -o " + Quote(P("out/")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("would both write"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(P("out/a.glb")));
  EXPECT_EQ(Tool("pack --fallback " + Quote(P("a.glb")) + " -o " + Quote(P("o.glb")) + " -j 2").exit_code, 2);
}

TEST_F(GltfTools, PackRefusesAnIndexThatPointsNowhereAnywhereInTheFile) {
  // Indices outside the animated meshes too: pack passes them through, so it checks them all.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{\"asset\":{\"version\":\"2.0\"},\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":7}}]}]}",
       "meshes[0].primitives[0].attributes.POSITION: accessor 7 does not exist (0 accessors)"},
      {"{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{\"children\":[3]}],\"scenes\":[{\"nodes\":[0]}]}",
       "nodes[0].children[0]: node 3 does not exist (1 node)"},
      {"{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}],\"scenes\":[{\"nodes\":[0]}],\"scene\":2}",
       "scene: scene 2 does not exist (1 scene)"},
      {"{\"asset\":{\"version\":\"2.0\"},\"materials\":[{\"normalTexture\":{\"index\":0}}]}",
       "materials[0].normalTexture.index: texture 0 does not exist (0 textures)"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string in = P("bad" + std::to_string(i) + ".gltf");
    WriteText(in, cases[i].first);
    ToolRun r = Tool("pack --fallback --quiet " + Quote(in) + " -o " + Quote(P("out.glb")));
    EXPECT_EQ(r.exit_code, 1) << cases[i].first;
    EXPECT_NE(r.err.find(in + ": " + cases[i].second), std::string::npos) << r.err;
    EXPECT_FALSE(Exists(P("out.glb")));
  }
}

// pack's default is the compressed form (extensionsRequired, no fallback); --fallback adds
// the decoded form; --required is still accepted and changes nothing.
TEST_F(GltfTools, PackWritesTheCompressedFormByDefaultAndTheFallbackOnRequest) {
  ASSERT_EQ(Tool("sample -o " + Quote(P("s.glb")) + " --frames 10").exit_code, 0);
  json d = ToolJson("pack --quiet " + Quote(P("s.glb")) + " -o " + Quote(P("d.glb")));
  json r = ToolJson("pack --quiet --required " + Quote(P("s.glb")) + " -o " + Quote(P("r.glb")));
  json f = ToolJson("pack --quiet --fallback " + Quote(P("s.glb")) + " -o " + Quote(P("f.glb")));
  EXPECT_TRUE(d["required"].get<bool>());
  EXPECT_FALSE(f["required"].get<bool>());
  EXPECT_EQ(ReadText(P("d.glb")), ReadText(P("r.glb")));
  json jd = GltfJson(P("d.glb")), jf = GltfJson(P("f.glb"));
  ASSERT_TRUE(jd.contains("extensionsRequired"));
  EXPECT_EQ(jd["extensionsRequired"][0], "EXT_morph_pca_compression");
  EXPECT_FALSE(jf.contains("extensionsRequired"));
  EXPECT_LT(d["bytes"].get<size_t>() * 5, f["bytes"].get<size_t>());
  ToolRun both = Tool("pack --quiet --required --fallback " + Quote(P("s.glb")) + " -o " + Quote(P("x.glb")));
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_FALSE(Exists(P("x.glb")));
}
