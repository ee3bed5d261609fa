// Decoding EXT_morph_pca_compression into standard glTF (gltf_unpack.hpp).
#include "gltf_unpack.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "weld.hpp"

namespace mpgltf {
namespace {

const unsigned char* ViewBytes(const tinygltf::Model& m, int view, size_t* size) {
  const tinygltf::BufferView& bv = m.bufferViews[view];
  *size = bv.byteLength;
  return m.buffers[bv.buffer].data.data() + bv.byteOffset;
}

struct DecoderDeleter {
  void operator()(mpk_decoder* d) const { mpk_decoder_destroy(d); }
};

std::string MpkError(mpk_result r, const mpk_decoder* d) {
  std::string s = mpk_result_string(r);
  if (d && mpk_decoder_last_message(d)[0]) s += std::string(" (") + mpk_decoder_last_message(d) + ")";
  return s;
}

}  // namespace

Status DecodeMeshExtension(const Document& doc, int mesh_index, const MeshExtension& e, int levels,
                           bool check_targets, DecodedMesh* out) {
  const tinygltf::Model& m = doc.model;
  const tinygltf::Mesh& mesh = m.meshes[mesh_index];
  std::string where = doc.path + ": " + MeshName(m, mesh_index);
  auto fail = [&](const char* code, const std::string& what) {
    return Err(StatusCode::kParseError, std::string(code) + ": " + where + what);
  };
  *out = DecodedMesh();
  // Header first: everything else is checked against it.
  size_t hsize = 0;
  const unsigned char* hbytes = ViewBytes(m, e.header, &hsize);
  mpk_result r = mpk_read_header(hbytes, hsize, &out->info);
  if (r != MPK_OK) return fail("STREAM_INVALID", ".sections.header: " + MpkError(r, nullptr));
  const mpk_info& info = out->info;
  if (info.vertex_count != e.vertex_count || info.frame_count != e.frame_count ||
      info.basis_count != e.basis_count || info.level_count != e.level_count)
    return fail("HEADER_MISMATCH",
                ": extension says V=" + std::to_string(e.vertex_count) + " F=" +
                    std::to_string(e.frame_count) + " K=" + std::to_string(e.basis_count) +
                    " n=" + std::to_string(e.level_count) + ", the header V=" +
                    std::to_string(info.vertex_count) + " F=" + std::to_string(info.frame_count) +
                    " K=" + std::to_string(info.basis_count) + " n=" + std::to_string(info.level_count));
  if (std::fabs(double(info.coefficient_step) - e.step) > 1e-6 * e.step)
    return fail("STEP_MISMATCH", ".quantizationStep " + std::to_string(e.step) +
                                     " differs from the header's " +
                                     std::to_string(info.coefficient_step));
  const uint32_t K = info.basis_count, F = info.frame_count, V = info.vertex_count;
  const uint32_t T = 3 * K + 3;
  // Primitives: vertex maps and triangles (rules PRIMITIVE_MODE_NOT_TRIANGLES, VERTEX_MAP_*).
  std::vector<std::vector<uint32_t>> tris;
  uint64_t offset = 0;  // codec vertex of a primitive's vertex 0 when its vertexMap is omitted
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const tinygltf::Primitive& p = mesh.primitives[pi];
    std::string pw = ".primitives[" + std::to_string(pi) + "]";
    if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES)
      return fail("PRIMITIVE_MODE_NOT_TRIANGLES", pw + ".mode: " + std::to_string(p.mode));
    auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) return fail("TARGET_LAYOUT_INVALID", pw + ": no POSITION");
    size_t n = 0;
    Status s = AccessorCount(m, pos->second, where + pw + ".attributes.POSITION", &n);
    if (!s.ok()) return s;
    std::vector<uint32_t> map;
    if (e.vertex_maps[pi] >= 0) {
      const tinygltf::Accessor& a = m.accessors[e.vertex_maps[pi]];
      if (a.type != TINYGLTF_TYPE_SCALAR || a.normalized || a.sparse.isSparse ||
          a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || a.count != n)
        return fail("VERTEX_MAP_INVALID",
                    pw + ".vertexMap: must be an unsigned integer SCALAR accessor with count " +
                        std::to_string(n) + " (POSITION count)");
      s = ReadIndices(m, e.vertex_maps[pi], V, where + ".extensions." + kExtensionName + pw + ".vertexMap", &map);
      if (!s.ok()) return fail("VERTEX_MAP_OUT_OF_RANGE", ": " + s.message);
    } else {
      if (offset + n > V)
        return fail("VERTEX_MAP_OUT_OF_RANGE",
                    pw + ": no vertexMap, and the POSITION counts of primitives 0.." +
                        std::to_string(pi) + " add up to " + std::to_string(offset + n) +
                        ", more than vertexCount " + std::to_string(V));
      map.resize(n);
      for (uint32_t i = 0; i < n; ++i) map[i] = uint32_t(offset + i);
    }
    offset += n;
    std::vector<uint32_t> t;
    if (e.connectivity >= 0) {
      // Spec 3.2: the stream carries the triangles; the one primitive's indices accessor has
      // no data of its own and takes them from the CONNECTIVITY section.
      if (mesh.primitives.size() != 1 || e.vertex_maps[pi] >= 0 || p.indices < 0 ||
          p.indices >= int(m.accessors.size()))
        return fail("CONNECTIVITY_LAYOUT_INVALID",
                    pw + ": sections.connectivity needs a mesh of one primitive with indices and no vertexMap");
      const tinygltf::Accessor& ia = m.accessors[size_t(p.indices)];
      if (ia.bufferView >= 0 || ia.sparse.isSparse || ia.type != TINYGLTF_TYPE_SCALAR ||
          ia.count != 3 * size_t(info.triangle_count) ||
          (ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
           ia.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) ||
          (ia.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && V > 65535))
        return fail("CONNECTIVITY_LAYOUT_INVALID",
                    pw + ".indices: with sections.connectivity it must be an unsigned SCALAR accessor without "
                         "bufferView or sparse, count 3T = " + std::to_string(3 * size_t(info.triangle_count)));
      if (n != V)
        return fail("CONNECTIVITY_LAYOUT_INVALID", pw + ": POSITION count " + std::to_string(n) +
                                                       " differs from vertexCount " + std::to_string(V));
    } else if (p.indices >= 0) {
      s = ReadIndices(m, p.indices, uint32_t(n), where + pw + ".indices", &t);
      if (!s.ok()) return s;
    } else {
      t.resize(n);
      for (uint32_t i = 0; i < n; ++i) t[i] = i;
    }
    if (t.size() % 3) return fail("PRIMITIVE_MODE_NOT_TRIANGLES", pw + ": index count not a multiple of 3");
    tris.push_back(std::move(t));
    out->vertex_maps.push_back(std::move(map));
    if (check_targets) {
      if (p.targets.size() != T)
        return fail("TARGET_LAYOUT_INVALID", pw + ".targets: " + std::to_string(p.targets.size()) +
                                                 " targets, expected 3K+3 = " + std::to_string(T));
      for (size_t ti = 0; ti < T; ++ti) {
        auto tp = p.targets[ti].find("POSITION");
        if (p.targets[ti].size() != 1 || tp == p.targets[ti].end() || tp->second < 0 ||
            tp->second >= int(m.accessors.size()))
          return fail("TARGET_LAYOUT_INVALID", pw + ".targets[" + std::to_string(ti) +
                                                   "]: must hold exactly a valid POSITION");
        const tinygltf::Accessor& a = m.accessors[tp->second];
        if (a.type != TINYGLTF_TYPE_VEC3 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
            a.count != n)
          return fail("TARGET_LAYOUT_INVALID", pw + ".targets[" + std::to_string(ti) +
                                                   "].POSITION: must be VEC3 FLOAT with count " +
                                                   std::to_string(n));
      }
    }
  }
  uint32_t dropped = 0;
  if (e.connectivity < 0) out->triangles = WeldedTriangles(tris, out->vertex_maps, &dropped);
  if ((e.connectivity >= 0) != (info.has_connectivity != 0))
    return fail("CONNECTIVITY_MISMATCH", std::string(": the HEADER ") +
                                             (info.has_connectivity ? "flags a CONNECTIVITY section, sections.connectivity is absent"
                                                                    : "has no connectivity flag, sections.connectivity is present"));
  if (e.connectivity < 0 && out->triangles.size() / 3 != info.triangle_count)
    return fail("TRIANGLE_COUNT_MISMATCH",
                ": the primitives give " + std::to_string(out->triangles.size() / 3) +
                    " welded triangles, the header says " + std::to_string(info.triangle_count));
  // Clips (CLIP_SAMPLER_INVALID; output layout with check_targets).
  for (size_t ci = 0; ci < e.clips.size(); ++ci) {
    const ExtClip& c = e.clips[ci];
    std::string cw = ".extensions." + std::string(kExtensionName) + ".clips[" + std::to_string(ci) + "]";
    const tinygltf::Animation& an = m.animations[c.animation];
    const tinygltf::AnimationSampler& s = an.samplers[c.sampler];
    if (s.interpolation != "LINEAR" && s.interpolation != "STEP")
      return fail("CLIP_SAMPLER_INVALID", cw + ": sampler interpolation must be LINEAR or STEP");
    size_t n = 0;
    Status st = AccessorCount(m, s.input, where + cw + " input", &n);
    if (!st.ok()) return st;
    if (n != c.frame_count)
      return fail("CLIP_SAMPLER_INVALID", cw + ": sampler input has " + std::to_string(n) +
                                              " times for frameCount " + std::to_string(c.frame_count));
    for (const tinygltf::AnimationChannel& ch : an.channels)
      if (ch.sampler == c.sampler &&
          (ch.target_path != "weights" || ch.target_node < 0 || ch.target_node >= int(m.nodes.size()) ||
           m.nodes[ch.target_node].mesh != mesh_index))
        return fail("CLIP_SAMPLER_INVALID", cw + ": the sampler drives a channel that is not the "
                                                "weights of a node instancing this mesh");
    if (check_targets) {
      st = AccessorCount(m, s.output, where + cw + " output", &n);
      if (!st.ok()) return st;
      const tinygltf::Accessor& a = m.accessors[s.output];
      if (n != size_t(c.frame_count) * T || a.type != TINYGLTF_TYPE_SCALAR ||
          a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
        return fail("CLIP_OUTPUT_INVALID", cw + ": sampler output must be SCALAR FLOAT with count "
                                               "frameCount * (3K+3) = " +
                                               std::to_string(size_t(c.frame_count) * T));
    }
  }
  // The stream (STREAM_INVALID).
  mpk_decoder* raw = nullptr;
  const bool conn = e.connectivity >= 0;
  r = mpk_decoder_create(hbytes, hsize, conn ? nullptr : out->triangles.data(), conn ? 0 : out->triangles.size(), &raw);
  std::unique_ptr<mpk_decoder, DecoderDeleter> dec(raw);
  if (r != MPK_OK) return fail("STREAM_INVALID", ".sections.header: " + MpkError(r, raw));
  std::vector<std::pair<std::string, int>> order;
  if (conn) order.push_back({"connectivity", e.connectivity});
  order.insert(order.end(), {{"basis", e.basis}, {"grouping", e.grouping}, {"coarse", e.coarse}});
  size_t level_limit = levels < 0 ? e.levels.size() : std::min<size_t>(size_t(levels), e.levels.size());
  for (size_t i = 0; i < level_limit; ++i)
    order.push_back({"levels[" + std::to_string(i) + "]", e.levels[i]});
  for (const auto& sec : order) {
    size_t size = 0;
    const unsigned char* bytes = ViewBytes(m, sec.second, &size);
    r = mpk_decoder_add_section(dec.get(), bytes, size);
    if (r != MPK_OK) return fail("STREAM_INVALID", ".sections." + sec.first + ": " + MpkError(r, dec.get()));
    if (sec.first == "connectivity") {
      size_t count = 0;
      mpk_decoder_get_indices(dec.get(), nullptr, 0, &count);
      out->triangles.resize(3 * count);
      r = mpk_decoder_get_indices(dec.get(), out->triangles.data(), count, &count);
      if (r != MPK_OK) return fail("STREAM_INVALID", ".sections.connectivity: " + MpkError(r, dec.get()));
    }
  }
  out->levels_decoded = uint32_t(level_limit);
  out->mean.resize(size_t(3) * F);
  out->basis.resize(size_t(K) * 3 * F);
  out->coefficients.resize(size_t(V) * K);
  r = mpk_decoder_get_basis(dec.get(), out->mean.data(), out->basis.data());
  if (r == MPK_OK && K > 0) r = mpk_decoder_get_coefficients(dec.get(), out->coefficients.data(), K);
  if (r == MPK_OK && K > 0) {  // integers also for unrefined levels (spec A.8.5)
    out->quantized.resize(size_t(V) * K);
    r = mpk_decoder_get_quantized(dec.get(), out->quantized.data(), out->quantized.size());
  }
  if (r != MPK_OK) return fail("STREAM_INVALID", ": " + MpkError(r, dec.get()));
  return Status::Ok();
}

void DecodedFrame(const DecodedMesh& d, uint32_t g, std::vector<float>* out) {
  const uint32_t K = d.info.basis_count, F = d.info.frame_count, V = d.info.vertex_count;
  out->resize(size_t(V) * 3);
  for (uint32_t v = 0; v < V; ++v)
    for (uint32_t a = 0; a < 3; ++a) {
      // In f64 from the exact integers q and the step (spec section 10), not from the f32
      // coefficients, whose rounding would show in the fallback data.
      const double step = d.info.coefficient_step;
      double p = d.mean[size_t(a) * F + g];
      for (uint32_t k = 0; k < K; ++k) {
        const size_t i = size_t(v) * K + k;
        const double c = d.quantized.empty() ? double(d.coefficients[i]) : double(d.quantized[i]) * step;
        p += c * d.basis[size_t(k) * 3 * F + size_t(a) * F + g];
      }
      (*out)[size_t(v) * 3 + a] = float(p);
    }
}

void ComputeVertexRanges(const DecodedMesh& d, VertexRanges* out) {
  const uint32_t K = d.info.basis_count, F = d.info.frame_count, V = d.info.vertex_count;
  const double step = d.info.coefficient_step;
  out->lo.assign(size_t(V) * 3, INFINITY);
  out->hi.assign(size_t(V) * 3, -INFINITY);
  out->frame0.assign(size_t(V) * 3, 0.0);
  out->magnitude = 0;
  std::vector<double> c(K);
  for (uint32_t v = 0; v < V; ++v) {
    for (uint32_t k = 0; k < K; ++k) {
      const size_t i = size_t(v) * K + k;
      c[k] = d.quantized.empty() ? double(d.coefficients[i]) : double(d.quantized[i]) * step;
    }
    for (uint32_t a = 0; a < 3; ++a) {
      double lo = INFINITY, hi = -INFINITY;
      for (uint32_t g = 0; g < F; ++g) {
        double p = d.mean[size_t(a) * F + g];
        for (uint32_t k = 0; k < K; ++k) p += c[k] * double(d.basis[size_t(k) * 3 * F + size_t(a) * F + g]);
        if (g == 0) out->frame0[size_t(v) * 3 + a] = p;
        lo = std::min(lo, p);
        hi = std::max(hi, p);
      }
      out->lo[size_t(v) * 3 + a] = lo;
      out->hi[size_t(v) * 3 + a] = hi;
      out->magnitude = std::max({out->magnitude, std::fabs(lo), std::fabs(hi)});
    }
  }
}

namespace {

// The smallest float32 >= x (x finite, >= 0).
float RoundUp(double x) {
  float f = float(x);
  if (double(f) < x) f = std::nextafter(f, INFINITY);
  return f;
}

}  // namespace

DecodedForm ChooseDecodedForm(const DecodedMesh& d, const VertexRanges& r) {
  DecodedForm form;
  form.present = true;
  // Over the vertices the primitives use (every codec vertex is used by at least one).
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  double f0lo[3] = {INFINITY, INFINITY, INFINITY}, f0hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  int32_t qmax = 0;
  const uint32_t K = d.info.basis_count;
  for (const std::vector<uint32_t>& map : d.vertex_maps)
    for (uint32_t v : map) {
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], r.lo[size_t(v) * 3 + a]);
        hi[a] = std::max(hi[a], r.hi[size_t(v) * 3 + a]);
        f0lo[a] = std::min(f0lo[a], r.frame0[size_t(v) * 3 + a]);
        f0hi[a] = std::max(f0hi[a], r.frame0[size_t(v) * 3 + a]);
      }
      for (uint32_t k = 0; k < K && !d.quantized.empty(); ++k)
        qmax = std::max(qmax, std::abs(d.quantized[size_t(v) * K + k]));
    }
  if (!(lo[0] <= hi[0])) return form;  // no vertex: nothing to bound
  // Section 10's position tolerance: a conforming decoder's positions stay within it.
  const double pad = std::ldexp(1.0, -16) * (1.0 + r.magnitude);
  for (int a = 0; a < 3; ++a) {
    form.offset[a] = float(0.5 * (lo[a] + hi[a]) - 0.5 * (f0lo[a] + f0hi[a]));
    // Per primitive: the mean targets must reach from the base box to the padded animated box.
    double need = pad;
    for (const std::vector<uint32_t>& map : d.vertex_maps) {
      double plo = INFINITY, phi = -INFINITY, blo = INFINITY, bhi = -INFINITY;
      for (uint32_t v : map) {
        plo = std::min(plo, r.lo[size_t(v) * 3 + a]);
        phi = std::max(phi, r.hi[size_t(v) * 3 + a]);
        const double b = double(float(r.frame0[size_t(v) * 3 + a] + double(form.offset[a])));
        blo = std::min(blo, b);
        bhi = std::max(bhi, b);
      }
      if (map.empty()) continue;
      need = std::max({need, blo - (plo - pad), (phi + pad) - bhi});
    }
    form.mean_scale[a] = RoundUp(need);
    // The largest power of two that keeps every basis target within D_a.
    int e = 0;
    if (qmax > 0) {
      e = int(std::floor(std::log2(double(form.mean_scale[a]) / qmax)));
      while (e > -126 && std::ldexp(double(qmax), e) > double(form.mean_scale[a])) --e;
      while (e < 103 && std::ldexp(double(qmax), e + 1) <= double(form.mean_scale[a])) ++e;
      e = std::clamp(e, -126, 103);
    }
    form.exponent[a] = e;
  }
  return form;
}

std::vector<std::vector<float>> AnimatedBoxes(const DecodedMesh& d, const VertexRanges& r) {
  std::vector<std::vector<float>> boxes;
  for (const std::vector<uint32_t>& map : d.vertex_maps) {
    if (map.empty()) {
      boxes.push_back({});
      continue;
    }
    std::vector<float> b(6);
    for (int a = 0; a < 3; ++a) {
      double lo = INFINITY, hi = -INFINITY;
      for (uint32_t v : map) {
        lo = std::min(lo, r.lo[size_t(v) * 3 + a]);
        hi = std::max(hi, r.hi[size_t(v) * 3 + a]);
      }
      float flo = float(lo), fhi = float(hi);
      if (double(flo) > lo) flo = std::nextafter(flo, -INFINITY);
      if (double(fhi) < hi) fhi = std::nextafter(fhi, INFINITY);
      b[size_t(a)] = flo;
      b[size_t(a) + 3] = fhi;
    }
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<double> RestWeights(const DecodedMesh& d, const DecodedForm& form) {
  const uint32_t K = d.info.basis_count;
  std::vector<double> w(3 * size_t(K) + 3, 0.0);
  for (int a = 0; a < 3; ++a) {
    const float x = float(-double(form.offset[a]) / double(form.mean_scale[a]));
    w[3 * size_t(K) + a] = x == 0.0f ? 0.0 : double(x);  // never -0
  }
  return w;
}

std::vector<std::string> StreamFeatures(const mpk_info& info) {
  std::vector<std::string> f;
  if (info.has_connectivity) f.push_back(kFeatureConnectivity);
  if (info.has_static_tables) f.push_back(kFeatureStaticTables);
  return f;
}

void ApplyDecoded(tinygltf::Model* m, int mesh_index, const MeshExtension& e, const DecodedMesh& d,
                  const DecodedForm& form, bool with_data) {
  const uint32_t K = d.info.basis_count, F = d.info.frame_count;
  const uint32_t T = 3 * K + 3;
  const double step = d.info.coefficient_step;
  // Target values: the quantized integers q_vk times 2^e_a, exact in float32 (|q| < 2^24 by
  // A.9, e_a in [-126, 103]).
  auto target_value = [&](uint32_t v, uint32_t k, int a) -> float {
    size_t i = size_t(v) * K + k;
    const double q = d.quantized.empty() ? std::nearbyint(double(d.coefficients[i]) / step) : double(d.quantized[i]);
    return float(std::ldexp(q, form.exponent[a]));
  };
  // Frame 0 in f64, moved by c and rounded once (c = 0 in the earlier form).
  const uint32_t V = d.info.vertex_count;
  std::vector<double> p0(size_t(V) * 3);
  for (uint32_t v = 0; v < V; ++v)
    for (uint32_t a = 0; a < 3; ++a) {
      double p = d.mean[size_t(a) * F];
      for (uint32_t k = 0; k < K; ++k) {
        const size_t i = size_t(v) * K + k;
        const double c = d.quantized.empty() ? double(d.coefficients[i]) : double(d.quantized[i]) * step;
        p += c * d.basis[size_t(k) * 3 * F + size_t(a) * F];
      }
      p0[size_t(v) * 3 + a] = p;
    }
  tinygltf::Mesh& mesh = m->meshes[mesh_index];
  for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
    const std::vector<uint32_t>& map = d.vertex_maps[pi];
    size_t n = map.size();
    std::vector<float> base(n * 3), target(n * 3);
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) base[i * 3 + a] = float(p0[size_t(map[i]) * 3 + a] + double(form.offset[a]));
    tinygltf::Primitive& p = mesh.primitives[pi];
    if (e.connectivity >= 0) {
      // The triangles are the stream's (spec 3.2): data for the fallback or unpacked form,
      // an accessor without bufferView in the required form.
      const uint32_t max_index = d.info.vertex_count ? d.info.vertex_count - 1 : 0;
      p.indices = with_data ? AddIndexAccessor(m, d.triangles, max_index, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
                            : AddIndexAccessorWithoutData(m, d.triangles.size(), max_index);
    }
    p.attributes["POSITION"] =
        AddFloatAccessor(m, with_data ? base.data() : nullptr, n, TINYGLTF_TYPE_VEC3, base.data(),
                         TINYGLTF_TARGET_ARRAY_BUFFER);
    p.targets.assign(T, {});
    for (uint32_t t = 0; t < T; ++t) {
      std::fill(target.begin(), target.end(), 0.0f);
      const int axis = int(t % 3);
      for (size_t i = 0; i < n; ++i)
        target[i * 3 + axis] = t < 3 * K ? target_value(map[i], t / 3, axis) : form.mean_scale[axis];
      p.targets[t]["POSITION"] = AddFloatAccessor(m, with_data ? target.data() : nullptr, n,
                                                  TINYGLTF_TYPE_VEC3, target.data(),
                                                  TINYGLTF_TARGET_ARRAY_BUFFER);
    }
  }
  for (const ExtClip& c : e.clips) {
    std::vector<float> w(size_t(c.frame_count) * T);
    for (uint32_t j = 0; j < c.frame_count; ++j) {
      uint32_t g = c.first_frame + j;
      float* dst = w.data() + size_t(j) * T;
      for (uint32_t k = 0; k < K; ++k)
        for (uint32_t a = 0; a < 3; ++a) {
          const float* b = d.basis.data() + size_t(k) * 3 * F + size_t(a) * F;
          dst[3 * k + a] = float(std::ldexp(step * (double(b[g]) - double(b[0])), -form.exponent[a]));
        }
      for (uint32_t a = 0; a < 3; ++a)
        dst[3 * K + a] = float((double(d.mean[size_t(a) * F + g]) - double(d.mean[size_t(a) * F]) -
                                double(form.offset[a])) / double(form.mean_scale[a]));
    }
    m->animations[c.animation].samplers[c.sampler].output =
        AddFloatAccessor(m, with_data ? w.data() : nullptr, w.size(), TINYGLTF_TYPE_SCALAR);
  }
  mesh.weights = RestWeights(d, form);
  for (tinygltf::Node& node : m->nodes)
    if (node.mesh == mesh_index && !node.weights.empty()) node.weights = mesh.weights;
}

Status CheckDocumentRules(const Document& doc, const std::vector<std::pair<int, MeshExtension>>& exts,
                          const std::vector<DecodedMesh>& decoded) {
  const tinygltf::Model& m = doc.model;
  auto fail = [&](const char* code, const std::string& what) {
    return Err(StatusCode::kParseError, std::string(code) + ": " + doc.path + ": " + what);
  };
  if (exts.empty()) return Status::Ok();
  auto in = [](const std::vector<std::string>& v) {
    return std::find(v.begin(), v.end(), std::string(kExtensionName)) != v.end();
  };
  if (!in(m.extensionsUsed)) return fail("EXT_NOT_DECLARED", "extensionsUsed lacks " + std::string(kExtensionName));
  const bool required = in(m.extensionsRequired);
  // R5: section views used once, and by nothing else.
  std::map<int, std::string> users;
  for (size_t i = 0; i < m.accessors.size(); ++i) {
    const tinygltf::Accessor& a = m.accessors[i];
    for (int v : {a.bufferView, a.sparse.isSparse ? a.sparse.indices.bufferView : -1,
                  a.sparse.isSparse ? a.sparse.values.bufferView : -1})
      if (v >= 0) users[v] = "accessors[" + std::to_string(i) + "]";
  }
  for (size_t i = 0; i < m.images.size(); ++i)
    if (m.images[i].bufferView >= 0) users[m.images[i].bufferView] = "images[" + std::to_string(i) + "]";
  for (const auto& pe : exts)
    for (int v : pe.second.section_views()) {
      auto it = users.find(v);
      if (it != users.end())
        return fail("SECTION_VIEW_SHARED", MeshName(m, pe.first) + ": bufferViews[" + std::to_string(v) +
                                               "] is a section and also used by " + it->second);
      users[v] = MeshName(m, pe.first) + " sections";
    }
  for (size_t ei = 0; ei < exts.size(); ++ei) {
    const int mi = exts[ei].first;
    const MeshExtension& e = exts[ei].second;
    const DecodedMesh& d = decoded[ei];
    const std::string mw = MeshName(m, mi);
    const size_t T = 3 * size_t(e.basis_count) + 3;
    // R19: every weights channel of a node instancing the mesh is a listed clip.
    for (size_t a = 0; a < m.animations.size(); ++a)
      for (size_t c = 0; c < m.animations[a].channels.size(); ++c) {
        const tinygltf::AnimationChannel& ch = m.animations[a].channels[c];
        if (ch.target_path != "weights" || ch.target_node < 0 || ch.target_node >= int(m.nodes.size()) ||
            m.nodes[ch.target_node].mesh != mi)
          continue;
        bool listed = false;
        for (const ExtClip& cl : e.clips) listed |= cl.animation == int(a) && cl.sampler == ch.sampler;
        if (!listed)
          return fail("WEIGHTS_CHANNEL_UNLISTED", "animations[" + std::to_string(a) + "].channels[" +
                                                      std::to_string(c) + "] drives " + mw +
                                                      " with a sampler not in its clips");
      }
    // R27: streamFeatures names the HEADER's feature flags (version 2).
    if (e.has_features) {
      const std::vector<std::string> want = StreamFeatures(d.info);
      std::vector<std::string> got = e.features;
      std::sort(got.begin(), got.end());
      std::vector<std::string> sorted_want = want;
      std::sort(sorted_want.begin(), sorted_want.end());
      if (got != sorted_want)
        return fail("STREAM_FEATURES_MISMATCH", mw + ".extensions." + kExtensionName +
                                                    ".streamFeatures: does not name exactly the HEADER's features");
    }
    // R20: default weights: the rest weights (3K + 3 zeros in the earlier form).
    const std::vector<double> rest = RestWeights(d, e.form);
    double rest_magnitude = 0;
    for (double x : rest) rest_magnitude = std::max(rest_magnitude, std::fabs(x));
    auto rest_ok = [&](const std::vector<double>& w) {
      if (w.empty()) return !e.form.present;
      if (w.size() != T) return false;
      for (size_t t = 0; t < T; ++t)
        if (!(std::fabs(w[t] - rest[t]) <= std::ldexp(1.0, -16) * (1.0 + rest_magnitude))) return false;
      return true;
    };
    if (!rest_ok(m.meshes[mi].weights))
      return fail("DEFAULT_WEIGHTS_INVALID", mw + ".weights: must be the 3K+3 weights of codec frame 0");
    for (size_t n = 0; n < m.nodes.size(); ++n)
      if (m.nodes[n].mesh == mi && !m.nodes[n].weights.empty() && !rest_ok(m.nodes[n].weights))
        return fail("DEFAULT_WEIGHTS_INVALID", "nodes[" + std::to_string(n) + "].weights: must be the 3K+3 weights of codec frame 0");
    // R2, R22, R23: compare with the decoded form computed here.
    tinygltf::Model ref;
    ref.meshes = m.meshes;
    ref.animations = m.animations;
    ref.nodes = m.nodes;
    ApplyDecoded(&ref, mi, e, d, e.form, true);
    std::vector<std::pair<int, int>> pairs;  // (file accessor, reference accessor)
    std::vector<std::string> names;
    std::vector<bool> exact;
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
      const tinygltf::Primitive& fp = m.meshes[mi].primitives[pi];
      const tinygltf::Primitive& rp = ref.meshes[mi].primitives[pi];
      std::string pw = mw + ".primitives[" + std::to_string(pi) + "]";
      pairs.push_back({fp.attributes.at("POSITION"), rp.attributes.at("POSITION")});
      names.push_back(pw + ".attributes.POSITION");
      exact.push_back(false);
      for (size_t t = 0; t < T; ++t) {
        pairs.push_back({fp.targets[t].at("POSITION"), rp.targets[t].at("POSITION")});
        names.push_back(pw + ".targets[" + std::to_string(t) + "].POSITION");
        exact.push_back(true);
      }
    }
    size_t position_pairs = pairs.size();
    for (const ExtClip& c : e.clips) {
      pairs.push_back({m.animations[c.animation].samplers[c.sampler].output,
                       ref.animations[c.animation].samplers[c.sampler].output});
      names.push_back("animations[" + std::to_string(c.animation) + "].samplers[" + std::to_string(c.sampler) + "].output");
      exact.push_back(false);
    }
    // Spec section 10: within 2^-16 (1 + M), M the largest magnitude of the attribute.
    auto close = [](double a, double b, bool ex, double magnitude) {
      return ex ? float(a) == float(b) : std::fabs(a - b) <= std::ldexp(1.0, -16) * (1.0 + magnitude);
    };
    // R26: no decoded-form accessor is sparse (the indices too, with sections.connectivity).
    for (size_t pi = 0; pi < m.meshes[mi].primitives.size() && e.connectivity >= 0; ++pi) {
      const int ia = m.meshes[mi].primitives[pi].indices;
      if (ia >= 0 && ia < int(m.accessors.size()) && m.accessors[size_t(ia)].sparse.isSparse)
        return fail("DECODED_ACCESSOR_SPARSE", mw + ".primitives[" + std::to_string(pi) + "].indices: sparse");
    }
    for (size_t i = 0; i < pairs.size(); ++i)
      if (m.accessors[pairs[i].first].sparse.isSparse)
        return fail("DECODED_ACCESSOR_SPARSE", names[i] + ": an accessor of the decoded form must not be sparse");
    for (size_t i = 0; i < pairs.size(); ++i) {
      const tinygltf::Accessor& fa = m.accessors[pairs[i].first];
      const tinygltf::Accessor& ra = ref.accessors[pairs[i].second];
      if (fa.bufferView < 0 && !fa.sparse.isSparse && !required)
        return fail("EXT_REQUIRED_WITHOUT_FALLBACK",
                    names[i] + " has no bufferView, but the extension is not in extensionsRequired");
      if (i < position_pairs) {
        bool ok = fa.minValues.size() == 3 && fa.maxValues.size() == 3;
        double magnitude = 0;
        for (size_t c = 0; c < ra.minValues.size() && c < ra.maxValues.size(); ++c)
          magnitude = std::max({magnitude, std::fabs(ra.minValues[c]), std::fabs(ra.maxValues[c])});
        for (size_t c = 0; ok && c < 3; ++c)
          ok = close(fa.minValues[c], ra.minValues[c], exact[i], magnitude) &&
               close(fa.maxValues[c], ra.maxValues[c], exact[i], magnitude);
        if (!ok) return fail("MIN_MAX_MISMATCH", names[i] + ": min/max differ from the decoded data's bounds");
      }
      if (fa.bufferView < 0) continue;
      std::vector<float> got, want;
      Status s = ReadFloats(m, pairs[i].first, 0, doc.path + ": " + names[i], &got);
      if (!s.ok()) return s;
      const tinygltf::Buffer& rb = ref.buffers[ref.bufferViews[ra.bufferView].buffer];
      want.resize(rb.data.size() / sizeof(float));
      std::memcpy(want.data(), rb.data.data(), want.size() * sizeof(float));
      if (got.size() != want.size())
        return fail("FALLBACK_MISMATCH", names[i] + ": element count differs from the decoded form");
      // Section 10: the magnitude of a position accessor is over all of it; that of a clip's
      // weights is per axis (target t drives axis t mod 3), so that a nearly flat axis, whose
      // weights are large, does not widen the tolerance of the others.
      const bool weights = i >= position_pairs;
      double axis_magnitude[3] = {0, 0, 0};
      for (size_t k = 0; k < want.size(); ++k) {
        double& mg = axis_magnitude[weights ? (k % T) % 3 : 0];
        mg = std::max(mg, double(std::fabs(want[k])));
      }
      for (size_t k = 0; k < got.size(); ++k)
        if (!close(got[k], want[k], exact[i], axis_magnitude[weights ? (k % T) % 3 : 0]))
          return fail("FALLBACK_MISMATCH", names[i] + ": value " + std::to_string(k) + " is " +
                                               std::to_string(got[k]) + ", the decoded form has " +
                                               std::to_string(want[k]));
    }
    // R29 (version 2): the box an engine derives from min/max (base box grown per axis by the
    // largest |min|, |max| over the targets) contains every decoded frame of the primitive.
    if (e.form.present) {
      VertexRanges r;
      ComputeVertexRanges(d, &r);
      for (size_t pi = 0; pi < m.meshes[mi].primitives.size(); ++pi) {
        const tinygltf::Primitive& fp = m.meshes[mi].primitives[pi];
        const tinygltf::Accessor& ba = m.accessors[size_t(fp.attributes.at("POSITION"))];
        double grow[3] = {0, 0, 0};
        for (const auto& t : fp.targets) {
          const tinygltf::Accessor& ta = m.accessors[size_t(t.at("POSITION"))];
          for (size_t a = 0; a < 3 && ta.minValues.size() == 3 && ta.maxValues.size() == 3; ++a)
            grow[a] = std::max({grow[a], std::fabs(ta.minValues[a]), std::fabs(ta.maxValues[a])});
        }
        for (uint32_t v : d.vertex_maps[pi])
          for (size_t a = 0; a < 3; ++a)
            if (!(r.lo[size_t(v) * 3 + a] >= ba.minValues[a] - grow[a] && r.hi[size_t(v) * 3 + a] <= ba.maxValues[a] + grow[a]))
              return fail("DERIVED_BOUNDS_INVALID", mw + ".primitives[" + std::to_string(pi) +
                                                        "]: the box derived from the POSITION and target min/max "
                                                        "does not contain codec vertex " + std::to_string(v) +
                                                        " on axis " + std::to_string(a) + " in every frame");
      }
    }
  }
  return Status::Ok();
}

Status ParseAllExtensions(const Document& doc, std::vector<std::pair<int, MeshExtension>>* out) {
  for (size_t i = 0; i < doc.model.meshes.size(); ++i) {
    if (!HasExtension(doc.model.meshes[i])) continue;
    MeshExtension e;
    Status s = ParseExtension(doc, int(i), &e);
    if (!s.ok()) return s;
    out->push_back({int(i), std::move(e)});
  }
  return Status::Ok();
}

Status UnpackDocument(Document* doc, int levels, std::vector<std::string>* notes) {
  std::vector<std::pair<int, MeshExtension>> exts;
  Status s = ParseAllExtensions(*doc, &exts);
  if (!s.ok()) return s;
  if (exts.empty() && notes)
    notes->push_back(doc->path + ": no mesh uses " + std::string(kExtensionName) +
                     "; written unchanged");
  for (auto& pe : exts) {
    DecodedMesh d;
    s = DecodeMeshExtension(*doc, pe.first, pe.second, levels, true, &d);
    if (!s.ok()) return s;
    // The unpacked file gets the scaling of the current form, chosen for what was decoded
    // (also for a file of the earlier form, and for a partial decode with --level).
    VertexRanges r;
    ComputeVertexRanges(d, &r);
    ApplyDecoded(&doc->model, pe.first, pe.second, d, ChooseDecodedForm(d, r), true);
    doc->model.meshes[pe.first].extensions.erase(kExtensionName);
    if (notes)
      notes->push_back(MeshName(doc->model, pe.first) + ": " + std::to_string(d.levels_decoded) +
                       " of " + std::to_string(pe.second.level_count) + " levels decoded");
  }
  auto drop = [](std::vector<std::string>* v) {
    v->erase(std::remove(v->begin(), v->end(), std::string(kExtensionName)), v->end());
  };
  drop(&doc->model.extensionsUsed);
  drop(&doc->model.extensionsRequired);
  CompactBuffers(&doc->model, {}, {});
  return Status::Ok();
}

}  // namespace mpgltf
