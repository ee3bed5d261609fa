// peer_tool: the benchmark's helper for comparing morphpack with the tools users have today.
// It prepares inputs for the peers and decodes their outputs back into frames in the
// original vertex order, then measures them with morphpack's own CompareSequences. Every
// measuring command prints one JSON object per line on stdout. Not a test: it prints figures.
// Measuring commands take --surface (RMS surface distance over every frame) or
// --surface-frames N (over N evenly spaced frames; it is the slow part).
//
//   peer_tool prepare SEQ_DIR|IN.gltf|IN.glb -o DIR [--frames A:B]
//        frames A:B of a frame folder, or a glTF's morph animation baked at its keyframes
//        (every clip in turn, all morph-animated meshes, world space), written as OBJ frames
//   peer_tool write-gltf SEQ_DIR -o OUT.glb [--fps R]
//        the usual vertex-cache export: one morph target per frame (base = frame 0, target f =
//        frame f - frame 0) and a LINEAR weight animation playing them in turn at R fps
//   peer_tool write-raw SEQ_DIR -o OUT.bin
//        header (V, F, T as uint32) + triangles (uint32) + positions (float32, frame-major)
//   peer_tool eval-draco SEQ_DIR DRC_DIR [--surface] [--reps N] [--tag S]
//        decodes every frame's .drc with the Draco library (timed), matches vertices per frame
//   peer_tool eval-gltf SEQ_DIR OUT.glb [--times-of TIMES.json | --fps R] [--ref-gltf IN.glb] [--reps N]
//        decodes a gltfpack output (EXT_meshopt_compression, KHR_mesh_quantization) with
//        meshoptimizer (timed), bakes its morph animation back into frames, matches vertices
//        by trajectory
//   peer_tool eval-frames SEQ_DIR CANDIDATE_DIR [--surface] [--match]
//        plain comparison of two frame folders (optionally with vertex matching)
//   peer_tool mpk SEQ_DIR [--kg E]... [--levels N] [--surface] [--reps N]
//        morphpack through the library, encoded as pack --required ships it (CONNECTIVITY
//        section): stream bytes, decode time (connectivity included) to basis + coefficients
//        and to positions, errors
//   peer_tool mpk-glb FILE.glb [--reps N]
//        the shipped file's decode: every mesh's EXT_morph_pca_compression stream, read from its
//        buffer views, through the C API to basis + coefficients (the loader's call), median of N
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <string>
#include <vector>

#include <draco/compression/decode.h>
#include <meshoptimizer.h>
#include <nlohmann/json.hpp>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double PeakRssMiB() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_maxrss) / 1024.0;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

[[noreturn]] void Die(const std::string& m) {
  std::fprintf(stderr, "peer_tool: %s\n", m.c_str());
  std::exit(1);
}

void Check(const Status& s, const std::string& ctx) {
  if (!s.ok()) Die(ctx + ": " + s.message);
}

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) Die("cannot read " + path);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const void* data, size_t n) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(n));
  if (!f) Die("cannot write " + path);
}

// ---------------------------------------------------------------------------------------------
// Arguments: positionals and --options with values (flags listed explicitly).

struct Args {
  std::vector<std::string> pos;
  std::multimap<std::string, std::string> opt;
  std::string get(const std::string& k, const std::string& d = "") const {
    auto it = opt.find(k);
    return it == opt.end() ? d : it->second;
  }
  bool has(const std::string& k) const { return opt.count(k) > 0; }
  std::vector<std::string> all(const std::string& k) const {
    std::vector<std::string> r;
    for (auto [a, b] = opt.equal_range(k); a != b; ++a) r.push_back(a->second);
    return r;
  }
};

Args Parse(int argc, char** argv, int first) {
  static const char* kFlags[] = {"--surface", "--match"};
  Args a;
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "-o") s = "--out";
    if (s.size() > 2 && s.compare(0, 2, "--") == 0) {
      bool flag = false;
      for (const char* f : kFlags) flag |= s == f;
      if (flag) {
        a.opt.emplace(s, "1");
      } else {
        if (i + 1 >= argc) Die("option " + s + " needs a value");
        a.opt.emplace(s, argv[++i]);
      }
    } else {
      a.pos.push_back(s);
    }
  }
  return a;
}

void ParseFrames(const Args& a, uint32_t* b, uint32_t* e) {
  *b = 0;
  *e = 0;
  if (a.has("--frames") && std::sscanf(a.get("--frames").c_str(), "%u:%u", b, e) != 2) Die("--frames needs A:B");
}

std::string BaseName(std::string p) {
  while (!p.empty() && p.back() == '/') p.pop_back();
  return p.substr(p.find_last_of('/') + 1);
}

// ---------------------------------------------------------------------------------------------
// k nearest neighbours in D dimensions (a plain kd-tree), for matching vertices back.

class KdTree {
 public:
  KdTree(const std::vector<float>* pts, int dim) : pts_(pts), dim_(dim) {
    size_t n = pts->size() / size_t(dim);
    idx_.resize(n);
    for (size_t i = 0; i < n; ++i) idx_[i] = uint32_t(i);
    if (n) Build(0, n);
  }
  // Up to k nearest points to q (squared distances ascending).
  void Query(const float* q, size_t k, std::vector<std::pair<float, uint32_t>>* out) const {
    std::priority_queue<std::pair<float, uint32_t>> heap;
    if (!idx_.empty()) Search(0, idx_.size(), q, k, &heap);
    out->clear();
    while (!heap.empty()) {
      out->push_back(heap.top());
      heap.pop();
    }
    std::reverse(out->begin(), out->end());
  }

 private:
  struct Node {
    int axis;
    float split;
  };
  const float* P(uint32_t i) const { return pts_->data() + size_t(i) * dim_; }
  void Build(size_t lo, size_t hi) {
    if (hi - lo <= 8) return;
    int best = 0;
    float spread = -1;
    for (int d = 0; d < dim_; ++d) {
      float mn = 1e30f, mx = -1e30f;
      for (size_t i = lo; i < hi; ++i) {
        float v = P(idx_[i])[d];
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
      if (mx - mn > spread) {
        spread = mx - mn;
        best = d;
      }
    }
    size_t mid = (lo + hi) / 2;
    std::nth_element(idx_.begin() + lo, idx_.begin() + mid, idx_.begin() + hi,
                     [&](uint32_t a, uint32_t b) { return P(a)[best] < P(b)[best]; });
    nodes_[Key(lo, hi)] = {best, P(idx_[mid])[best]};
    Build(lo, mid);
    Build(mid, hi);
  }
  static uint64_t Key(size_t lo, size_t hi) { return (uint64_t(lo) << 32) | uint64_t(hi); }
  void Search(size_t lo, size_t hi, const float* q, size_t k,
              std::priority_queue<std::pair<float, uint32_t>>* heap) const {
    if (hi - lo <= 8) {
      for (size_t i = lo; i < hi; ++i) {
        const float* p = P(idx_[i]);
        float d2 = 0;
        for (int d = 0; d < dim_; ++d) d2 += (p[d] - q[d]) * (p[d] - q[d]);
        if (heap->size() < k) {
          heap->emplace(d2, idx_[i]);
        } else if (d2 < heap->top().first) {
          heap->pop();
          heap->emplace(d2, idx_[i]);
        }
      }
      return;
    }
    const Node& n = nodes_.at(Key(lo, hi));
    size_t mid = (lo + hi) / 2;
    float diff = q[n.axis] - n.split;
    if (diff < 0) {
      Search(lo, mid, q, k, heap);
      if (heap->size() < k || diff * diff < heap->top().first) Search(mid, hi, q, k, heap);
    } else {
      Search(mid, hi, q, k, heap);
      if (heap->size() < k || diff * diff < heap->top().first) Search(lo, mid, q, k, heap);
    }
  }
  const std::vector<float>* pts_;
  int dim_;
  std::vector<uint32_t> idx_;
  std::map<uint64_t, Node> nodes_;
};

// Matches every vertex of `orig` to the vertex of `dec` (same frame count) with the nearest
// whole trajectory: candidates are the k nearest in a feature space of positions at a few
// frames (frame 0 among them), then the full trajectory decides.
std::vector<uint32_t> MatchByTrajectory(const DynamicMesh& orig, const DynamicMesh& dec) {
  const uint32_t F = orig.frame_count;
  std::vector<uint32_t> fs_;
  const uint32_t nf = std::min<uint32_t>(F, 6);
  for (uint32_t i = 0; i < nf; ++i) fs_.push_back(nf == 1 ? 0 : uint32_t(uint64_t(i) * (F - 1) / (nf - 1)));
  const int D = int(nf) * 3;
  auto features = [&](const DynamicMesh& m) {
    std::vector<float> f(size_t(m.vertex_count) * D);
    for (uint32_t v = 0; v < m.vertex_count; ++v)
      for (uint32_t i = 0; i < nf; ++i)
        for (int a = 0; a < 3; ++a) f[size_t(v) * D + i * 3 + a] = m.frame(fs_[i])[v * 3 + a];
    return f;
  };
  std::vector<float> fd = features(dec), fo = features(orig);
  KdTree tree(&fd, D);
  std::vector<uint32_t> map(orig.vertex_count);
  std::vector<std::pair<float, uint32_t>> cand;
  for (uint32_t v = 0; v < orig.vertex_count; ++v) {
    tree.Query(&fo[size_t(v) * D], 8, &cand);
    double best = 1e300;
    uint32_t bu = cand.empty() ? 0 : cand[0].second;
    for (auto& c : cand) {
      double d2 = 0;
      for (uint32_t f = 0; f < F && d2 < best; ++f) {
        const float* a = orig.frame(f) + size_t(v) * 3;
        const float* b = dec.frame(f) + size_t(c.second) * 3;
        for (int k = 0; k < 3; ++k) d2 += double(a[k] - b[k]) * double(a[k] - b[k]);
      }
      if (d2 < best) {
        best = d2;
        bu = c.second;
      }
    }
    map[v] = bu;
  }
  return map;
}

// The decoded sequence in the original vertex order and connectivity.
DynamicMesh Remap(const DynamicMesh& orig, const DynamicMesh& dec, const std::vector<uint32_t>& map) {
  DynamicMesh r;
  r.vertex_count = orig.vertex_count;
  r.frame_count = orig.frame_count;
  r.triangles = orig.triangles;
  r.positions.resize(orig.positions.size());
  for (uint32_t f = 0; f < orig.frame_count; ++f)
    for (uint32_t v = 0; v < orig.vertex_count; ++v)
      for (int a = 0; a < 3; ++a) r.frame(f)[v * 3 + a] = dec.frame(f)[size_t(map[v]) * 3 + a];
  return r;
}

// Errors by the project's metrics. The RMS surface distance (the slow part) is computed over
// `surface_frames` evenly spaced frames (0: every frame; < 0: not at all).
int g_surface_frames = -1;

DynamicMesh SubsampleFrames(const DynamicMesh& m, uint32_t n) {
  DynamicMesh r;
  r.vertex_count = m.vertex_count;
  r.triangles = m.triangles;
  n = std::min(n, m.frame_count);
  for (uint32_t i = 0; i < n; ++i) {
    uint32_t f = n == 1 ? 0 : uint32_t(uint64_t(i) * (m.frame_count - 1) / (n - 1));
    r.positions.insert(r.positions.end(), m.frame(f), m.frame(f) + size_t(m.vertex_count) * 3);
  }
  r.frame_count = n;
  return r;
}

json ErrorJson(const DynamicMesh& orig, const DynamicMesh& dec) {
  ErrorReport er;
  Check(CompareSequences(orig, dec, &er, g_surface_frames == 0), "compare");
  uint32_t surface_frames = g_surface_frames == 0 ? orig.frame_count : uint32_t(std::max(g_surface_frames, 0));
  if (g_surface_frames > 0) {
    ErrorReport es;
    Check(CompareSequences(SubsampleFrames(orig, surface_frames), SubsampleFrames(dec, surface_frames), &es, true),
          "compare surface");
    er.rms_surface = es.rms_surface;
    surface_frames = std::min(surface_frames, orig.frame_count);
  }
  json j;
  j["kg"] = er.kg_error;
  j["max_error"] = er.max_error;
  j["max_error_abs"] = er.max_error_abs;
  j["rms_surface"] = er.rms_surface >= 0 ? json(er.rms_surface) : json(nullptr);
  j["rms_surface_frames"] = er.rms_surface >= 0 ? surface_frames : 0;
  j["bbox_diagonal"] = er.bbox_diagonal;
  return j;
}

// ---------------------------------------------------------------------------------------------
// glTF reading (own, on nlohmann json): buffers from .glb / files / data URIs, buffer views
// decoded from EXT_meshopt_compression, accessors to float (normalized integers, sparse),
// node transforms, morph weight animation sampling.

std::vector<uint8_t> Base64(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v = val(c);
    if (v < 0) continue;
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t((acc >> bits) & 0xff));
    }
  }
  return out;
}

struct Gltf {
  json j;
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<std::vector<uint8_t>> views;  // decoded bytes of every buffer view
  double meshopt_seconds = 0;               // one decode of all compressed views
  size_t compressed_views = 0;
};

const json* Ext(const json& o, const char* a, const char* b = nullptr) {
  if (!o.contains("extensions")) return nullptr;
  const json& e = o["extensions"];
  if (e.contains(a)) return &e[a];
  if (b && e.contains(b)) return &e[b];
  return nullptr;
}

// Decodes every compressed buffer view once; returns false on a meshopt error.
bool DecodeViews(Gltf* g, std::string* err) {
  const json& bvs = g->j.value("bufferViews", json::array());
  g->views.assign(bvs.size(), {});
  g->compressed_views = 0;
  for (size_t i = 0; i < bvs.size(); ++i) {
    const json& bv = bvs[i];
    const json* mx = Ext(bv, "EXT_meshopt_compression", "KHR_meshopt_compression");
    if (mx) {
      const auto& src = g->buffers.at((*mx)["buffer"].get<size_t>());
      size_t off = mx->value("byteOffset", size_t(0)), len = (*mx)["byteLength"].get<size_t>();
      size_t count = (*mx)["count"].get<size_t>(), stride = (*mx)["byteStride"].get<size_t>();
      std::string mode = (*mx)["mode"].get<std::string>(), filter = mx->value("filter", std::string("NONE"));
      if (off + len > src.size()) {
        *err = "bufferView " + std::to_string(i) + ": compressed range outside its buffer";
        return false;
      }
      std::vector<uint8_t>& dst = g->views[i];
      dst.resize(count * stride);
      int rc = 0;
      if (mode == "ATTRIBUTES") {
        rc = meshopt_decodeVertexBuffer(dst.data(), count, stride, src.data() + off, len);
        if (rc == 0 && filter == "OCTAHEDRAL") meshopt_decodeFilterOct(dst.data(), count, stride);
        if (rc == 0 && filter == "QUATERNION") meshopt_decodeFilterQuat(dst.data(), count, stride);
        if (rc == 0 && filter == "EXPONENTIAL") meshopt_decodeFilterExp(dst.data(), count, stride);
      } else if (mode == "TRIANGLES") {
        rc = meshopt_decodeIndexBuffer(dst.data(), count, stride, src.data() + off, len);
      } else if (mode == "INDICES") {
        rc = meshopt_decodeIndexSequence(dst.data(), count, stride, src.data() + off, len);
      } else {
        *err = "bufferView " + std::to_string(i) + ": unknown meshopt mode " + mode;
        return false;
      }
      if (rc != 0) {
        *err = "bufferView " + std::to_string(i) + ": meshopt decode failed (" + std::to_string(rc) +
               "; mode " + mode + ", stream version byte 0x" +
               [&] { char b[8]; std::snprintf(b, sizeof b, "%02x", len ? src[off] : 0); return std::string(b); }() + ")";
        return false;
      }
      ++g->compressed_views;
    } else {
      const auto& src = g->buffers.at(bv["buffer"].get<size_t>());
      size_t off = bv.value("byteOffset", size_t(0)), len = bv["byteLength"].get<size_t>();
      if (off + len > src.size()) {
        *err = "bufferView " + std::to_string(i) + " outside its buffer";
        return false;
      }
      g->views[i].assign(src.begin() + long(off), src.begin() + long(off + len));
    }
  }
  return true;
}

void LoadGltf(const std::string& path, Gltf* g) {
  std::vector<uint8_t> bytes = ReadFile(path);
  std::vector<uint8_t> bin;
  bool have_bin = false;
  if (bytes.size() >= 20 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    size_t p = 12;
    std::string js;
    while (p + 8 <= bytes.size()) {
      uint32_t len, type;
      std::memcpy(&len, &bytes[p], 4);
      std::memcpy(&type, &bytes[p + 4], 4);
      if (p + 8 + len > bytes.size()) Die(path + ": truncated GLB chunk");
      if (type == 0x4E4F534A) js.assign(reinterpret_cast<char*>(&bytes[p + 8]), len);
      if (type == 0x004E4942) {
        bin.assign(bytes.begin() + long(p + 8), bytes.begin() + long(p + 8 + len));
        have_bin = true;
      }
      p += 8 + ((len + 3) & ~3u);
    }
    g->j = json::parse(js);
  } else {
    g->j = json::parse(bytes.begin(), bytes.end());
  }
  const fs::path dir = fs::path(path).parent_path();
  const json& bufs = g->j.value("buffers", json::array());
  for (size_t i = 0; i < bufs.size(); ++i) {
    const json& b = bufs[i];
    if (!b.contains("uri")) {
      if (i == 0 && have_bin) {
        g->buffers.push_back(bin);
      } else {
        g->buffers.emplace_back(b.value("byteLength", size_t(0)), 0);  // meshopt fallback buffer
      }
      continue;
    }
    std::string uri = b["uri"].get<std::string>();
    if (uri.compare(0, 5, "data:") == 0) {
      g->buffers.push_back(Base64(uri.substr(uri.find(',') + 1)));
    } else {
      g->buffers.push_back(ReadFile((dir / uri).string()));
    }
  }
  std::string err;
  if (!DecodeViews(g, &err)) Die(path + ": " + err);
}

int ComponentCount(const std::string& type) {
  static const std::map<std::string, int> n = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
                                               {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
  return n.at(type);
}

int ComponentSize(int ct) {
  switch (ct) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    default: return 4;
  }
}

float ReadComponent(const uint8_t* p, int ct, bool normalized) {
  switch (ct) {
    case 5120: { int8_t v; std::memcpy(&v, p, 1); return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v); }
    case 5121: { uint8_t v = *p; return normalized ? float(v) / 255.0f : float(v); }
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v); }
    case 5123: { uint16_t v; std::memcpy(&v, p, 2); return normalized ? float(v) / 65535.0f : float(v); }
    case 5125: { uint32_t v; std::memcpy(&v, p, 4); return float(v); }
    default: { float v; std::memcpy(&v, p, 4); return v; }
  }
}

// Accessor as floats (count * components), normalized integers mapped per the spec.
std::vector<float> ReadAccessor(const Gltf& g, int index, int* comps = nullptr) {
  const json& a = g.j["accessors"].at(size_t(index));
  const size_t count = a["count"].get<size_t>();
  const int nc = ComponentCount(a["type"].get<std::string>()), ct = a["componentType"].get<int>();
  const bool norm = a.value("normalized", false);
  if (comps) *comps = nc;
  std::vector<float> out(count * nc, 0.0f);
  auto read_view = [&](int view, size_t off, size_t n, int ctype, int ncomp, bool nrm, float* dst) {
    const auto& bytes = g.views.at(size_t(view));
    size_t stride = g.j["bufferViews"][size_t(view)].value("byteStride", size_t(0));
    if (stride == 0) stride = size_t(ComponentSize(ctype)) * ncomp;
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < ncomp; ++c) {
        size_t at = off + i * stride + size_t(c) * ComponentSize(ctype);
        if (at + ComponentSize(ctype) > bytes.size()) Die("accessor " + std::to_string(index) + " outside its view");
        dst[i * ncomp + c] = ReadComponent(&bytes[at], ctype, nrm);
      }
  };
  if (a.contains("bufferView"))
    read_view(a["bufferView"].get<int>(), a.value("byteOffset", size_t(0)), count, ct, nc, norm, out.data());
  if (a.contains("sparse")) {
    const json& s = a["sparse"];
    size_t n = s["count"].get<size_t>();
    std::vector<float> idx(n), val(n * nc);
    read_view(s["indices"]["bufferView"].get<int>(), s["indices"].value("byteOffset", size_t(0)), n,
              s["indices"]["componentType"].get<int>(), 1, false, idx.data());
    read_view(s["values"]["bufferView"].get<int>(), s["values"].value("byteOffset", size_t(0)), n, ct, nc, norm,
              val.data());
    for (size_t i = 0; i < n; ++i)
      for (int c = 0; c < nc; ++c) out[size_t(idx[i]) * nc + c] = val[i * nc + c];
  }
  return out;
}

std::vector<uint32_t> ReadIndices(const Gltf& g, const json& prim, size_t vertex_count) {
  std::vector<uint32_t> out;
  if (prim.contains("indices")) {
    // Exact integers: read directly (floats would lose precision above 2^24).
    const json& a = g.j["accessors"][prim["indices"].get<size_t>()];
    size_t count = a["count"].get<size_t>();
    int ct = a["componentType"].get<int>(), cs = ComponentSize(ct);
    const auto& bytes = g.views.at(a["bufferView"].get<size_t>());
    size_t off = a.value("byteOffset", size_t(0));
    out.resize(count);
    for (size_t i = 0; i < count; ++i) {
      uint32_t v = 0;
      std::memcpy(&v, &bytes.at(off + i * cs), size_t(cs));
      out[i] = v;
    }
  } else {
    for (size_t i = 0; i < vertex_count; ++i) out.push_back(uint32_t(i));
  }
  int mode = prim.value("mode", 4);
  if (mode == 4) return out;
  std::vector<uint32_t> tri;
  if (mode == 5)
    for (size_t i = 2; i < out.size(); ++i) {
      if (i % 2) tri.insert(tri.end(), {out[i - 1], out[i - 2], out[i]});
      else tri.insert(tri.end(), {out[i - 2], out[i - 1], out[i]});
    }
  if (mode == 6)
    for (size_t i = 2; i < out.size(); ++i) tri.insert(tri.end(), {out[0], out[i - 1], out[i]});
  return tri;
}

using Mat4 = std::array<double, 16>;  // column-major as glTF

Mat4 Identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}; }

Mat4 Mul(const Mat4& a, const Mat4& b) {
  Mat4 r{};
  for (int c = 0; c < 4; ++c)
    for (int rr = 0; rr < 4; ++rr) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + rr] * b[c * 4 + k];
      r[c * 4 + rr] = s;
    }
  return r;
}

Mat4 LocalMatrix(const json& n) {
  if (n.contains("matrix")) {
    Mat4 m;
    for (int i = 0; i < 16; ++i) m[i] = n["matrix"][i].get<double>();
    return m;
  }
  double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1};
  if (n.contains("translation")) for (int i = 0; i < 3; ++i) t[i] = n["translation"][i].get<double>();
  if (n.contains("rotation")) for (int i = 0; i < 4; ++i) q[i] = n["rotation"][i].get<double>();
  if (n.contains("scale")) for (int i = 0; i < 3; ++i) s[i] = n["scale"][i].get<double>();
  double x = q[0], y = q[1], z = q[2], w = q[3];
  double R[9] = {1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
                 2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
                 2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)};  // column-major
  Mat4 m = Identity();
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m[c * 4 + r] = R[c * 3 + r] * s[c];
  for (int i = 0; i < 3; ++i) m[12 + i] = t[i];
  return m;
}

// A morph-animated mesh instance: one node with a mesh that has targets.
struct Prim {
  std::vector<float> base;                  // V * 3
  std::vector<std::vector<float>> targets;  // per target V * 3 (POSITION deltas)
  std::vector<uint32_t> tris;
};
struct Instance {
  int node = -1, mesh = -1;
  Mat4 world = Identity();
  std::vector<Prim> prims;
  std::vector<double> default_weights;
};

std::vector<Instance> FindInstances(const Gltf& g) {
  std::vector<Instance> out;
  const json& nodes = g.j.value("nodes", json::array());
  std::function<void(int, const Mat4&)> visit = [&](int ni, const Mat4& parent) {
    const json& n = nodes.at(size_t(ni));
    Mat4 w = Mul(parent, LocalMatrix(n));
    if (n.contains("mesh")) {
      const json& mesh = g.j["meshes"][n["mesh"].get<size_t>()];
      Instance in;
      in.node = ni;
      in.mesh = n["mesh"].get<int>();
      in.world = w;
      size_t nt = 0;
      for (const json& p : mesh["primitives"]) {
        if (p.value("mode", 4) < 4) continue;
        Prim pr;
        pr.base = ReadAccessor(g, p["attributes"]["POSITION"].get<int>());
        pr.tris = ReadIndices(g, p, pr.base.size() / 3);
        if (p.contains("targets"))
          for (const json& t : p["targets"]) {
            if (t.contains("POSITION")) pr.targets.push_back(ReadAccessor(g, t["POSITION"].get<int>()));
            else pr.targets.emplace_back(pr.base.size(), 0.0f);
          }
        nt = std::max(nt, pr.targets.size());
        in.prims.push_back(std::move(pr));
      }
      in.default_weights.assign(nt, 0.0);
      if (mesh.contains("weights"))
        for (size_t i = 0; i < nt && i < mesh["weights"].size(); ++i) in.default_weights[i] = mesh["weights"][i].get<double>();
      if (n.contains("weights"))
        for (size_t i = 0; i < nt && i < n["weights"].size(); ++i) in.default_weights[i] = n["weights"][i].get<double>();
      if (nt > 0) out.push_back(std::move(in));
    }
    if (n.contains("children"))
      for (const json& c : n["children"]) visit(c.get<int>(), w);
  };
  int scene = g.j.value("scene", 0);
  if (g.j.contains("scenes") && !g.j["scenes"].empty()) {
    for (const json& r : g.j["scenes"][size_t(scene)].value("nodes", json::array())) visit(r.get<int>(), Identity());
  } else {
    for (size_t i = 0; i < nodes.size(); ++i) visit(int(i), Identity());
  }
  return out;
}

// Weights of one channel's sampler at time t (n weights).
std::vector<double> SampleWeights(const Gltf& g, const json& sampler, size_t n, double t) {
  std::vector<float> in = ReadAccessor(g, sampler["input"].get<int>());
  std::vector<float> outv = ReadAccessor(g, sampler["output"].get<int>());
  std::string interp = sampler.value("interpolation", std::string("LINEAR"));
  const bool cubic = interp == "CUBICSPLINE";
  auto value = [&](size_t k, size_t i) -> double {
    return cubic ? outv[(k * 3 + 1) * n + i] : outv[k * n + i];
  };
  std::vector<double> w(n);
  size_t K = in.size();
  if (K == 0) return w;
  if (t <= in[0] || K == 1) {
    for (size_t i = 0; i < n; ++i) w[i] = value(0, i);
    return w;
  }
  if (t >= in[K - 1]) {
    for (size_t i = 0; i < n; ++i) w[i] = value(K - 1, i);
    return w;
  }
  size_t k = size_t(std::upper_bound(in.begin(), in.end(), float(t)) - in.begin()) - 1;
  // Exact keyframe: take it (avoids float rounding of u).
  if (double(in[k]) == t || interp == "STEP") {
    for (size_t i = 0; i < n; ++i) w[i] = value(k, i);
    return w;
  }
  double t0 = in[k], t1 = in[k + 1], dt = t1 - t0, u = (t - t0) / dt;
  for (size_t i = 0; i < n; ++i) {
    if (cubic) {
      double p0 = value(k, i), p1 = value(k + 1, i);
      double m0 = dt * outv[(k * 3 + 2) * n + i], m1 = dt * outv[((k + 1) * 3 + 0) * n + i];
      double u2 = u * u, u3 = u2 * u;
      w[i] = (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * m0 + (-2 * u3 + 3 * u2) * p1 + (u3 - u2) * m1;
    } else {
      w[i] = (1 - u) * value(k, i) + u * value(k + 1, i);
    }
  }
  return w;
}

// Frames to bake: (animation index, time) pairs.
using FrameTimes = std::vector<std::pair<int, double>>;

// Every clip in turn at its own keyframes (the union of its weight samplers' inputs).
FrameTimes KeyframeTimes(const Gltf& g) {
  FrameTimes ft;
  const json& anims = g.j.value("animations", json::array());
  for (size_t a = 0; a < anims.size(); ++a) {
    std::vector<float> times;
    for (const json& ch : anims[a]["channels"]) {
      if (ch["target"].value("path", std::string()) != "weights") continue;
      std::vector<float> in = ReadAccessor(g, anims[a]["samplers"][ch["sampler"].get<size_t>()]["input"].get<int>());
      times.insert(times.end(), in.begin(), in.end());
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    for (float t : times) ft.emplace_back(int(a), double(t));
  }
  return ft;
}

// Bakes all morph-animated instances (concatenated, world space) at the given times.
DynamicMesh Bake(const Gltf& g, const FrameTimes& times) {
  std::vector<Instance> inst = FindInstances(g);
  DynamicMesh dm;
  for (const Instance& in : inst)
    for (const Prim& p : in.prims) {
      for (uint32_t i : p.tris) dm.triangles.push_back(i + dm.vertex_count);
      dm.vertex_count += uint32_t(p.base.size() / 3);
    }
  dm.frame_count = uint32_t(times.size());
  dm.positions.reserve(size_t(dm.vertex_count) * 3 * dm.frame_count);
  const json& anims = g.j.value("animations", json::array());
  for (const auto& [anim, t] : times) {
    for (const Instance& in : inst) {
      std::vector<double> w = in.default_weights;
      if (anim >= 0 && size_t(anim) < anims.size())
        for (const json& ch : anims[size_t(anim)]["channels"]) {
          const json& tg = ch["target"];
          if (tg.value("path", std::string()) != "weights" || tg.value("node", -1) != in.node) continue;
          w = SampleWeights(g, anims[size_t(anim)]["samplers"][ch["sampler"].get<size_t>()], w.size(), t);
        }
      for (const Prim& p : in.prims) {
        size_t nv = p.base.size() / 3;
        for (size_t v = 0; v < nv; ++v) {
          double x[3] = {p.base[v * 3], p.base[v * 3 + 1], p.base[v * 3 + 2]};
          for (size_t k = 0; k < p.targets.size() && k < w.size(); ++k)
            if (w[k] != 0)
              for (int a = 0; a < 3; ++a) x[a] += w[k] * p.targets[k][v * 3 + a];
          for (int r = 0; r < 3; ++r) {
            const Mat4& M = in.world;
            double y = M[r] * x[0] + M[4 + r] * x[1] + M[8 + r] * x[2] + M[12 + r];
            dm.positions.push_back(float(y));
          }
        }
      }
    }
  }
  return dm;
}

bool IsGltf(const std::string& p) {
  std::string e = fs::path(p).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ".gltf" || e == ".glb";
}

// ---------------------------------------------------------------------------------------------
// Commands.

int CmdPrepare(const Args& a) {
  if (a.pos.size() != 1 || !a.has("--out")) Die("prepare SEQ_DIR|IN.gltf -o DIR [--frames A:B]");
  uint32_t b, e;
  ParseFrames(a, &b, &e);
  DynamicMesh dm;
  json info;
  if (IsGltf(a.pos[0])) {
    Gltf g;
    LoadGltf(a.pos[0], &g);
    FrameTimes ft = KeyframeTimes(g);
    if (ft.empty()) Die(a.pos[0] + ": no morph weight animation");
    if (e > 0) ft = FrameTimes(ft.begin() + b, ft.begin() + std::min<size_t>(e, ft.size()));
    dm = Bake(g, ft);
    if (dm.vertex_count == 0) Die(a.pos[0] + ": no morph-animated mesh");
    json t = json::array();
    for (auto& [an, tt] : ft) t.push_back({an, tt});
    info["times"] = t;
    fs::path tp = a.get("--out") + ".times.json";
    if (tp.has_parent_path()) fs::create_directories(tp.parent_path());
    std::ofstream(tp) << t.dump();
  } else {
    Check(ReadFrameSequence({a.pos[0]}, &dm, b, e), a.pos[0]);
  }
  Check(WriteFrameSequence(a.get("--out"), dm, "frame", ".obj"), "write");
  info["vertices"] = dm.vertex_count;
  info["frames"] = dm.frame_count;
  info["triangles"] = dm.triangle_count();
  std::printf("%s\n", json({{"prepared", a.get("--out")}, {"vertices", dm.vertex_count}, {"frames", dm.frame_count},
                            {"triangles", dm.triangle_count()}}).dump().c_str());
  return 0;
}

// GLB writer for the vertex-cache export.
struct GlbBuilder {
  json j;
  std::vector<uint8_t> bin;
  int AddView(const void* data, size_t n, int target) {
    while (bin.size() % 4) bin.push_back(0);
    json bv = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", n}};
    if (target) bv["target"] = target;
    const uint8_t* p = static_cast<const uint8_t*>(data);
    bin.insert(bin.end(), p, p + n);
    j["bufferViews"].push_back(bv);
    return int(j["bufferViews"].size() - 1);
  }
  int AddFloats(const float* data, size_t count, const char* type, int nc, bool minmax, int target) {
    int v = AddView(data, count * nc * 4, target);
    json acc = {{"bufferView", v}, {"componentType", 5126}, {"count", count}, {"type", type}};
    if (minmax) {
      std::vector<float> mn(nc, 1e30f), mx(nc, -1e30f);
      for (size_t i = 0; i < count; ++i)
        for (int c = 0; c < nc; ++c) {
          mn[c] = std::min(mn[c], data[i * nc + c]);
          mx[c] = std::max(mx[c], data[i * nc + c]);
        }
      acc["min"] = mn;
      acc["max"] = mx;
    }
    j["accessors"].push_back(acc);
    return int(j["accessors"].size() - 1);
  }
  void Save(const std::string& path) {
    j["buffers"] = json::array({{{"byteLength", bin.size()}}});
    while (bin.size() % 4) bin.push_back(0);
    j["buffers"][0]["byteLength"] = bin.size();
    std::string js = j.dump();
    while (js.size() % 4) js.push_back(' ');
    std::vector<uint8_t> out;
    auto u32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i))); };
    u32(0x46546C67);
    u32(2);
    u32(uint32_t(12 + 8 + js.size() + 8 + bin.size()));
    u32(uint32_t(js.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), js.begin(), js.end());
    u32(uint32_t(bin.size()));
    u32(0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
    WriteBytes(path, out.data(), out.size());
  }
};

int CmdWriteGltf(const Args& a) {
  if (a.pos.size() != 1 || !a.has("--out")) Die("write-gltf SEQ_DIR -o OUT.glb [--fps R]");
  DynamicMesh dm;
  uint32_t b, e;
  ParseFrames(a, &b, &e);
  Check(ReadFrameSequence({a.pos[0]}, &dm, b, e), a.pos[0]);
  const double fps = std::atof(a.get("--fps", "30").c_str());
  const uint32_t V = dm.vertex_count, F = dm.frame_count;
  GlbBuilder gb;
  gb.j["asset"] = {{"version", "2.0"}, {"generator", "morphpack bench/peer_tool (vertex-cache export)"}};
  gb.j["bufferViews"] = json::array();
  gb.j["accessors"] = json::array();
  const float* f0 = dm.frame(0);
  json prim;
  prim["mode"] = 4;
  prim["attributes"]["POSITION"] = gb.AddFloats(f0, V, "VEC3", 3, true, 34962);
  int iv = gb.AddView(dm.triangles.data(), dm.triangles.size() * 4, 34963);
  gb.j["accessors"].push_back({{"bufferView", iv}, {"componentType", 5125}, {"count", dm.triangles.size()}, {"type", "SCALAR"}});
  prim["indices"] = int(gb.j["accessors"].size() - 1);
  prim["targets"] = json::array();
  std::vector<float> delta(size_t(V) * 3);
  for (uint32_t f = 0; f < F; ++f) {
    const float* p = dm.frame(f);
    for (size_t i = 0; i < delta.size(); ++i) delta[i] = p[i] - f0[i];
    prim["targets"].push_back({{"POSITION", gb.AddFloats(delta.data(), V, "VEC3", 3, true, 34962)}});
  }
  std::string name = BaseName(a.pos[0]);
  gb.j["meshes"] = json::array({{{"name", name}, {"primitives", json::array({prim})}, {"weights", std::vector<double>(F, 0.0)}}});
  gb.j["nodes"] = json::array({{{"name", name}, {"mesh", 0}}});
  gb.j["scenes"] = json::array({{{"nodes", {0}}}});
  gb.j["scene"] = 0;
  std::vector<float> times(F), weights(size_t(F) * F, 0.0f);
  for (uint32_t f = 0; f < F; ++f) {
    times[f] = float(f / fps);
    weights[size_t(f) * F + f] = 1.0f;
  }
  int ti = gb.AddFloats(times.data(), F, "SCALAR", 1, true, 0);
  int wi = gb.AddFloats(weights.data(), weights.size(), "SCALAR", 1, false, 0);
  gb.j["animations"] = json::array(
      {{{"name", name},
        {"samplers", json::array({{{"input", ti}, {"output", wi}, {"interpolation", "LINEAR"}}})},
        {"channels", json::array({{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}})}}});
  gb.Save(a.get("--out"));
  std::printf("%s\n", json({{"written", a.get("--out")}, {"vertices", V}, {"frames", F}, {"fps", fps}}).dump().c_str());
  return 0;
}

int CmdWriteRaw(const Args& a) {
  if (a.pos.size() != 1 || !a.has("--out")) Die("write-raw SEQ_DIR -o OUT.bin");
  DynamicMesh dm;
  Check(ReadFrameSequence({a.pos[0]}, &dm), a.pos[0]);
  std::vector<uint8_t> out(12);
  uint32_t h[3] = {dm.vertex_count, dm.frame_count, dm.triangle_count()};
  std::memcpy(out.data(), h, 12);
  const uint8_t* t = reinterpret_cast<const uint8_t*>(dm.triangles.data());
  out.insert(out.end(), t, t + dm.triangles.size() * 4);
  const uint8_t* p = reinterpret_cast<const uint8_t*>(dm.positions.data());
  out.insert(out.end(), p, p + dm.positions.size() * 4);
  WriteBytes(a.get("--out"), out.data(), out.size());
  std::printf("%s\n", json({{"written", a.get("--out")}, {"bytes", out.size()}, {"vertices", dm.vertex_count},
                            {"frames", dm.frame_count}}).dump().c_str());
  return 0;
}

// Checks that a raw file (after zstd -d) holds exactly the sequence.
int CmdCheckRaw(const Args& a) {
  if (a.pos.size() != 2) Die("check-raw SEQ_DIR RAW.bin");
  DynamicMesh dm;
  Check(ReadFrameSequence({a.pos[0]}, &dm), a.pos[0]);
  std::vector<uint8_t> bytes = ReadFile(a.pos[1]);
  size_t expect = 12 + dm.triangles.size() * 4 + dm.positions.size() * 4;
  bool same = bytes.size() == expect &&
              std::memcmp(bytes.data() + 12 + dm.triangles.size() * 4, dm.positions.data(), dm.positions.size() * 4) == 0;
  DynamicMesh dec = dm;
  if (bytes.size() == expect) std::memcpy(dec.positions.data(), bytes.data() + 12 + dm.triangles.size() * 4, dm.positions.size() * 4);
  json j = ErrorJson(dm, dec);
  j["identical"] = same;
  std::printf("%s\n", j.dump().c_str());
  return same ? 0 : 1;
}

int CmdEvalDraco(const Args& a) {
  if (a.pos.size() != 2) Die("eval-draco SEQ_DIR DRC_DIR [--surface] [--reps N]");
  DynamicMesh orig;
  Check(ReadFrameSequence({a.pos[0]}, &orig), a.pos[0]);
  std::vector<std::string> files;
  for (const auto& de : fs::directory_iterator(a.pos[1]))
    if (de.path().extension() == ".drc") files.push_back(de.path().string());
  NaturalSort(&files);
  if (files.size() != orig.frame_count)
    Die(a.pos[1] + ": " + std::to_string(files.size()) + " .drc files for " + std::to_string(orig.frame_count) + " frames");
  std::vector<std::vector<uint8_t>> data;
  size_t total = 0;
  for (const auto& f : files) {
    data.push_back(ReadFile(f));
    total += data.back().size();
  }
  // What a loader calls per frame: decode the buffer to a mesh, read positions as floats.
  const int reps = std::atoi(a.get("--reps", "5").c_str());
  std::vector<double> times;
  std::vector<std::vector<float>> frames(files.size());
  for (int r = 0; r < reps; ++r) {
    double t0 = Now();
    for (size_t f = 0; f < data.size(); ++f) {
      draco::DecoderBuffer buf;
      buf.Init(reinterpret_cast<const char*>(data[f].data()), data[f].size());
      draco::Decoder dec;
      auto so = dec.DecodeMeshFromBuffer(&buf);
      if (!so.ok()) Die(files[f] + ": draco decode failed: " + so.status().error_msg_string());
      std::unique_ptr<draco::Mesh> mesh = std::move(so).value();
      const draco::PointAttribute* pa = mesh->GetNamedAttribute(draco::GeometryAttribute::POSITION);
      if (!pa) Die(files[f] + ": no POSITION");
      std::vector<float>& out = frames[f];
      out.resize(size_t(mesh->num_points()) * 3);
      for (draco::PointIndex i(0); i < mesh->num_points(); ++i)
        pa->ConvertValue<float, 3>(pa->mapped_index(i), &out[size_t(i.value()) * 3]);
    }
    times.push_back(Now() - t0);
  }
  // Per-frame matching. Draco's encoder reorders points by its connectivity traversal and can
  // merge coincident points frame by frame. Nearest decoded point per frame is exact on a
  // lossless round trip, but at coarse quantization it can pick a neighbour's point and
  // understate the error. So: the frames with the most common point count vote for one
  // mapping (per vertex, the most frequent nearest point); those frames use it (it is the true
  // correspondence when the traversal order repeats), unless it is implausible for a frame
  // (error above 4x the nearest-point error), which then keeps the nearest-point mapping.
  DynamicMesh rem = orig;
  size_t min_points = SIZE_MAX, max_points = 0;
  std::map<size_t, uint32_t> count_frames;
  for (const auto& pts : frames) {
    min_points = std::min(min_points, pts.size() / 3);
    max_points = std::max(max_points, pts.size() / 3);
    ++count_frames[pts.size() / 3];
  }
  size_t modal = 0;
  uint32_t modal_n = 0;
  for (auto [c, n] : count_frames)
    if (n > modal_n) {
      modal = c;
      modal_n = n;
    }
  const uint32_t V = orig.vertex_count;
  std::vector<std::vector<uint32_t>> nearest(orig.frame_count, std::vector<uint32_t>(V));
  std::vector<std::pair<float, uint32_t>> nn;
  for (uint32_t f = 0; f < orig.frame_count; ++f) {
    KdTree tree(&frames[f], 3);
    for (uint32_t v = 0; v < V; ++v) {
      tree.Query(orig.frame(f) + size_t(v) * 3, 1, &nn);
      nearest[f][v] = nn[0].second;
    }
  }
  std::vector<uint32_t> consensus(V);
  {
    std::vector<uint32_t> votes;
    for (uint32_t v = 0; v < V; ++v) {
      votes.clear();
      for (uint32_t f = 0; f < orig.frame_count; ++f)
        if (frames[f].size() / 3 == modal) votes.push_back(nearest[f][v]);
      std::sort(votes.begin(), votes.end());
      uint32_t best = votes.empty() ? 0 : votes[0], run = 0, best_run = 0;
      for (size_t i = 0; i < votes.size(); ++i) {
        run = (i > 0 && votes[i] == votes[i - 1]) ? run + 1 : 1;
        if (run > best_run) {
          best_run = run;
          best = votes[i];
        }
      }
      consensus[v] = best;
    }
  }
  uint32_t consensus_frames = 0, differing = 0;
  for (uint32_t f = 0; f < orig.frame_count; ++f) {
    const std::vector<float>& pts = frames[f];
    const std::vector<uint32_t>* use = &nearest[f];
    if (pts.size() / 3 == modal) {
      double e_near = 0, e_cons = 0;
      for (uint32_t v = 0; v < V; ++v)
        for (int k = 0; k < 3; ++k) {
          double o = orig.frame(f)[v * 3 + k];
          e_near += std::pow(o - pts[size_t(nearest[f][v]) * 3 + k], 2);
          e_cons += std::pow(o - pts[size_t(consensus[v]) * 3 + k], 2);
        }
      if (e_cons <= 16.0 * e_near + 1e-30) {  // squared errors: 4x in distance
        use = &consensus;
        ++consensus_frames;
        for (uint32_t v = 0; v < V; ++v) differing += consensus[v] != nearest[f][v];
      }
    }
    for (uint32_t v = 0; v < V; ++v)
      for (int k = 0; k < 3; ++k) rem.frame(f)[v * 3 + k] = pts[size_t((*use)[v]) * 3 + k];
  }
  // The nearest-point-only figure, for comparison.
  DynamicMesh rem_near = orig;
  for (uint32_t f = 0; f < orig.frame_count; ++f)
    for (uint32_t v = 0; v < V; ++v)
      for (int k = 0; k < 3; ++k) rem_near.frame(f)[v * 3 + k] = frames[f][size_t(nearest[f][v]) * 3 + k];
  const double kg_nearest = KGError(orig, rem_near);
  json j = ErrorJson(orig, rem);
  j["method"] = "draco";
  j["tag"] = a.get("--tag");
  j["bytes"] = total;
  j["bpfv"] = 8.0 * double(total) / (double(orig.frame_count) * orig.vertex_count);
  j["decode_s"] = Median(times);
  j["decode_reps"] = reps;
  j["kg_nearest_point_matching"] = kg_nearest;
  j["consensus_frames"] = consensus_frames;
  j["consensus_vs_nearest_differing"] = differing;
  j["decoded_points_min"] = min_points;
  j["decoded_points_max"] = max_points;
  j["vertices"] = orig.vertex_count;
  j["frames"] = orig.frame_count;
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int CmdEvalGltf(const Args& a) {
  if (a.pos.size() != 2) Die("eval-gltf SEQ_DIR OUT.glb [--times-of SRC.gltf.times.json | --fps R] [--surface]");
  DynamicMesh orig;
  Check(ReadFrameSequence({a.pos[0]}, &orig), a.pos[0]);
  Gltf g;
  LoadGltf(a.pos[1], &g);
  // Decode time of the loader's call: meshopt decode (+ filters) of every compressed view.
  const int reps = std::atoi(a.get("--reps", "5").c_str());
  std::vector<double> times;
  for (int r = 0; r < reps; ++r) {
    std::string err;
    double t0 = Now();
    if (!DecodeViews(&g, &err)) Die(err);
    times.push_back(Now() - t0);
  }
  FrameTimes ft;
  if (a.has("--times-of")) {
    json t = json::parse(std::ifstream(a.get("--times-of")));
    for (const json& e : t) ft.emplace_back(e[0].get<int>(), e[1].get<double>());
  } else {
    const double fps = std::atof(a.get("--fps", "30").c_str());
    for (uint32_t f = 0; f < orig.frame_count; ++f) ft.emplace_back(0, double(float(f / fps)));
  }
  DynamicMesh dec = Bake(g, ft);
  if (dec.frame_count != orig.frame_count) Die("frame count differs");
  if (a.has("--ref-gltf")) {
    // Matching check: the reference is the bake of the uncompressed input glTF itself, so a
    // lossless round trip must give exactly zero error (no float rounding of base + delta).
    Gltf rg;
    LoadGltf(a.get("--ref-gltf"), &rg);
    orig = Bake(rg, ft);
  }
  std::vector<uint32_t> map = MatchByTrajectory(orig, dec);
  DynamicMesh rem = Remap(orig, dec, map);
  json j = ErrorJson(orig, rem);
  size_t file_bytes = fs::file_size(a.pos[1]);
  j["method"] = "gltfpack";
  j["tag"] = a.get("--tag");
  j["bytes"] = file_bytes;
  j["bpfv"] = 8.0 * double(file_bytes) / (double(orig.frame_count) * orig.vertex_count);
  j["decode_s"] = Median(times);
  j["decode_reps"] = reps;
  j["compressed_views"] = g.compressed_views;
  j["decoded_vertices"] = dec.vertex_count;
  j["vertices"] = orig.vertex_count;
  j["frames"] = orig.frame_count;
  // What gltfpack wrote for positions and targets (for the page).
  std::vector<Instance> inst = FindInstances(g);
  if (!inst.empty()) {
    const json& mesh = g.j["meshes"][size_t(inst[0].mesh)];
    const json& p = mesh["primitives"][0];
    const json& pa = g.j["accessors"][p["attributes"]["POSITION"].get<size_t>()];
    j["position_type"] = {pa["componentType"], pa.value("normalized", false)};
    if (p.contains("targets") && !p["targets"].empty()) {
      const json& ta = g.j["accessors"][p["targets"][0]["POSITION"].get<size_t>()];
      j["target_type"] = {ta["componentType"], ta.value("normalized", false)};
    }
    j["node_transform"] = inst[0].world;
  }
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int CmdEvalFrames(const Args& a) {
  if (a.pos.size() != 2) Die("eval-frames SEQ_DIR CAND_DIR [--match] [--surface]");
  DynamicMesh orig, cand;
  Check(ReadFrameSequence({a.pos[0]}, &orig), a.pos[0]);
  Check(ReadFrameSequence({a.pos[1]}, &cand), a.pos[1]);
  if (a.has("--match")) cand = Remap(orig, cand, MatchByTrajectory(orig, cand));
  json j = ErrorJson(orig, cand);
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

int CmdMpk(const Args& a) {
  if (a.pos.size() != 1) Die("mpk SEQ_DIR [--kg E]... [--levels N] [--surface] [--reps N]");
  DynamicMesh mesh;
  Check(ReadFrameSequence({a.pos[0]}, &mesh), a.pos[0]);
  std::vector<double> kgs;
  for (const std::string& s : a.all("--kg")) kgs.push_back(std::atof(s.c_str()));
  if (kgs.empty()) kgs.push_back(0.1428);
  const int levels = std::atoi(a.get("--levels", "-1").c_str());
  const int reps = std::atoi(a.get("--reps", "5").c_str());
  const long conn = DracoConnectivityBytes(mesh.triangles, mesh.vertex_count);
  const double fv = double(mesh.frame_count) * mesh.vertex_count;
  for (double kg : kgs) {
    EncoderOptions o;
    o.target_kg = kg;
    o.max_levels = levels;
    // As `pack --required` ships it: the triangles in the CONNECTIVITY section, so the timed
    // decode below includes decoding them (spec A.15).
    o.connectivity_in_stream = true;
    EncodeResult res;
    double t0 = Now();
    Check(Encode(mesh, o, &res), "encode");
    const double enc_wall = Now() - t0;
    const uint32_t K = res.stats.basis_count, F = mesh.frame_count, V = mesh.vertex_count;
    std::vector<float> mean(3 * size_t(F)), basis(mean.size() * K), coef(size_t(V) * K), pos(size_t(V) * 3);
    auto decode = [&](bool positions) {
      mpk_decoder* dec = nullptr;
      if (mpk_decoder_create(res.sections[0].bytes.data(), res.sections[0].bytes.size(), nullptr, 0, &dec) != MPK_OK)
        Die("mpk_decoder_create failed");
      for (size_t i = 1; i < res.sections.size(); ++i)
        if (mpk_decoder_add_section(dec, res.sections[i].bytes.data(), res.sections[i].bytes.size()) != MPK_OK)
          Die(std::string("mpk_decoder_add_section: ") + mpk_decoder_last_message(dec));
      if (positions) {
        for (uint32_t f = 0; f < F; ++f) mpk_decoder_get_positions(dec, f, pos.data(), 3);
      } else {
        mpk_decoder_get_basis(dec, mean.data(), basis.data());
        mpk_decoder_get_coefficients(dec, coef.data(), K);
      }
      mpk_decoder_destroy(dec);
    };
    std::vector<double> t_gpu, t_pos;
    for (int r = 0; r < reps; ++r) {
      double t1 = Now();
      decode(false);
      t_gpu.push_back(Now() - t1);
      t1 = Now();
      decode(true);
      t_pos.push_back(Now() - t1);
    }
    DynamicMesh decoded;
    Check(DecodeSections(res.sections, {}, mesh.vertex_count, &decoded), "decode");
    // The decoded vertices are in the stream's order: compare with the source in that order.
    DynamicMesh source = RenumberVertices(mesh, res.vertex_order);
    source.triangles = res.triangles;
    json j = ErrorJson(source, decoded);
    const size_t own_conn = res.stats.connectivity_bytes;
    const size_t stream = res.stats.total_bytes() - own_conn;  // codec sections without CONNECTIVITY
    const size_t container = PackContainer(mesh, res).size();
    j["method"] = levels == 0 ? "morphpack-levels0" : "morphpack";
    j["target_kg"] = kg;
    j["levels_option"] = levels;
    j["stream_bytes"] = stream;
    j["bpfv"] = 8.0 * double(stream) / fv;
    j["conn_bytes"] = own_conn;      // the CONNECTIVITY section
    j["draco_conn_bytes"] = conn;    // Draco's edgebreaker on the same triangles, for reference
    j["bpfv_with_conn"] = 8.0 * double(stream + own_conn) / fv;
    j["container_bytes"] = container;
    j["bpfv_container"] = 8.0 * double(container) / fv;
    j["basis_count"] = K;
    j["level_count"] = res.stats.level_count;
    j["step"] = res.stats.step;
    j["encode_s"] = enc_wall;
    j["decode_s"] = Median(t_gpu);
    j["decode_positions_s"] = Median(t_pos);
    j["decode_reps"] = reps;
    j["peak_rss_mib"] = PeakRssMiB();
    j["vertices"] = V;
    j["frames"] = F;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  return 0;
}

// The decode a loader makes of the file `morphpack pack --required` ships: each mesh's
// EXT_morph_pca_compression sections from their buffer views (spec section 4: HEADER,
// CONNECTIVITY, BASIS, GROUPING, COARSE, LEVEL n..1), through mpk_decoder_* to basis and
// coefficients. A mesh whose stream carries no CONNECTIVITY section (its triangles come from
// the glTF accessors and vertex maps) is counted as skipped, not timed.
int CmdMpkGlb(const Args& a) {
  if (a.pos.size() != 1) Die("mpk-glb FILE.glb [--reps N]");
  Gltf g;
  LoadGltf(a.pos[0], &g);
  const int reps = std::max(1, std::atoi(a.get("--reps", "5").c_str()));
  std::vector<double> times(size_t(reps), 0.0);
  size_t timed = 0, skipped = 0;
  const json meshes = g.j.value("meshes", json::array());
  for (const json& m : meshes) {
    const json* ext = Ext(m, "EXT_morph_pca_compression");
    if (ext == nullptr) continue;
    const json& sec = (*ext)["sections"];
    if (!sec.contains("connectivity")) {
      skipped++;
      continue;
    }
    std::vector<const std::vector<uint8_t>*> parts;
    auto view = [&](const json& id) {
      const size_t i = id.get<size_t>();
      if (i >= g.views.size()) Die(a.pos[0] + ": section buffer view " + std::to_string(i) + " does not exist");
      parts.push_back(&g.views[i]);
    };
    for (const char* name : {"header", "connectivity", "basis", "grouping", "coarse"}) view(sec[name]);
    for (const json& id : sec.value("levels", json::array())) view(id);
    const uint32_t K = (*ext)["basisCount"].get<uint32_t>(), F = (*ext)["frameCount"].get<uint32_t>(),
                   V = (*ext)["vertexCount"].get<uint32_t>();
    std::vector<float> mean(3 * size_t(F)), basis(mean.size() * K), coef(size_t(V) * K);
    for (int r = 0; r < reps; ++r) {
      const double t0 = Now();
      mpk_decoder* dec = nullptr;
      if (mpk_decoder_create(parts[0]->data(), parts[0]->size(), nullptr, 0, &dec) != MPK_OK)
        Die(a.pos[0] + ": mpk_decoder_create failed");
      for (size_t i = 1; i < parts.size(); ++i)
        if (mpk_decoder_add_section(dec, parts[i]->data(), parts[i]->size()) != MPK_OK)
          Die(a.pos[0] + ": mpk_decoder_add_section: " + mpk_decoder_last_message(dec));
      if (mpk_decoder_get_basis(dec, mean.data(), basis.data()) != MPK_OK ||
          mpk_decoder_get_coefficients(dec, coef.data(), K) != MPK_OK)
        Die(a.pos[0] + ": the decoded stream has no basis or coefficients");
      mpk_decoder_destroy(dec);
      times[size_t(r)] += Now() - t0;
    }
    timed++;
  }
  json j;
  j["decode_s"] = timed ? json(Median(times)) : json(nullptr);
  j["decode_reps"] = reps;
  j["meshes_timed"] = timed;
  j["meshes_skipped"] = skipped;
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr,
                 "usage: peer_tool prepare|write-gltf|write-raw|check-raw|eval-draco|eval-gltf|eval-frames|mpk|mpk-glb ...\n"
                 "(see the comment at the top of bench/peer_tool.cpp)\n");
    return 2;
  }
  std::string cmd = argv[1];
  Args a = Parse(argc, argv, 2);
  if (a.has("--surface")) g_surface_frames = 0;
  if (a.has("--surface-frames")) g_surface_frames = std::atoi(a.get("--surface-frames").c_str());
  if (cmd == "prepare") return CmdPrepare(a);
  if (cmd == "write-gltf") return CmdWriteGltf(a);
  if (cmd == "write-raw") return CmdWriteRaw(a);
  if (cmd == "check-raw") return CmdCheckRaw(a);
  if (cmd == "eval-draco") return CmdEvalDraco(a);
  if (cmd == "eval-gltf") return CmdEvalGltf(a);
  if (cmd == "eval-frames") return CmdEvalFrames(a);
  if (cmd == "mpk") return CmdMpk(a);
  if (cmd == "mpk-glb") return CmdMpkGlb(a);
  std::fprintf(stderr, "peer_tool: unknown command %s\n", cmd.c_str());
  return 2;
}
