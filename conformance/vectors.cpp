#include "conformance/vectors.hpp"

#include <cmath>
#include <memory>

#include "morphpack/morphpack.h"

namespace morphpack {

uint64_t Fnv1a64(const std::vector<int32_t>& values) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (int32_t v : values) {
    uint32_t u = uint32_t(v);
    for (int i = 0; i < 4; ++i) {
      h ^= (u >> (8 * i)) & 0xFFu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}

namespace {
uint32_t ReadU32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24);
}
}  // namespace

uint64_t Fnv1a64(const std::vector<uint32_t>& values) {
  std::vector<int32_t> same(values.size());
  for (size_t i = 0; i < values.size(); ++i) same[i] = int32_t(values[i]);  // same bytes
  return Fnv1a64(same);
}

Status ComputeExpectation(const std::vector<uint8_t>& container, VectorExpectation* out) {
  // Validate the whole container first; then replay it section by section.
  mpk_decoder* whole = nullptr;
  mpk_result r = mpk_decode_container(container.data(), container.size(), &whole);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, std::string("container: ") + mpk_result_string(r));
  mpk_info info;
  mpk_decoder_get_info(whole, &info);
  mpk_decoder_destroy(whole);
  // Version 2 containers (spec A.10) hold no triangle list: the stream's CONNECTIVITY
  // section carries it, and the hashes start after COARSE all the same.
  const uint32_t version = ReadU32(container, 4);
  const uint32_t T = ReadU32(container, 12), count = ReadU32(container, 16);
  const uint32_t coarse_at = version == 2 ? 4 : 3;
  size_t at = 20;
  std::vector<uint32_t> sizes(count);
  for (auto& s : sizes) {
    s = ReadU32(container, at);
    at += 4;
  }
  std::vector<uint32_t> indices(version == 2 ? 0 : size_t(T) * 3);
  for (auto& i : indices) {
    i = ReadU32(container, at);
    at += 4;
  }
  const uint8_t* p = container.data() + at;
  mpk_decoder* d = nullptr;
  r = mpk_decoder_create(p, sizes[0], indices.empty() ? nullptr : indices.data(), indices.size(), &d);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  p += sizes[0];
  out->vertex_count = info.vertex_count;
  out->frame_count = info.frame_count;
  out->basis_count = info.basis_count;
  out->level_count = info.level_count;
  out->prefix_hashes.clear();
  std::vector<int32_t> q(size_t(info.vertex_count) * info.basis_count);
  for (uint32_t i = 1; i < count; ++i) {
    r = mpk_decoder_add_section(d, p, sizes[i]);
    if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_decoder_last_message(d));
    p += sizes[i];
    if (i >= coarse_at) {  // after COARSE and after every LEVEL
      mpk_decoder_get_quantized(d, q.data(), q.size());
      out->prefix_hashes.push_back(Fnv1a64(q));
    }
  }
  out->quantized = q;
  size_t tri_count = 0;
  mpk_decoder_get_indices(d, nullptr, 0, &tri_count);
  out->triangles.resize(3 * tri_count);
  mpk_decoder_get_indices(d, out->triangles.data(), tri_count, &tri_count);
  out->positions.resize(size_t(info.vertex_count) * 6);
  mpk_decoder_get_positions(d, 0, out->positions.data(), 3);
  mpk_decoder_get_positions(d, info.frame_count - 1, out->positions.data() + size_t(info.vertex_count) * 3, 3);
  // Positions are float sums of K products: allow for a different summation order.
  double peak = 0;
  for (float v : out->positions) peak = std::max(peak, double(std::fabs(v)));
  out->position_tolerance = 1e-5 * std::max(peak, 1.0);
  return Status::Ok();
}

}  // namespace morphpack

// ---------------------------------------------------------------------------------------
// Coverage, extras and replay (conformance/README.md, "File formats").

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "bitstream/section_decoder.h"
#include "coding/basis_decoder.h"
#include "coding/coefficient_model.h"
#include "coding/grouping_shared.h"
#include "entropy/range_decoder.h"
#include "prediction/coarse_prediction.h"
#include "prediction/level_prediction.h"

namespace morphpack {

std::string Hex64(uint64_t v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

namespace {

// The container's fields (A.10), bounds-checked; false if they do not frame the file.
struct ContainerView {
  uint32_t version = 0, V = 0, T = 0, count = 0;
  std::vector<uint32_t> sizes;
  std::vector<uint32_t> indices;
  std::vector<const uint8_t*> sections;
};

bool ParseContainer(const std::vector<uint8_t>& b, ContainerView* c) {
  if (b.size() < 20 || std::memcmp(b.data(), "MPKC", 4) != 0) return false;
  c->version = ReadU32(b, 4);
  c->V = ReadU32(b, 8);
  c->T = ReadU32(b, 12);
  c->count = ReadU32(b, 16);
  if ((c->version != 1 && c->version != 2) || c->count == 0 || c->count > 64) return false;
  size_t at = 20;
  if (b.size() < at + 4ull * c->count) return false;
  uint64_t total = 0;
  for (uint32_t i = 0; i < c->count; ++i, at += 4) {
    c->sizes.push_back(ReadU32(b, at));
    total += c->sizes.back();
  }
  const uint64_t index_bytes = c->version == 1 ? 12ull * c->T : 0;
  if (b.size() - at != index_bytes + total) return false;
  for (uint64_t i = 0; i < index_bytes / 4; ++i, at += 4) c->indices.push_back(ReadU32(b, at));
  for (uint32_t i = 0; i < c->count; ++i) {
    c->sections.push_back(b.data() + at);
    at += c->sizes[i];
  }
  return true;
}

struct DecoderGuard {
  mpk_decoder* d = nullptr;
  ~DecoderGuard() { mpk_decoder_destroy(d); }
};

int64_t BasisPrediction(const int32_t* x, uint32_t f, uint8_t order) {
  if (order == 0 || f == 0) return 0;
  if (order == 1 || f == 1) return x[f - 1];
  return 2 * int64_t(x[f - 1]) - x[f - 2];
}

const char* PredictorName(CoarsePredictor p) {
  switch (p) {
    case CoarsePredictor::kFirst: return "first";
    case CoarsePredictor::kDelta: return "delta";
    case CoarsePredictor::kAverage: return "average";
    case CoarsePredictor::kParallelogram: return "parallelogram";
  }
  return "?";
}

bool IsSubnormal(float x) {
  uint32_t u;
  std::memcpy(&u, &x, 4);
  return (u & 0x7F800000u) == 0 && (u & 0x007FFFFFu) != 0;
}

}  // namespace

Status AnalyzeCoverage(const std::vector<uint8_t>& container, nlohmann::ordered_json* covers) {
  ContainerView c;
  if (!ParseContainer(container, &c)) return Status::Error(StatusCode::kCorrupt, "container framing");
  DecoderGuard whole;
  mpk_result r = mpk_decode_container(container.data(), container.size(), &whole.d);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  StreamHeader h;
  std::string msg;
  if (ReadHeaderSection(c.sections[0], c.sizes[0], &h, &msg) != MPK_OK) return Status::Error(StatusCode::kCorrupt, msg);
  const uint32_t V = h.vertex_count, K = h.basis_count, n = h.level_count;
  const uint32_t extra = h.has_connectivity() ? 1 : 0;
  std::vector<uint32_t> tris(size_t(h.triangle_count) * 3);
  size_t tcount = 0;
  mpk_decoder_get_indices(whole.d, tris.data(), h.triangle_count, &tcount);
  std::vector<int32_t> q(size_t(V) * K);
  mpk_decoder_get_quantized(whole.d, q.data(), q.size());

  nlohmann::ordered_json o;
  o["version"] = std::to_string(h.version_major) + "." + std::to_string(h.version_minor);
  o["connectivitySection"] = h.has_connectivity();
  o["staticTables"] = h.has_static_tables();
  o["vertexCount"] = V;
  o["triangleCount"] = h.triangle_count;
  o["frameCount"] = h.frame_count;
  o["basisCount"] = K;
  o["levelCount"] = n;
  o["stepSubnormal"] = IsSubnormal(h.step);

  // BASIS (A.5): predictor orders, subnormal steps, energy classes, largest residual.
  SectionView sv;
  if (ParseSection(c.sections[1 + extra], c.sizes[1 + extra], &sv, &msg) != MPK_OK) {
    return Status::Error(StatusCode::kCorrupt, msg);
  }
  QuantizedBasis qb;
  qb.frame_count = h.frame_count;
  qb.basis_count = K;
  if (DecodeBasisPayload(sv.payload, sv.payload_size, &qb, &msg, h.has_static_tables()) != MPK_OK) {
    return Status::Error(StatusCode::kCorrupt, msg);
  }
  int orders[3] = {0, 0, 0};
  int subnormal_steps = 0;
  int64_t basis_residual = 0;
  const uint32_t F = h.frame_count;
  for (uint32_t i = 0; i <= K; ++i) {
    orders[qb.orders[i]]++;
    if (IsSubnormal(qb.steps[i])) subnormal_steps++;
    for (uint32_t a = 0; a < 3; ++a) {
      const int32_t* x = qb.values.data() + (size_t(i) * 3 + a) * F;
      for (uint32_t f = 0; f < F; ++f) {
        basis_residual = std::max<int64_t>(basis_residual, std::llabs(x[f] - BasisPrediction(x, f, qb.orders[i])));
      }
    }
  }
  o["basisOrders"] = {orders[0], orders[1], orders[2]};
  o["basisStepsSubnormal"] = subnormal_steps;
  const std::vector<uint8_t> classes = CoefficientClasses(qb.steps);
  o["energyClasses"] = std::set<int>(classes.begin(), classes.end());
  o["maxAbsBasisResidual"] = basis_residual;

  // The full-resolution triangle list.
  int degenerate = 0, duplicates = 0, nonmanifold = 0, boundary = 0, unreferenced = 0;
  {
    std::set<std::array<uint32_t, 3>> seen;
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    std::vector<uint8_t> used(V, 0);
    for (size_t t = 0; t < tcount; ++t) {
      std::array<uint32_t, 3> s = {tris[3 * t], tris[3 * t + 1], tris[3 * t + 2]};
      for (uint32_t u : s) used[u] = 1;
      if (s[0] == s[1] || s[1] == s[2] || s[0] == s[2]) {
        degenerate++;
        continue;
      }
      for (int i = 0; i < 3; ++i) {
        uint32_t a = s[size_t(i)], b = s[size_t((i + 1) % 3)];
        edges[{std::min(a, b), std::max(a, b)}]++;
      }
      std::sort(s.begin(), s.end());
      if (!seen.insert(s).second) duplicates++;
    }
    for (const auto& e : edges) {
      if (e.second == 1) boundary++;
      if (e.second > 2) nonmanifold++;
    }
    for (uint8_t u : used) unreferenced += u ? 0 : 1;
  }
  o["degenerateTriangles"] = degenerate;
  o["duplicateTriangles"] = duplicates;
  o["nonManifoldEdges"] = nonmanifold;
  o["boundaryEdges"] = boundary;
  o["unreferencedVertices"] = unreferenced;

  // GROUPING (A.6): the replay on the decoded bits, as the decoder runs it.
  if (ParseSection(c.sections[2 + extra], c.sizes[2 + extra], &sv, &msg) != MPK_OK) {
    return Status::Error(StatusCode::kCorrupt, msg);
  }
  DecimationMesh mesh(V, tris.data(), tcount);
  std::vector<LevelRecord> levels(n);
  {
    RangeDecoder dec(sv.payload, sv.payload_size);
    BitModel models[kGroupingContexts];
    for (uint32_t s = 1; s <= n; ++s) {
      levels[s - 1].link_offsets.push_back(0);
      RunDecimationStep(&mesh, s, [&](uint32_t, const RemovalPlan& p) -> int {
        return dec.Decode(&models[GroupingContext(s, p.cycle.size())]);
      }, &levels[s - 1]);
    }
  }
  std::map<std::string, int> degrees;
  nlohmann::ordered_json removed = nlohmann::ordered_json::array();
  for (uint32_t s = 1; s <= n; ++s) {
    const LevelRecord& rec = levels[s - 1];
    removed.push_back(rec.vertices.size());
    for (size_t i = 0; i < rec.vertices.size(); ++i) degrees[std::to_string(rec.link_offsets[i + 1] - rec.link_offsets[i])]++;
  }
  o["removedPerLevel"] = removed;
  nlohmann::ordered_json deg = nlohmann::ordered_json::object();
  {
    std::vector<std::pair<int, int>> sorted;
    for (const auto& d : degrees) sorted.push_back({std::stoi(d.first), d.second});
    std::sort(sorted.begin(), sorted.end());
    for (const auto& d : sorted) deg[std::to_string(d.first)] = d.second;
  }
  o["removalDegrees"] = deg;

  // COARSE (A.7): the traversal of M_n and its predictors.
  const CoarseOrder order = TraverseCoarse(mesh);
  std::map<std::string, int> preds, hub_preds;
  int first_with_ref = 0, isolated = 0, hubs = 0;
  uint32_t max_parallelograms = 0;
  int64_t coef_residual = 0;
  std::vector<int64_t> pred(K);
  for (uint32_t v = 0; v < V; ++v) {
    if (mesh.VertexAlive(v) && mesh.Incident(v).size() > kMaxGateFan) hubs++;
  }
  std::vector<uint8_t> decoded(V, 0);
  int known_corner = 0, degenerate_root = 0;
  for (const CoarseStep& s : order.steps) {
    if (s.predictor == CoarsePredictor::kFirst && !mesh.Incident(s.vertex).empty()) {
      // A component's root triangle (A.7.1): a corner decoded before it, a repeated corner.
      const auto& inc = mesh.Incident(s.vertex);
      const Triangle& t0 = mesh.triangle(*std::min_element(inc.begin(), inc.end()));
      bool known = false;
      for (uint32_t u : t0) known = known || decoded[u];
      known_corner += known ? 1 : 0;
      degenerate_root += (t0[0] == t0[1] || t0[1] == t0[2] || t0[0] == t0[2]) ? 1 : 0;
    }
    decoded[s.vertex] = 1;
    preds[PredictorName(s.predictor)]++;
    if (s.predictor == CoarsePredictor::kFirst && s.ref_count == 1) first_with_ref++;
    if (s.predictor == CoarsePredictor::kFirst && mesh.Incident(s.vertex).empty()) isolated++;
    if (s.predictor == CoarsePredictor::kParallelogram) max_parallelograms = std::max(max_parallelograms, s.ref_count / 3);
    if (mesh.Incident(s.vertex).size() > kMaxGateFan) hub_preds[PredictorName(s.predictor)]++;
    PredictCoarse(s, order.Refs(s), q.data(), K, pred.data());
    for (uint32_t k = 0; k < K; ++k) coef_residual = std::max<int64_t>(coef_residual, std::llabs(q[size_t(s.vertex) * K + k] - pred[k]));
  }
  nlohmann::ordered_json pj = nlohmann::ordered_json::object();
  for (const char* name : {"first", "delta", "average", "parallelogram"}) pj[name] = preds[name];
  pj["firstFromPreviousRoot"] = first_with_ref;
  pj["maxParallelograms"] = max_parallelograms;
  o["coarsePredictors"] = pj;
  o["components"] = preds["first"];
  o["isolatedCoarseVertices"] = isolated;
  o["rootTrianglesWithDecodedCorner"] = known_corner;
  o["degenerateRootTriangles"] = degenerate_root;
  o["hubs"] = hubs;
  nlohmann::ordered_json hj = nlohmann::ordered_json::object();
  for (const auto& p : hub_preds) hj[p.first] = p.second;
  o["hubPredictors"] = hj;

  // LEVEL (A.8.3): the corrections, and the residuals they leave.
  nlohmann::ordered_json alphas = nlohmann::ordered_json::array();
  for (uint32_t s = n; s >= 1; --s) {
    const uint32_t at = 3 + extra + (n - s) + 1;
    if (ParseSection(c.sections[at], c.sizes[at], &sv, &msg) != MPK_OK) return Status::Error(StatusCode::kCorrupt, msg);
    const int alpha = sv.payload[0];
    alphas.push_back(alpha);
    const Adjacency coarser = BuildAdjacency(V, mesh.TrianglesAtStep(s));
    const LevelRecord& rec = levels[s - 1];
    LevelLaplacians lap(coarser, q.data(), K, V, rec.links.size());
    for (size_t i = 0; i < rec.vertices.size(); ++i) {
      PredictLevel(rec.links.data() + rec.link_offsets[i], rec.link_offsets[i + 1] - rec.link_offsets[i], q.data(), K,
                   &lap, alpha, pred.data());
      for (uint32_t k = 0; k < K; ++k) {
        coef_residual = std::max<int64_t>(coef_residual, std::llabs(q[size_t(rec.vertices[i]) * K + k] - pred[k]));
      }
    }
  }
  o["levelAlphas"] = alphas;
  o["maxAbsCoefficientResidual"] = coef_residual;
  *covers = std::move(o);
  return Status::Ok();
}

namespace {
uint64_t Fnv1a64Bytes(const void* data, size_t size, uint64_t h = 0xcbf29ce484222325ull) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}
}  // namespace

Status ComputeExtras(const std::vector<uint8_t>& container, VectorExtras* out) {
  ContainerView c;
  if (!ParseContainer(container, &c)) return Status::Error(StatusCode::kCorrupt, "container framing");
  DecoderGuard g;
  mpk_result r = mpk_decoder_create(c.sections[0], c.sizes[0], c.indices.empty() ? nullptr : c.indices.data(),
                                    c.indices.size(), &g.d);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  mpk_info info;
  mpk_decoder_get_info(g.d, &info);
  const uint32_t coarse_at = info.has_connectivity ? 4 : 3;
  *out = VectorExtras();
  for (uint32_t i = 1; i < c.count; ++i) {
    r = mpk_decoder_add_section(g.d, c.sections[i], c.sizes[i]);
    if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_decoder_last_message(g.d));
    if (i == 1 + (info.has_connectivity ? 1u : 0u)) {
      std::vector<float> mean(size_t(3) * info.frame_count), basis(size_t(3) * info.frame_count * info.basis_count);
      mpk_decoder_get_basis(g.d, mean.data(), basis.data());
      out->basis_hash = Fnv1a64Bytes(basis.data(), basis.size() * 4, Fnv1a64Bytes(mean.data(), mean.size() * 4));
    }
    if (i >= coarse_at) {
      size_t count = 0;
      mpk_decoder_get_triangles(g.d, nullptr, 0, &count);
      std::vector<uint32_t> t(3 * count);
      mpk_decoder_get_triangles(g.d, t.data(), count, &count);
      out->mesh_hashes.push_back(Fnv1a64(t));
      out->mesh_triangle_counts.push_back(count);
    }
  }
  size_t count = 0;
  mpk_decoder_get_indices(g.d, nullptr, 0, &count);
  std::vector<uint32_t> t(3 * count);
  mpk_decoder_get_indices(g.d, t.data(), count, &count);
  out->indices_hash = Fnv1a64(t);
  return Status::Ok();
}

ReplayOutcome ReplayContainer(const std::vector<uint8_t>& container) {
  ReplayOutcome o;
  {
    DecoderGuard whole;
    o.container_result = mpk_decode_container(container.data(), container.size(), &whole.d);
  }
  ContainerView c;
  auto at_container = [&](int result) {
    o.stage = "container";
    o.result = result;
    return o;
  };
  // The container's own checks (A.10-1 .. A.10-7) come first: a file that they reject is
  // reported as mpk_decode_container reports it.
  if (!ParseContainer(container, &c)) return at_container(o.container_result);
  if (c.count < 4 + (c.version == 2 ? 1u : 0u) || c.count > 36 + (c.version == 2 ? 1u : 0u) || c.T > kMaxTriangles) {
    return at_container(o.container_result);
  }
  mpk_info info;
  int r = mpk_read_header(c.sections[0], c.sizes[0], &info);
  if (r != MPK_OK) {
    o.stage = "header";
    o.result = r;
    return o;
  }
  // A.10-7a: the container version against the HEADER's flag bit 0, T against the HEADER's.
  if ((info.has_connectivity != 0) != (c.version == 2) || (c.version == 2 && info.triangle_count != c.T)) {
    return at_container(MPK_ERROR_CORRUPT);
  }
  DecoderGuard g;
  r = mpk_decoder_create(c.sections[0], c.sizes[0], c.indices.empty() ? nullptr : c.indices.data(), c.indices.size(),
                         &g.d);
  if (r != MPK_OK) {
    o.stage = "create";
    o.result = r;
    return o;
  }
  if (info.vertex_count != c.V) return at_container(MPK_ERROR_CORRUPT);  // A.10-8
  for (uint32_t i = 1; i < c.count; ++i) {
    r = mpk_decoder_add_section(g.d, c.sections[i], c.sizes[i]);
    if (r != MPK_OK) {
      o.stage = "section";
      o.section = int(i);
      o.result = r;
      o.message = mpk_decoder_last_message(g.d);
      return o;
    }
  }
  if (mpk_decoder_sections_done(g.d) != c.count || c.count < 4 + info.has_connectivity + info.level_count) {
    return at_container(MPK_ERROR_TRUNCATED);  // A.10-9
  }
  o.stage = "ok";
  o.result = MPK_OK;
  return o;
}

}  // namespace morphpack
