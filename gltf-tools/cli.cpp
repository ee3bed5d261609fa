// The commands of the morphpack tool (cli.hpp).
#include "cli.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "extension.hpp"
#include "gltf_read.hpp"
#include "gltf_unpack.hpp"
#include "gltf_write.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "sample.hpp"
#include "validate.hpp"

namespace mpgltf {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

constexpr int kExitOk = 0, kExitFail = 1, kExitUsage = 2;

// ---------------------------------------------------------------------------------------------
// Argument parsing: positionals and --options; every command lists the options it accepts.

struct OptionSpec {
  const char* name;  // "--out" (or "-o")
  bool has_value;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;
  std::set<std::string> flags;
  bool has(const std::string& k) const { return values.count(k) || flags.count(k); }
  std::string get(const std::string& k, const std::string& d = "") const {
    auto it = values.find(k);
    return it == values.end() ? d : it->second;
  }
};

bool ParseArgs(int argc, char** argv, int first, const std::vector<OptionSpec>& specs, Args* out,
               std::string* error) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' && !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      std::string value;
      bool inline_value = false;
      size_t eq = a.find('=');
      if (a.compare(0, 2, "--") == 0 && eq != std::string::npos) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
        inline_value = true;
      }
      if (a == "-o") a = "--out";
      if (a == "-h") a = "--help";
      if (a == "-j") a = "--jobs";
      const OptionSpec* spec = nullptr;
      for (const OptionSpec& s : specs)
        if (a == s.name) spec = &s;
      if (!spec) {
        *error = "unknown option " + a;
        return false;
      }
      if (spec->has_value) {
        if (!inline_value) {
          if (i + 1 >= argc) {
            *error = "option " + a + " needs a value";
            return false;
          }
          value = argv[++i];
        }
        out->values[a] = value;
      } else {
        if (inline_value) {
          *error = "option " + a + " takes no value";
          return false;
        }
        out->flags.insert(a);
      }
    } else {
      out->positional.push_back(a);
    }
  }
  return true;
}

bool ParseDouble(const std::string& s, double* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s.c_str(), &end);
  if (*end != 0 || errno != 0 || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseUint(const std::string& s, uint32_t* out) {
  if (s.empty() || s.size() > 10) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  unsigned long long v = std::stoull(s);
  if (v > 0xffffffffull) return false;
  *out = uint32_t(v);
  return true;
}

int Usage(const char* cmd, const std::string& error) {
  std::fprintf(stderr, "morphpack %s: %s\nRun 'morphpack %s --help' for the options.\n", cmd,
               error.c_str(), cmd);
  return kExitUsage;
}

int Fail(const std::string& cmd, const Status& s) {
  std::fprintf(stderr, "morphpack %s: error: %s\n", cmd.c_str(), s.message.c_str());
  return kExitFail;
}

void PrintJson(const json& j) { std::printf("%s\n", j.dump(2).c_str()); }

bool IsGltfPath(const std::string& p) {
  std::string l = p;
  for (char& c : l) c = char(std::tolower(static_cast<unsigned char>(c)));
  return (l.size() > 4 && l.compare(l.size() - 4, 4, ".glb") == 0) ||
         (l.size() > 5 && l.compare(l.size() - 5, 5, ".gltf") == 0);
}

bool IsDirectory(const std::string& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

double Bpfv(size_t bytes, double frame_vertices) {
  return frame_vertices > 0 ? 8.0 * double(bytes) / frame_vertices : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Loading any input as a glTF document: a .glb/.gltf, or OBJ/OFF frames as a vertex cache.

// A rest mesh and a point cache: `pack MESH.obj|MESH.off|MESH.glb CACHE.pc2|CACHE.mdd`.
bool IsPointCacheInput(const std::vector<std::string>& inputs) {
  return inputs.size() == 2 && morphpack::IsPointCachePath(inputs[1]) && !morphpack::IsPointCachePath(inputs[0]);
}

Status LoadInput(const std::vector<std::string>& inputs, uint32_t frame_begin, uint32_t frame_end,
                 double fps, Document* doc, bool* from_frames) {
  for (const std::string& in : inputs)
    if (morphpack::IsPointCachePath(in) && !IsPointCacheInput(inputs))
      return Err(StatusCode::kInvalidArgument,
                 in + ": a point cache is given as MESH CACHE (the rest mesh first, one cache)");
  if (IsPointCacheInput(inputs) && IsGltfPath(inputs[0])) {
    // The glTF keeps everything it has; its mesh gets the cache as a vertex animation. The
    // frames and the rate are applied here, so the caller must not apply them again.
    *from_frames = false;
    Status s = LoadDocument(inputs[0], doc);
    if (!s.ok()) return s;
    morphpack::PointCache cache;
    s = morphpack::ReadPointCache(inputs[1], &cache);
    if (!s.ok()) return s;
    VertexCacheOptions vo;
    vo.fps = fps > 0 ? fps : cache.fps > 0 ? cache.fps : 30.0;
    vo.name = fs::path(inputs[1]).stem().string();
    return AttachPointCache(cache, frame_begin, frame_end, vo, inputs[0] + ": ", &doc->model);
  }
  *from_frames = !(inputs.size() == 1 && IsGltfPath(inputs[0]));
  if (!*from_frames) return LoadDocument(inputs[0], doc);
  morphpack::DynamicMesh dm;
  double cache_fps = 0;
  Status s = IsPointCacheInput(inputs)
                 ? morphpack::ReadPointCacheSequence(inputs[0], inputs[1], &dm, frame_begin, frame_end, &cache_fps)
                 : morphpack::ReadFrameSequence(inputs, &dm, frame_begin, frame_end);
  if (!s.ok()) return s;
  VertexCacheOptions vo;
  if (cache_fps > 0) vo.fps = cache_fps;
  if (fps > 0) vo.fps = fps;
  vo.name = fs::path(inputs[0]).filename().string();
  if (vo.name.empty()) vo.name = fs::path(inputs[0]).parent_path().filename().string();
  BuildVertexCacheModel(dm, vo, &doc->model);
  doc->path = inputs.size() == 1 ? inputs[0] : inputs[0] + " (+" + std::to_string(inputs.size() - 1) + " files)";
  return Status::Ok();
}

// Bakes every morph-animated mesh of a glTF (decoding the extension first) or a frame
// sequence into dynamic meshes over the glTF vertices, for eval and unpack to OBJ.
struct BakedMesh {
  std::string name;
  morphpack::DynamicMesh mesh;
  double fps = 0;  // frame rate of the first clip (0: unknown, frame files)
};

Status Bake(const std::vector<std::string>& inputs, int levels, std::vector<BakedMesh>* out) {
  if (!(inputs.size() == 1 && IsGltfPath(inputs[0]))) {
    BakedMesh b;
    b.name = inputs[0];
    Status s = IsPointCacheInput(inputs) && !IsGltfPath(inputs[0])
                   ? morphpack::ReadPointCacheSequence(inputs[0], inputs[1], &b.mesh)
                   : morphpack::ReadFrameSequence(inputs, &b.mesh);
    if (!s.ok()) return s;
    out->push_back(std::move(b));
    return Status::Ok();
  }
  Document doc;
  Status s = LoadDocument(inputs[0], &doc);
  if (!s.ok()) return s;
  bool packed = false;
  for (const auto& m : doc.model.meshes) packed |= HasExtension(m);
  if (packed) {
    s = UnpackDocument(&doc, levels, nullptr);
    if (!s.ok()) return s;
  }
  std::vector<AnimatedMesh> meshes;
  std::vector<std::string> warnings;
  s = ReadAnimatedMeshes(doc, ReadOptions(), &meshes, &warnings);
  if (!s.ok()) return s;
  if (meshes.empty())
    return Err(StatusCode::kInvalidArgument, inputs[0] + ": no mesh with morph-target animation");
  for (const AnimatedMesh& am : meshes) {
    BakedMesh b;
    b.name = MeshName(doc.model, am.mesh);
    if (!am.clips.empty() && am.clips[0].times.size() >= 2 && am.clips[0].times[1] > am.clips[0].times[0])
      b.fps = 1.0 / (double(am.clips[0].times[1]) - double(am.clips[0].times[0]));
    b.mesh.vertex_count = am.gltf_vertex_count();
    b.mesh.frame_count = am.frame_count();
    uint32_t offset = 0;
    for (const PrimitiveData& p : am.primitives) {
      for (uint32_t i : p.triangles) b.mesh.triangles.push_back(i + offset);
      offset += p.vertex_count;
    }
    b.mesh.positions.reserve(size_t(b.mesh.vertex_count) * 3 * b.mesh.frame_count);
    std::vector<float> frame;
    for (uint32_t f = 0; f < b.mesh.frame_count; ++f) {
      EvaluateFrame(am, f, &frame);
      b.mesh.positions.insert(b.mesh.positions.end(), frame.begin(), frame.end());
    }
    out->push_back(std::move(b));
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// pack

const char* kPackHelp =
    "usage: morphpack pack INPUT... -o OUT.glb|OUT.gltf [options]\n"
    "\n"
    "Compresses every mesh with morph-target animation into EXT_morph_pca_compression.\n"
    "INPUT is a .glb/.gltf (weight samplers LINEAR, STEP or CUBICSPLINE), a folder of OBJ/OFF\n"
    "frames (natural order), a list of OBJ/OFF frame files, or a rest mesh and a point cache:\n"
    "MESH.obj|MESH.off|MESH.glb CACHE.pc2|CACHE.mdd (the cache's points in the order of the\n"
    "mesh's vertices; a glTF needs exactly one primitive of that vertex count and keeps its\n"
    "materials and everything else). Everything else passes through.\n"
    "\n"
    "  -o, --out FILE     output .glb or .gltf (.gltf writes FILE.bin beside it); never the input\n"
    "  -o DIR/            batch: every INPUT (a .glb/.gltf or a folder of frames) is packed on\n"
    "                     its own into DIR/NAME.glb with the other options; one progress line\n"
    "                     per file, --json for a summary of all; exit 1 if any file failed\n"
    "  -j, --jobs N       batch: N files at once (default 1)\n"
    "  --frames A:B       only frames A (inclusive) to B (exclusive) of the frame sequence\n"
    "  --fps R            sample glTF clips at R frames per second instead of their keyframes;\n"
    "                     for frame folders, the playback rate of the output (default 30)\n"
    "  --target-kg E      smallest stream with KG error <= E (default 0.1428)\n"
    "  --max-error D      smallest stream with max vertex error <= D * bounding-box diagonal\n"
    "  --basis K --step Q fixed basis size and coefficient quantization step (Q = 0: automatic)\n"
    "  --levels N         at most N decimation levels (0: none; default: encoder's choice)\n"
    "  --max-targets N    at most N morph targets per primitive in the decoded form (3K + 3,\n"
    "                     spec section 2), for engines with a limit (WebGL2 guarantees 256:\n"
    "                     K <= 84): the smallest stream that meets the error target with\n"
    "                     K <= (N - 3) / 3; an error if none does\n"
    "  (default)          the compressed form: extensionsRequired, no fallback data; the\n"
    "                     triangles go into the stream and the vertices are reordered\n"
    "  --fallback         also write the decoded animation in ordinary buffer views, for\n"
    "                     loaders without the extension: the file is then about as large as\n"
    "                     an uncompressed morph-target glTF of K basis vectors (chickenCrossing\n"
    "                     0:350: 57 bpfv instead of 0.99), plus the stream\n"
    "  --required         the default; accepted for scripts written before it was\n"
    "  --keep-vertex-order  keep the input's vertex order and plain indices (no --fallback)\n"
    "  --fast-decode      static-table coding of the basis and coefficients (bitstream 1.2,\n"
    "                     spec A.16) and no decimation levels unless --levels is given: the\n"
    "                     same error, a stream a few percent larger that decodes about twice\n"
    "                     as fast; 1.0/1.1 decoders refuse it\n"
    "  --json             print the result as JSON on stdout\n"
    "  --quiet            no progress on stderr\n";

int CmdPack(int argc, char** argv) {
  Args a;
  std::string err;
  if (!ParseArgs(argc, argv, 2,
                 {{"--out", true}, {"--frames", true}, {"--fps", true}, {"--target-kg", true},
                  {"--max-error", true}, {"--basis", true}, {"--step", true}, {"--levels", true},
                  {"--max-targets", true},
                  {"--required", false}, {"--fallback", false}, {"--keep-vertex-order", false},
                  {"--fast-decode", false}, {"--json", false},
                  {"--quiet", false}, {"--jobs", true}, {"--help", false}, {"--legacy-form", false}},
                 &a, &err))
    return Usage("pack", err);
  if (a.has("--help")) {
    std::fputs(kPackHelp, stdout);
    return kExitOk;
  }
  if (a.positional.empty()) return Usage("pack", "missing INPUT");
  if (!a.has("--out")) return Usage("pack", "missing -o OUT.glb");
  std::string out = a.get("--out");
  if ((!out.empty() && out.back() == '/') || IsDirectory(out)) {
    // Batch: every input is one file to pack (README "Batches"), each in a child process.
    BatchOptions bo;
    bo.inputs = a.positional;
    bo.out_dir = out;
    bo.json = a.has("--json");
    bo.quiet = a.has("--quiet");
    if (a.has("--jobs")) {
      uint32_t j = 0;
      if (!ParseUint(a.get("--jobs"), &j) || j == 0 || j > 256) return Usage("pack", "-j needs a count of jobs (1 to 256)");
      bo.jobs = j;
    }
    for (const auto& [k, v] : a.values)
      if (k != "--out" && k != "--jobs") bo.pack_args.insert(bo.pack_args.end(), {k, v});
    for (const std::string& f : a.flags)
      if (f != "--json" && f != "--quiet") bo.pack_args.push_back(f);
    return RunPackBatch(bo);
  }
  if (a.has("--jobs")) return Usage("pack", "-j is for batches: -o OUTDIR/ with several inputs");
  if (!IsGltfPath(out)) return Usage("pack", "-o must end in .glb or .gltf (or be a folder ending in /): " + out);
  PackOptions po;
  // The compressed form is the default, as gltfpack -c and Draco write theirs; --required is
  // still accepted and says the same.
  if (a.has("--required") && a.has("--fallback")) return Usage("pack", "--required and --fallback exclude each other");
  po.required = !a.has("--fallback");
  // Not in the help: the earlier decoded form (extension version 1), for tests of its readers.
  po.legacy_form = a.has("--legacy-form");
  po.keep_vertex_order = a.has("--keep-vertex-order");
  po.encoder.static_tables = a.has("--fast-decode");
  po.progress = !a.has("--quiet");
  int modes = a.has("--target-kg") + a.has("--max-error") + (a.has("--basis") || a.has("--step"));
  if (modes > 1) return Usage("pack", "--target-kg, --max-error and --basis/--step exclude each other");
  if (a.has("--target-kg")) {
    if (!ParseDouble(a.get("--target-kg"), &po.encoder.target_kg) || po.encoder.target_kg <= 0)
      return Usage("pack", "--target-kg needs a positive number");
    po.encoder.rate_control = morphpack::EncoderOptions::RateControl::kTargetKG;
  } else if (a.has("--max-error")) {
    if (!ParseDouble(a.get("--max-error"), &po.encoder.max_error) || po.encoder.max_error <= 0)
      return Usage("pack", "--max-error needs a positive number");
    po.encoder.rate_control = morphpack::EncoderOptions::RateControl::kMaxError;
  } else if (a.has("--basis") || a.has("--step")) {
    if (!a.has("--basis") || !ParseUint(a.get("--basis"), &po.encoder.basis_count) ||
        po.encoder.basis_count == 0)
      return Usage("pack", "--basis K (K >= 1) is needed with --step");
    po.encoder.step = 0;
    if (a.has("--step") && (!ParseDouble(a.get("--step"), &po.encoder.step) || po.encoder.step < 0))
      return Usage("pack", "--step needs a non-negative number");
    po.encoder.rate_control = morphpack::EncoderOptions::RateControl::kFixed;
  }
  if (a.has("--levels")) {
    uint32_t n = 0;
    if (!ParseUint(a.get("--levels"), &n) || n > 1000) return Usage("pack", "--levels needs a count");
    po.encoder.max_levels = int(n);
  } else if (po.encoder.static_tables) {
    // Decimation levels cost the decoder a replay of the decimation and a neighbourhood pass
    // per level (docs/codec-results.md, "Static tables"): --fast-decode leaves them out
    // unless asked for.
    po.encoder.max_levels = 0;
  }
  uint32_t max_targets = 0;
  if (a.has("--max-targets")) {
    if (!ParseUint(a.get("--max-targets"), &max_targets) || max_targets < DecodedTargetCount(1))
      return Usage("pack", "--max-targets needs a count of at least " + std::to_string(DecodedTargetCount(1)) +
                               " (3K + 3 targets for K >= 1)");
    // The largest K whose decoded form fits (spec section 2: 3K + 3 targets per primitive),
    // never above 512, the search's own bound when no cap is given (EncoderOptions::max_basis).
    const uint32_t k = std::min<uint32_t>((max_targets - 3) / 3, 512);
    if (po.encoder.rate_control == morphpack::EncoderOptions::RateControl::kFixed) {
      if (DecodedTargetCount(po.encoder.basis_count) > max_targets)
        return Usage("pack", "--basis " + std::to_string(po.encoder.basis_count) + " needs " +
                                 std::to_string(DecodedTargetCount(po.encoder.basis_count)) +
                                 " morph targets, more than --max-targets " + std::to_string(max_targets));
    } else {
      po.encoder.max_basis = k;
    }
  }
  double fps = 0;
  if (a.has("--fps") && (!ParseDouble(a.get("--fps"), &fps) || fps <= 0 || fps > 10000))
    return Usage("pack", "--fps needs a positive number");
  uint32_t fb = 0, fe = 0;
  if (a.has("--frames")) {
    std::string r = a.get("--frames");
    size_t c = r.find(':');
    if (c == std::string::npos || !ParseUint(r.substr(0, c), &fb) || !ParseUint(r.substr(c + 1), &fe) || fe <= fb)
      return Usage("pack", "--frames needs A:B with A < B");
  }
  for (const std::string& in : a.positional)
    if (SamePath(in, out)) return Fail("pack", Err(StatusCode::kInvalidArgument, out + ": is the input; choose another -o"));

  Document doc;
  bool from_frames = false;
  Status s = LoadInput(a.positional, fb, fe, fps, &doc, &from_frames);
  if (!s.ok()) return Fail("pack", s);
  if (!from_frames && !IsPointCacheInput(a.positional)) {
    po.read.fps = fps;
    po.read.frame_begin = fb;
    po.read.frame_end = fe;
  }
  PackReport report;
  s = PackDocument(&doc, po, &report);
  if (!s.ok() && max_targets > 0 && s.code == StatusCode::kUnsupported)
    s.message += " (--max-targets " + std::to_string(max_targets) + " allows a basis of at most " +
                 std::to_string(po.encoder.max_basis ? po.encoder.max_basis : po.encoder.basis_count) +
                 " vectors; a larger error target or cap may be met)";
  if (!s.ok()) return Fail("pack", s);
  for (const std::string& w : doc.warnings) std::fprintf(stderr, "morphpack pack: warning: %s\n", w.c_str());
  for (const std::string& w : report.warnings) std::fprintf(stderr, "morphpack pack: warning: %s\n", w.c_str());
  s = SaveDocument(&doc.model, out, from_frames ? "" : a.positional[0], report.fixup);
  if (!s.ok()) return Fail("pack", s);
  struct stat st;
  size_t file_bytes = stat(out.c_str(), &st) == 0 ? size_t(st.st_size) : 0;
  double fv = 0;
  for (const MeshReport& mr : report.meshes) fv += double(mr.frames) * mr.welded_vertices;
  if (a.has("--json")) {
    json j;
    j["output"] = out;
    j["bytes"] = file_bytes;
    j["bpfv"] = Bpfv(file_bytes, fv);
    j["required"] = po.required;
    json ms = json::array();
    for (const MeshReport& mr : report.meshes) {
      json m;
      m["mesh"] = mr.mesh;
      m["name"] = mr.name;
      m["primitives"] = mr.primitives;
      m["gltfVertices"] = mr.gltf_vertices;
      m["weldedVertices"] = mr.welded_vertices;
      m["distinctTrajectories"] = mr.distinct_trajectories;
      m["triangles"] = mr.triangles;
      m["droppedTriangles"] = mr.dropped_triangles;
      m["frames"] = mr.frames;
      m["clips"] = mr.clips;
      m["basisCount"] = mr.stats.basis_count;
      m["levelCount"] = mr.stats.level_count;
      m["step"] = mr.stats.step;
      m["kgError"] = mr.stats.kg_error;
      m["maxError"] = mr.stats.max_error;
      m["streamBytes"] = mr.stats.total_bytes();  // CONNECTIVITY included when written
      m["connectivityBytes"] = mr.stats.connectivity_bytes;
      m["streamBpfv"] = Bpfv(mr.stats.total_bytes(), double(mr.frames) * mr.welded_vertices);
      ms.push_back(m);
    }
    j["meshes"] = ms;
    j["warnings"] = report.warnings;
    PrintJson(j);
  } else {
    for (const MeshReport& mr : report.meshes)
      std::printf("%s: %u glTF vertices (%u distinct) -> %u codec vertices, %u triangles, %u frames in %u clip(s): K=%u, "
                  "%u levels, step %g, KG %.4f, max error %.3g, stream %zu bytes (%.4f bpfv)\n",
                  MeshName(doc.model, mr.mesh).c_str(), mr.gltf_vertices, mr.distinct_trajectories, mr.welded_vertices,
                  mr.triangles, mr.frames, mr.clips, mr.stats.basis_count, mr.stats.level_count,
                  mr.stats.step, mr.stats.kg_error, mr.stats.max_error, mr.stats.total_bytes(),
                  Bpfv(mr.stats.total_bytes(), double(mr.frames) * mr.welded_vertices));
    std::printf("%s: %zu bytes, %.4f bpfv%s\n", out.c_str(), file_bytes, Bpfv(file_bytes, fv),
                po.required ? " (extension required, no fallback)" : " (with fallback)");
  }
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// unpack

const char* kUnpackHelp =
    "usage: morphpack unpack IN.glb -o OUT.glb|OUT.gltf|OUT.pc2|OUT.mdd|DIR/ [--level L] [--json]\n"
    "\n"
    "Decodes EXT_morph_pca_compression into standard glTF (no extension left): the decoded\n"
    "form of spec/README.md. With -o DIR/ (a trailing slash or an existing folder), writes one\n"
    "OBJ per frame instead, vertices and faces in the order of the glTF vertices: for a file\n"
    "packed from OBJ frames, the order of the source frames, except that pack --required\n"
    "(without --keep-vertex-order) puts the vertices in the stream's order (spec A.15);\n"
    "morphpack eval lines such frames up with the source.\n"
    "\n"
    "With -o OUT.pc2 or OUT.mdd, writes the one animated mesh's frames as a point cache\n"
    "(glTF vertex order, as the OBJ frames).\n"
    "\n"
    "  --level L   decode only the first L LEVEL sections (progressive preview)\n"
    "  --json      print a summary as JSON\n";

Status WriteFramesAtomically(const std::string& dir, const std::vector<BakedMesh>& meshes) {
  std::string clean = dir;
  while (clean.size() > 1 && clean.back() == '/') clean.pop_back();
  std::error_code ec;
  if (fs::exists(clean, ec) && !(fs::is_directory(clean, ec) && fs::is_empty(clean, ec)))
    return Err(StatusCode::kInvalidArgument, clean + ": exists and is not an empty folder");
  std::string tmp = clean + ".tmp-" + std::to_string(getpid());
  fs::remove_all(tmp, ec);
  for (size_t i = 0; i < meshes.size(); ++i) {
    std::string prefix = meshes.size() == 1 ? "frame" : "mesh" + std::to_string(i) + "_frame";
    Status s = morphpack::WriteFrameSequence(tmp, meshes[i].mesh, prefix);
    if (!s.ok()) {
      fs::remove_all(tmp, ec);
      return s;
    }
  }
  if (fs::exists(clean, ec)) fs::remove(clean, ec);
  fs::rename(tmp, clean, ec);
  if (ec) {
    fs::remove_all(tmp, ec);
    return Err(StatusCode::kIoError, clean + ": cannot rename the temporary folder into place");
  }
  return Status::Ok();
}

int CmdUnpack(int argc, char** argv) {
  Args a;
  std::string err;
  if (!ParseArgs(argc, argv, 2, {{"--out", true}, {"--level", true}, {"--json", false}, {"--help", false}}, &a, &err))
    return Usage("unpack", err);
  if (a.has("--help")) {
    std::fputs(kUnpackHelp, stdout);
    return kExitOk;
  }
  if (a.positional.size() != 1) return Usage("unpack", "needs exactly one input file");
  if (!a.has("--out")) return Usage("unpack", "missing -o");
  std::string in = a.positional[0], out = a.get("--out");
  int levels = -1;
  if (a.has("--level")) {
    uint32_t l = 0;
    if (!ParseUint(a.get("--level"), &l)) return Usage("unpack", "--level needs a count");
    levels = int(l);
  }
  if (SamePath(in, out)) return Fail("unpack", Err(StatusCode::kInvalidArgument, out + ": is the input; choose another -o"));
  bool to_dir = (!out.empty() && out.back() == '/') || IsDirectory(out);
  const bool to_cache = !to_dir && morphpack::IsPointCachePath(out);
  if (!to_dir && !to_cache && !IsGltfPath(out))
    return Usage("unpack", "-o must be a .glb, .gltf, .pc2, .mdd or a folder ending in /");
  json j;
  j["output"] = out;
  if (to_cache) {
    std::vector<BakedMesh> meshes;
    Status s = Bake({in}, levels, &meshes);
    if (!s.ok()) return Fail("unpack", s);
    if (meshes.size() != 1)
      return Fail("unpack", Err(StatusCode::kInvalidArgument,
                                in + ": has " + std::to_string(meshes.size()) +
                                    " animated meshes; a point cache holds one (use -o DIR/ for OBJ frames)"));
    s = morphpack::WritePointCache(out, meshes[0].mesh, meshes[0].fps);
    if (!s.ok()) return Fail("unpack", s);
    std::printf("%s: %u frames of %u vertices written to %s\n", meshes[0].name.c_str(), meshes[0].mesh.frame_count,
                meshes[0].mesh.vertex_count, out.c_str());
    j["meshes"] = json::array({{{"name", meshes[0].name}, {"frames", meshes[0].mesh.frame_count},
                                {"vertices", meshes[0].mesh.vertex_count}}});
  } else if (to_dir) {
    std::vector<BakedMesh> meshes;
    Status s = Bake({in}, levels, &meshes);
    if (!s.ok()) return Fail("unpack", s);
    s = WriteFramesAtomically(out, meshes);
    if (!s.ok()) return Fail("unpack", s);
    json ms = json::array();
    for (const BakedMesh& b : meshes) {
      std::printf("%s: %u frames of %u vertices written to %s\n", b.name.c_str(), b.mesh.frame_count,
                  b.mesh.vertex_count, out.c_str());
      ms.push_back({{"name", b.name}, {"frames", b.mesh.frame_count}, {"vertices", b.mesh.vertex_count}});
    }
    j["meshes"] = ms;
  } else {
    Document doc;
    Status s = LoadDocument(in, &doc);
    if (!s.ok()) return Fail("unpack", s);
    std::vector<std::string> notes;
    s = UnpackDocument(&doc, levels, &notes);
    if (!s.ok()) return Fail("unpack", s);
    s = SaveDocument(&doc.model, out, in);
    if (!s.ok()) return Fail("unpack", s);
    if (!a.has("--json"))
      for (const std::string& n : notes) std::printf("%s\n", n.c_str());
    j["meshes"] = notes;
  }
  if (a.has("--json")) PrintJson(j);
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// info

const char* kInfoHelp =
    "usage: morphpack info FILE.glb|FILE.gltf [--json]\n"
    "\n"
    "Lists the meshes compressed with EXT_morph_pca_compression: frames, basis size, levels,\n"
    "quantization step, the encoder's measured error, and the bytes of every part (JSON,\n"
    "header, connectivity, basis, grouping, coarse, each level, vertex maps, indices, fallback,\n"
    "the rest)\n"
    "with bits per frame per vertex (bpfv = 8 * bytes / (frames * codec vertices)).\n"
    "It decodes every stream, so it also checks the file against spec/README.md's rules.\n";

int CmdInfo(int argc, char** argv) {
  Args a;
  std::string err;
  if (!ParseArgs(argc, argv, 2, {{"--json", false}, {"--help", false}}, &a, &err)) return Usage("info", err);
  if (a.has("--help")) {
    std::fputs(kInfoHelp, stdout);
    return kExitOk;
  }
  if (a.positional.size() != 1) return Usage("info", "needs exactly one file");
  std::string path = a.positional[0];
  // The rules of spec section 6, by the validator's library (without the Khronos validator, whose
  // core checks are morphpack-validate's): an error of the extension's rules fails info with
  // every such message, each with its code, rule and JSON pointer.
  {
    mpvalidate::Options vo;
    vo.khronos = false;
    vo.max_messages = 50;
    const mpvalidate::Report report = mpvalidate::ValidateFile(path, vo);
    int errors = 0;
    for (const mpvalidate::Message& msg : report.messages) {
      const mpvalidate::CodeInfo* ci = mpvalidate::FindCode(msg.code);
      if (msg.severity != mpvalidate::kError || !ci || !*ci->rule) continue;
      std::fprintf(stderr, "morphpack info: error: %s: %s (%s) at %s: %s\n", path.c_str(), msg.code.c_str(), ci->rule,
                   msg.pointer.empty() ? "/" : msg.pointer.c_str(), msg.message.c_str());
      errors++;
    }
    if (errors) return kExitFail;
  }
  Document doc;
  Status s = LoadDocument(path, &doc);
  if (!s.ok()) return Fail("info", s);
  const tinygltf::Model& m = doc.model;
  struct stat st;
  size_t file_bytes = stat(path.c_str(), &st) == 0 ? size_t(st.st_size) : 0;
  // JSON bytes: the JSON chunk of a .glb, the whole file of a .gltf.
  size_t json_bytes = file_bytes;
  {
    std::ifstream f(path, std::ios::binary);
    unsigned char h[20] = {};
    f.read(reinterpret_cast<char*>(h), 20);
    if (f && std::memcmp(h, "glTF", 4) == 0) json_bytes = h[12] | (h[13] << 8) | (h[14] << 16) | (size_t(h[15]) << 24);
  }
  std::vector<std::pair<int, MeshExtension>> exts;
  s = ParseAllExtensions(doc, &exts);
  if (!s.ok()) return Fail("info", s);
  json j;
  j["file"] = path;
  j["bytes"] = file_bytes;
  j["jsonBytes"] = json_bytes;
  j["extensionRequired"] = std::find(m.extensionsRequired.begin(), m.extensionsRequired.end(),
                                     kExtensionName) != m.extensionsRequired.end();
  size_t parts_total = 0;
  double fv_total = 0;
  json ms = json::array();
  std::set<int> counted_views;
  auto count_view = [&](int v) -> size_t {
    if (v < 0 || v >= int(m.bufferViews.size()) || !counted_views.insert(v).second) return 0;
    return m.bufferViews[v].byteLength;
  };
  std::vector<DecodedMesh> decoded(exts.size());
  for (size_t i = 0; i < exts.size(); ++i) {
    s = DecodeMeshExtension(doc, exts[i].first, exts[i].second, -1, true, &decoded[i]);
    if (!s.ok()) return Fail("info", s);
  }
  s = CheckDocumentRules(doc, exts, decoded);
  if (!s.ok()) return Fail("info", s);
  for (size_t ei = 0; ei < exts.size(); ++ei) {
    const auto& pe = exts[ei];
    const MeshExtension& e = pe.second;
    const DecodedMesh& d = decoded[ei];
    double fv = double(e.frame_count) * e.vertex_count;
    fv_total += fv;
    json mj;
    mj["mesh"] = pe.first;
    mj["name"] = m.meshes[pe.first].name;
    mj["primitives"] = m.meshes[pe.first].primitives.size();
    size_t gv = 0;
    for (const auto& map : d.vertex_maps) gv += map.size();
    mj["gltfVertices"] = gv;
    mj["weldedVertices"] = e.vertex_count;
    mj["triangles"] = d.info.triangle_count;
    mj["frames"] = e.frame_count;
    mj["basisCount"] = e.basis_count;
    mj["levelCount"] = e.level_count;
    mj["bitstreamVersion"] = std::to_string(d.info.version_major) + "." + std::to_string(d.info.version_minor);
    mj["staticTables"] = d.info.has_static_tables != 0;
    mj["quantizationStep"] = e.step;
    if (e.kg_error >= 0) mj["kgError"] = e.kg_error;
    if (e.max_error >= 0) mj["maxError"] = e.max_error;
    json clips = json::array();
    for (const ExtClip& c : e.clips)
      clips.push_back({{"animation", c.animation},
                       {"name", m.animations[c.animation].name},
                       {"sampler", c.sampler},
                       {"firstFrame", c.first_frame},
                       {"frameCount", c.frame_count}});
    mj["clips"] = clips;
    json bytes;
    size_t stream = 0;
    auto part = [&](const char* name, int view) {
      size_t b = count_view(view);
      bytes[name] = b;
      stream += b;
    };
    part("header", e.header);
    part("connectivity", e.connectivity);  // 0 bytes when the triangles are plain indices
    part("basis", e.basis);
    part("grouping", e.grouping);
    part("coarse", e.coarse);
    json levels = json::array();
    for (size_t i = 0; i < e.levels.size(); ++i) {
      size_t b = count_view(e.levels[i]);
      levels.push_back(b);
      stream += b;
    }
    bytes["levels"] = levels;  // level n first (coarse to fine)
    size_t maps = 0, indices = 0, fallback = 0;
    for (int vm : e.vertex_maps)
      if (vm >= 0) maps += count_view(m.accessors[vm].bufferView);
    const tinygltf::Mesh& mesh = m.meshes[pe.first];
    for (const auto& p : mesh.primitives) {
      if (p.indices >= 0) indices += count_view(m.accessors[p.indices].bufferView);
      fallback += count_view(m.accessors[p.attributes.at("POSITION")].bufferView);
      for (const auto& t : p.targets) fallback += count_view(m.accessors[t.at("POSITION")].bufferView);
    }
    for (const ExtClip& c : e.clips)
      fallback += count_view(m.accessors[m.animations[c.animation].samplers[c.sampler].output].bufferView);
    bytes["stream"] = stream;
    bytes["vertexMaps"] = maps;
    bytes["indices"] = indices;
    bytes["fallback"] = fallback;
    mj["bytes"] = bytes;
    mj["streamBpfv"] = Bpfv(stream, fv);
    parts_total += stream + maps + indices + fallback;
    ms.push_back(mj);
  }
  j["meshes"] = ms;
  size_t rest = file_bytes > json_bytes + parts_total ? file_bytes - json_bytes - parts_total : 0;
  j["restBytes"] = rest;
  j["bpfv"] = Bpfv(file_bytes, fv_total);
  if (a.has("--json")) {
    PrintJson(j);
    return kExitOk;
  }
  std::printf("%s: %zu bytes (JSON %zu), %s\n", path.c_str(), file_bytes, json_bytes,
              exts.empty() ? "no mesh uses EXT_morph_pca_compression"
                           : (j["extensionRequired"].get<bool>() ? "extension required" : "extension used, with fallback"));
  for (const json& mj : ms) {
    std::printf("mesh %d '%s': %zu primitive(s), %zu glTF vertices, %u codec vertices, %u triangles, %u frames\n",
                mj["mesh"].get<int>(), mj["name"].get<std::string>().c_str(),
                mj["primitives"].get<size_t>(), mj["gltfVertices"].get<size_t>(),
                mj["weldedVertices"].get<uint32_t>(), mj["triangles"].get<uint32_t>(),
                mj["frames"].get<uint32_t>());
    std::printf("  basis K=%u, %u levels, step %g", mj["basisCount"].get<uint32_t>(),
                mj["levelCount"].get<uint32_t>(), mj["quantizationStep"].get<double>());
    if (mj.contains("kgError")) std::printf(", KG %.4f", mj["kgError"].get<double>());
    if (mj.contains("maxError")) std::printf(", max error %.3g of the diagonal", mj["maxError"].get<double>());
    std::printf("\n  bitstream %s%s\n", mj["bitstreamVersion"].get<std::string>().c_str(),
                mj["staticTables"].get<bool>() ? ", static-table coding (--fast-decode)" : "");
    for (const json& c : mj["clips"])
      std::printf("  clip: animation %d '%s' sampler %d, frames %u..%u\n", c["animation"].get<int>(),
                  c["name"].get<std::string>().c_str(), c["sampler"].get<int>(), c["firstFrame"].get<uint32_t>(),
                  c["firstFrame"].get<uint32_t>() + c["frameCount"].get<uint32_t>());
    const json& b = mj["bytes"];
    double fv = mj["frames"].get<double>() * mj["weldedVertices"].get<double>();
    auto line = [&](const std::string& name, size_t n) {
      std::printf("  %-14s %10zu bytes %8.4f bpfv\n", name.c_str(), n, Bpfv(n, fv));
    };
    for (const char* k : {"header", "connectivity", "basis", "grouping", "coarse"}) line(k, b[k].get<size_t>());
    size_t n = b["levels"].size();
    for (size_t i = 0; i < n; ++i) line("level " + std::to_string(n - i), b["levels"][i].get<size_t>());
    line("stream", b["stream"].get<size_t>());
    line("vertex maps", b["vertexMaps"].get<size_t>());
    line("indices", b["indices"].get<size_t>());
    line("fallback", b["fallback"].get<size_t>());
  }
  std::printf("JSON %zu bytes, other %zu bytes (static attributes, animation times, images, "
              "container, padding); whole file %.4f bpfv\n",
              json_bytes, rest, Bpfv(file_bytes, fv_total));
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// eval

const char* kEvalHelp =
    "usage: morphpack eval REFERENCE CANDIDATE [--surface] [--json]\n"
    "\n"
    "Compares two animations frame by frame: KG error (consensus definition, per-frame per-axis\n"
    "centroid), maximum vertex error (absolute and relative to the reference's bounding-box\n"
    "diagonal) and, with --surface, the RMS surface-to-surface distance averaged over frames.\n"
    "Either side is a .glb/.gltf (its morph animation baked at its keyframes, the extension\n"
    "decoded) or a folder of OBJ/OFF frames. glTF sides are compared mesh by mesh.\n"
    "\n"
    "  --frames A:B   compare only frames A to B (exclusive) of each side (a side that has\n"
    "                 exactly B - A frames, such as a file packed with --frames A:B, is taken whole)\n"
    "  --surface      also compute the RMS surface distance (slow)\n"
    "A candidate packed with --required has its vertices in the stream's order; eval lines them\n"
    "up with the reference when the reference's triangles give that order (spec A.15).\n"
    "  --json         print the report as JSON\n";

int CmdEval(int argc, char** argv) {
  Args a;
  std::string err;
  if (!ParseArgs(argc, argv, 2, {{"--json", false}, {"--surface", false}, {"--frames", true}, {"--help", false}}, &a, &err))
    return Usage("eval", err);
  if (a.has("--help")) {
    std::fputs(kEvalHelp, stdout);
    return kExitOk;
  }
  if (a.positional.size() != 2) return Usage("eval", "needs REFERENCE and CANDIDATE");
  uint32_t fb = 0, fe = 0;
  if (a.has("--frames")) {
    std::string r = a.get("--frames");
    size_t c = r.find(':');
    if (c == std::string::npos || !ParseUint(r.substr(0, c), &fb) || !ParseUint(r.substr(c + 1), &fe) || fe <= fb)
      return Usage("eval", "--frames needs A:B with A < B");
  }
  std::vector<BakedMesh> ref, cand;
  Status s = Bake({a.positional[0]}, -1, &ref);
  if (!s.ok()) return Fail("eval", s);
  s = Bake({a.positional[1]}, -1, &cand);
  if (!s.ok()) return Fail("eval", s);
  if (fe > 0) {
    // Cut each side to A:B unless it already has exactly B - A frames.
    for (auto* side : {&ref, &cand})
      for (BakedMesh& b : *side) {
        if (b.mesh.frame_count == fe - fb) continue;
        if (fe > b.mesh.frame_count)
          return Fail("eval", Err(StatusCode::kInvalidArgument, b.name + ": --frames " + std::to_string(fb) + ":" +
                                                                    std::to_string(fe) + " beyond its " +
                                                                    std::to_string(b.mesh.frame_count) + " frames"));
        size_t per = size_t(b.mesh.vertex_count) * 3;
        b.mesh.positions = std::vector<float>(b.mesh.positions.begin() + fb * per, b.mesh.positions.begin() + fe * per);
        b.mesh.frame_count = fe - fb;
      }
  }
  if (ref.size() != cand.size())
    return Fail("eval", Err(StatusCode::kInvalidArgument,
                            "the reference has " + std::to_string(ref.size()) +
                                " animated meshes, the candidate " + std::to_string(cand.size())));
  json j;
  json ms = json::array();
  for (size_t i = 0; i < ref.size(); ++i) {
    // A file packed with --required has the vertices in the stream's order (spec A.15). When
    // the triangles differ as given but agree under that order, compare in that order.
    bool reordered = false;
    if (ref[i].mesh.triangles != cand[i].mesh.triangles && ref[i].mesh.vertex_count == cand[i].mesh.vertex_count) {
      // The packer gives the coder the triangles without degenerate ones (spec section 4).
      morphpack::DynamicMesh coded;
      coded.vertex_count = ref[i].mesh.vertex_count;
      const std::vector<uint32_t>& rt = ref[i].mesh.triangles;
      for (size_t t = 0; t + 2 < rt.size(); t += 3)
        if (rt[t] != rt[t + 1] && rt[t + 1] != rt[t + 2] && rt[t] != rt[t + 2]) coded.triangles.insert(coded.triangles.end(), {rt[t], rt[t + 1], rt[t + 2]});
      std::vector<uint32_t> order, tris;
      if (morphpack::StreamVertexOrder(coded, &order, &tris).ok() && tris == cand[i].mesh.triangles) {
        // order takes source vertices to stream vertices; its inverse brings the candidate back.
        std::vector<uint32_t> back_order(order.size());
        for (uint32_t v = 0; v < order.size(); ++v) back_order[order[v]] = v;
        morphpack::DynamicMesh back = morphpack::RenumberVertices(cand[i].mesh, back_order);
        back.triangles = ref[i].mesh.triangles;
        cand[i].mesh = std::move(back);
        reordered = true;
      }
    }
    morphpack::ErrorReport r;
    s = morphpack::CompareSequences(ref[i].mesh, cand[i].mesh, &r, a.has("--surface"));
    if (!s.ok()) return Fail("eval", s.Wrap(ref[i].name + " vs " + cand[i].name));
    json mj;
    mj["reference"] = ref[i].name;
    mj["candidate"] = cand[i].name;
    mj["vertices"] = ref[i].mesh.vertex_count;
    mj["frames"] = ref[i].mesh.frame_count;
    mj["kgError"] = r.kg_error;
    mj["maxError"] = r.max_error;
    mj["maxErrorAbs"] = r.max_error_abs;
    if (r.rms_surface >= 0) mj["rmsSurface"] = r.rms_surface;
    mj["bboxDiagonal"] = r.bbox_diagonal;
    mj["vertexOrder"] = reordered ? "stream" : "same";
    ms.push_back(mj);
    if (!a.has("--json")) {
      std::printf("%s vs %s: %u vertices, %u frames: KG %.4f, max error %.4g (%.3g of the diagonal %.4g)",
                  ref[i].name.c_str(), cand[i].name.c_str(), ref[i].mesh.vertex_count,
                  ref[i].mesh.frame_count, r.kg_error, r.max_error_abs, r.max_error, r.bbox_diagonal);
      if (r.rms_surface >= 0) std::printf(", RMS surface distance %.4g", r.rms_surface);
      if (reordered) std::printf(" (candidate vertices in the stream's order, matched through the triangles)");
      std::printf("\n");
    }
  }
  j["meshes"] = ms;
  if (a.has("--json")) PrintJson(j);
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// sample

const char* kSampleHelp =
    "usage: morphpack sample -o OUT.glb|OUT.gltf [options]\n"
    "\n"
    "Writes a generated morph-target animation (no external data): one mesh whose morph\n"
    "target f is frame f, played in turn by a LINEAR weight animation, as a vertex-cache export\n"
    "does. Then: morphpack pack OUT.glb -o packed.glb && morphpack info packed.glb\n"
    "\n"
    "  --shape S        blob (default), sheet, components or nonmanifold\n"
    "  --resolution N   surface resolution (default 24)\n"
    "  --frames N       frames (default 60)\n"
    "  --fps R          playback rate (default 30)\n"
    "  --json           print a summary as JSON\n";

int CmdSample(int argc, char** argv) {
  Args a;
  std::string err;
  if (!ParseArgs(argc, argv, 2,
                 {{"--out", true}, {"--shape", true}, {"--resolution", true}, {"--frames", true},
                  {"--fps", true}, {"--json", false}, {"--help", false}},
                 &a, &err))
    return Usage("sample", err);
  if (a.has("--help")) {
    std::fputs(kSampleHelp, stdout);
    return kExitOk;
  }
  if (!a.positional.empty()) return Usage("sample", "unexpected argument " + a.positional[0]);
  if (!a.has("--out")) return Usage("sample", "missing -o OUT.glb");
  std::string out = a.get("--out");
  if (!IsGltfPath(out)) return Usage("sample", "-o must end in .glb or .gltf");
  std::string shape = a.get("--shape", "blob");
  morphpack::SampleShape sh;
  if (shape == "blob") sh = morphpack::SampleShape::kBlob;
  else if (shape == "sheet") sh = morphpack::SampleShape::kSheet;
  else if (shape == "components") sh = morphpack::SampleShape::kComponents;
  else if (shape == "nonmanifold") sh = morphpack::SampleShape::kNonManifold;
  else return Usage("sample", "--shape must be blob, sheet, components or nonmanifold");
  uint32_t res = 24, frames = 60;
  double fps = 30;
  if (a.has("--resolution") && (!ParseUint(a.get("--resolution"), &res) || res < 2 || res > 1000))
    return Usage("sample", "--resolution needs a number in [2, 1000]");
  if (a.has("--frames") && (!ParseUint(a.get("--frames"), &frames) || frames < 1 || frames > 2000))
    return Usage("sample", "--frames needs a number in [1, 2000]");
  if (a.has("--fps") && (!ParseDouble(a.get("--fps"), &fps) || fps <= 0))
    return Usage("sample", "--fps needs a positive number");
  morphpack::DynamicMesh dm = morphpack::MakeSampleSequence(sh, res, frames);
  if (dm.vertex_count == 0 || dm.frame_count == 0)
    return Fail("sample", Err(StatusCode::kInternal, "the sample generator returned an empty mesh"));
  VertexCacheOptions vo;
  vo.fps = fps;
  vo.normals = true;
  vo.name = "sample_" + shape;
  tinygltf::Model model;
  BuildVertexCacheModel(dm, vo, &model);
  Status s = SaveDocument(&model, out, "");
  if (!s.ok()) return Fail("sample", s);
  if (a.has("--json"))
    PrintJson({{"output", out}, {"shape", shape}, {"vertices", dm.vertex_count},
               {"triangles", dm.triangle_count()}, {"frames", dm.frame_count}});
  else
    std::printf("%s: %s, %u vertices, %u triangles, %u frames (one morph target each)\n", out.c_str(),
                shape.c_str(), dm.vertex_count, dm.triangle_count(), dm.frame_count);
  return kExitOk;
}

const char* kMainHelp =
    "usage: morphpack COMMAND [options]   (morphpack COMMAND --help for each)\n"
    "\n"
    "glTF morph-target animation compression with EXT_morph_pca_compression.\n"
    "\n"
    "  pack     compress morph-animated meshes of a .glb/.gltf or OBJ/OFF frames\n"
    "  unpack   decode to standard glTF, or to one OBJ per frame\n"
    "  info     sizes of every part, frames, basis, levels, step, measured error\n"
    "  eval     KG error, maximum error, RMS surface distance between two animations\n"
    "  sample   write a generated morph-animated glTF\n"
    "\n"
    "  --version  print the version\n"
    "\n"
    "Quick start: morphpack sample -o s.glb && morphpack pack s.glb -o p.glb && morphpack info p.glb\n";

}  // namespace

int RunCli(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kMainHelp, stderr);
    return kExitUsage;
  }
  std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::fputs(kMainHelp, stdout);
    return kExitOk;
  }
  // --version anywhere (morphpack --version, morphpack pack --version) prints the version only.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--version") {
      std::printf("morphpack %s\n", MORPHPACK_VERSION);
      return kExitOk;
    }
  try {
    if (cmd == "pack") return CmdPack(argc, argv);
    if (cmd == "unpack") return CmdUnpack(argc, argv);
    if (cmd == "info") return CmdInfo(argc, argv);
    if (cmd == "eval") return CmdEval(argc, argv);
    if (cmd == "sample") return CmdSample(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "morphpack %s: error: out of memory\n", cmd.c_str());
    return kExitFail;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "morphpack %s: error: %s\n", cmd.c_str(), e.what());
    return kExitFail;
  }
  std::fprintf(stderr, "morphpack: unknown command '%s'\n\n%s", cmd.c_str(), kMainHelp);
  return kExitUsage;
}

}  // namespace mpgltf
