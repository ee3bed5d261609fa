// Finding morph-animated meshes and sampling their clips (gltf_read.hpp).
#include "gltf_read.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace mpgltf {

uint32_t AnimatedMesh::frame_count() const {
  uint32_t n = 0;
  for (const ClipData& c : clips) n += uint32_t(c.times.size());
  return n;
}

uint32_t AnimatedMesh::gltf_vertex_count() const {
  uint32_t n = 0;
  for (const PrimitiveData& p : primitives) n += p.vertex_count;
  return n;
}

void SampleWeights(const std::vector<float>& keys, const std::vector<float>& values,
                   const std::string& interpolation, uint32_t T, double t, float* out) {
  size_t n = keys.size();
  bool cubic = interpolation == "CUBICSPLINE";
  auto value = [&](size_t k, uint32_t i) { return cubic ? values[(3 * k + 1) * T + i] : values[k * T + i]; };
  if (n == 0) {
    std::fill(out, out + T, 0.0f);
    return;
  }
  if (t <= keys[0] || n == 1) {
    for (uint32_t i = 0; i < T; ++i) out[i] = value(0, i);
    return;
  }
  if (t >= keys[n - 1]) {
    for (uint32_t i = 0; i < T; ++i) out[i] = value(n - 1, i);
    return;
  }
  size_t k = size_t(std::upper_bound(keys.begin(), keys.end(), float(t)) - keys.begin()) - 1;
  k = std::min(k, n - 2);
  double td = double(keys[k + 1]) - keys[k];
  double s = td > 0 ? (t - keys[k]) / td : 0.0;
  for (uint32_t i = 0; i < T; ++i) {
    double v;
    if (interpolation == "STEP") {
      v = value(k, i);
    } else if (cubic) {
      // glTF 2.0 Appendix C: p(s) = (2s^3 - 3s^2 + 1) v_k + td (s^3 - 2s^2 + s) b_k
      //                           + (-2s^3 + 3s^2) v_k+1 + td (s^3 - s^2) a_k+1
      double s2 = s * s, s3 = s2 * s;
      double bk = values[(3 * k + 2) * T + i];       // out-tangent of key k
      double ak1 = values[(3 * (k + 1)) * T + i];    // in-tangent of key k+1
      v = (2 * s3 - 3 * s2 + 1) * value(k, i) + td * (s3 - 2 * s2 + s) * bk +
          (-2 * s3 + 3 * s2) * value(k + 1, i) + td * (s3 - s2) * ak1;
    } else {
      v = (1 - s) * value(k, i) + s * value(k + 1, i);
    }
    out[i] = float(v);
  }
}

void EvaluateFrame(const AnimatedMesh& mesh, uint32_t frame, std::vector<float>* out) {
  out->assign(size_t(mesh.gltf_vertex_count()) * 3, 0.0f);
  const ClipData* clip = nullptr;
  for (const ClipData& c : mesh.clips)
    if (frame >= c.first_frame && frame < c.first_frame + c.times.size()) clip = &c;
  if (!clip) return;
  const float* w = clip->weights.data() + size_t(frame - clip->first_frame) * mesh.target_count;
  // Only the targets with a non-zero weight (glTF 2.0 section 3.7.2.2): a vertex cache has one
  // per frame (sample.hpp), so summing over all of them made F frames cost F^2 V. Skipping a
  // term 0 * delta (delta is finite, ReadFloats checks it) adds +-0, which leaves every sum
  // unchanged except the sign of an exact zero; that one case is summed in full below.
  std::vector<uint32_t> active;
  for (uint32_t i = 0; i < mesh.target_count; ++i)
    if (w[i] != 0.0f) active.push_back(i);
  size_t offset = 0;
  for (const PrimitiveData& p : mesh.primitives) {
    float* dst = out->data() + offset;
    for (size_t j = 0; j < p.base.size(); ++j) {
      // Accumulate in double, in target order: the same value for vertices with equal
      // trajectories (weld.cpp relies on it) and no order-dependent float rounding.
      double v = p.base[j];
      for (uint32_t i : active) v += double(w[i]) * p.delta[i][j];
      if (v == 0.0 && std::signbit(v)) {
        v = p.base[j];
        for (uint32_t i = 0; i < mesh.target_count; ++i) v += double(w[i]) * p.delta[i][j];
      }
      dst[j] = float(v);
    }
    offset += p.base.size();
  }
}

namespace {

Status ReadPrimitive(const Document& doc, int mesh_index, int prim_index, uint32_t target_count,
                     PrimitiveData* out, std::string* skip_reason) {
  const tinygltf::Model& m = doc.model;
  const tinygltf::Primitive& p = m.meshes[mesh_index].primitives[prim_index];
  std::string where = doc.path + ": " + MeshName(m, mesh_index) + ".primitives[" +
                      std::to_string(prim_index) + "]";
  out->primitive = prim_index;
  if (p.mode != -1 && p.mode != TINYGLTF_MODE_TRIANGLES) {
    *skip_reason = where + ": mode " + std::to_string(p.mode) + " is not TRIANGLES";
    return Status::Ok();
  }
  auto pos = p.attributes.find("POSITION");
  if (pos == p.attributes.end())
    return Err(StatusCode::kParseError, where + ": morph targets but no POSITION attribute");
  Status s = ReadFloats(m, pos->second, 3, where + ".attributes.POSITION", &out->base);
  if (!s.ok()) return s;
  out->vertex_count = uint32_t(out->base.size() / 3);
  for (const auto& kv : p.attributes) {
    size_t count = 0;
    s = AccessorCount(m, kv.second, where + ".attributes." + kv.first, &count);
    if (!s.ok()) return s;
    if (count != out->vertex_count)
      return Err(StatusCode::kParseError, where + ".attributes." + kv.first + ": count " +
                                              std::to_string(count) + ", POSITION has " +
                                              std::to_string(out->vertex_count));
  }
  if (p.targets.size() != target_count)
    return Err(StatusCode::kParseError,
               where + ".targets: " + std::to_string(p.targets.size()) +
                   " targets, the mesh's first primitive has " + std::to_string(target_count));
  out->delta.assign(target_count, std::vector<float>(out->base.size(), 0.0f));
  for (uint32_t t = 0; t < target_count; ++t) {
    std::string tw = where + ".targets[" + std::to_string(t) + "]";
    for (const auto& kv : p.targets[t]) {
      size_t count = 0;
      s = AccessorCount(m, kv.second, tw + "." + kv.first, &count);
      if (!s.ok()) return s;
      if (count != out->vertex_count)
        return Err(StatusCode::kParseError, tw + "." + kv.first + ": count " +
                                                std::to_string(count) + ", POSITION has " +
                                                std::to_string(out->vertex_count));
    }
    auto tp = p.targets[t].find("POSITION");
    if (tp == p.targets[t].end()) continue;
    s = ReadFloats(m, tp->second, 3, tw + ".POSITION", &out->delta[t]);
    if (!s.ok()) return s;
  }
  if (p.indices >= 0) {
    s = ReadIndices(m, p.indices, out->vertex_count, where + ".indices", &out->triangles);
    if (!s.ok()) return s;
  } else {
    out->triangles.resize(out->vertex_count);
    for (uint32_t i = 0; i < out->vertex_count; ++i) out->triangles[i] = i;
  }
  if (out->triangles.size() % 3 != 0)
    return Err(StatusCode::kParseError, where + ".indices: count " +
                                            std::to_string(out->triangles.size()) +
                                            " is not a multiple of 3");
  return Status::Ok();
}

Status ReadClip(const Document& doc, int a, int si, uint32_t T, const ReadOptions& options,
                ClipData* clip) {
  const tinygltf::Model& m = doc.model;
  const tinygltf::AnimationSampler& s = m.animations[a].samplers[si];
  std::string where = doc.path + ": animations[" + std::to_string(a) + "].samplers[" +
                      std::to_string(si) + "]";
  clip->animation = a;
  clip->sampler = si;
  clip->source_interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
  const std::string& ip = clip->source_interpolation;
  if (ip != "LINEAR" && ip != "STEP" && ip != "CUBICSPLINE")
    return Err(StatusCode::kParseError, where + ".interpolation: unknown '" + ip + "'");
  std::vector<float> keys, values;
  Status st = ReadFloats(m, s.input, 1, where + ".input", &keys);
  if (!st.ok()) return st;
  st = ReadFloats(m, s.output, 1, where + ".output", &values);
  if (!st.ok()) return st;
  if (keys.empty()) return Err(StatusCode::kParseError, where + ".input: no keyframes");
  for (size_t i = 1; i < keys.size(); ++i)
    if (!(keys[i] > keys[i - 1]))
      return Err(StatusCode::kParseError,
                 where + ".input: times not strictly increasing at key " + std::to_string(i));
  size_t expect = keys.size() * T * (ip == "CUBICSPLINE" ? 3 : 1);
  if (values.size() != expect)
    return Err(StatusCode::kParseError,
               where + ".output: count " + std::to_string(values.size()) + ", expected " +
                   std::to_string(expect) + " (" + std::to_string(keys.size()) + " keys x " +
                   std::to_string(T) + " targets" + (ip == "CUBICSPLINE" ? " x 3)" : ")"));
  if (options.fps > 0) {
    clip->at_keyframes = false;
    double t0 = keys.front(), t1 = keys.back();
    size_t n = size_t(std::floor((t1 - t0) * options.fps + 1e-6)) + 1;
    if (n > 1000000) return Err(StatusCode::kInvalidArgument, where + ": --fps gives too many frames");
    for (size_t i = 0; i < n; ++i) clip->times.push_back(float(t0 + i / options.fps));
    if (clip->times.back() < t1 - 1e-6) clip->times.push_back(t1);
  } else {
    clip->times = keys;
  }
  clip->weights.resize(clip->times.size() * T);
  for (size_t i = 0; i < clip->times.size(); ++i)
    SampleWeights(keys, values, ip, T, clip->times[i], clip->weights.data() + i * T);
  return Status::Ok();
}

}  // namespace

Status ReadAnimatedMeshes(const Document& doc, const ReadOptions& options,
                          std::vector<AnimatedMesh>* meshes, std::vector<std::string>* warnings) {
  const tinygltf::Model& m = doc.model;
  // Which (animation, sampler) pairs drive which mesh.
  std::map<int, std::vector<std::pair<int, int>>> drivers;
  std::map<std::pair<int, int>, int> sampler_mesh;
  for (size_t a = 0; a < m.animations.size(); ++a) {
    const tinygltf::Animation& an = m.animations[a];
    for (size_t c = 0; c < an.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = an.channels[c];
      std::string where = doc.path + ": animations[" + std::to_string(a) + "].channels[" +
                          std::to_string(c) + "]";
      if (ch.sampler < 0 || ch.sampler >= int(an.samplers.size()))
        return Err(StatusCode::kParseError, where + ".sampler: index out of range");
      if (ch.target_path != "weights") continue;
      if (ch.target_node < 0 || ch.target_node >= int(m.nodes.size()))
        return Err(StatusCode::kParseError, where + ".target.node: index out of range");
      int mesh = m.nodes[ch.target_node].mesh;
      if (mesh < 0 || mesh >= int(m.meshes.size()))
        return Err(StatusCode::kParseError,
                   where + ": targets weights of nodes[" + std::to_string(ch.target_node) +
                       "], which has no valid mesh");
      auto key = std::make_pair(int(a), ch.sampler);
      auto it = sampler_mesh.find(key);
      if (it != sampler_mesh.end() && it->second != mesh)
        return Err(StatusCode::kUnsupported,
                   doc.path + ": animations[" + std::to_string(a) + "].samplers[" +
                       std::to_string(ch.sampler) + "] drives meshes " +
                       std::to_string(it->second) + " and " + std::to_string(mesh) +
                       "; a weight sampler shared by two meshes is not supported");
      if (it == sampler_mesh.end()) {
        sampler_mesh[key] = mesh;
        drivers[mesh].push_back(key);
      }
    }
  }
  for (auto& kv : drivers) {
    int mi = kv.first;
    const tinygltf::Mesh& mesh = m.meshes[mi];
    std::string where = doc.path + ": " + MeshName(m, mi);
    if (mesh.primitives.empty()) return Err(StatusCode::kParseError, where + ": no primitives");
    uint32_t T = uint32_t(mesh.primitives[0].targets.size());
    if (T == 0) {
      warnings->push_back(where + ": weights are animated but the mesh has no morph targets; left as is");
      continue;
    }
    bool any_position = false;
    for (const auto& p : mesh.primitives)
      for (const auto& t : p.targets) any_position |= t.count("POSITION") > 0;
    if (!any_position) {
      warnings->push_back(where + ": no POSITION morph targets; left as is");
      continue;
    }
    AnimatedMesh am;
    am.mesh = mi;
    am.target_count = T;
    std::string skip;
    for (size_t p = 0; p < mesh.primitives.size() && skip.empty(); ++p) {
      PrimitiveData pd;
      Status s = ReadPrimitive(doc, mi, int(p), T, &pd, &skip);
      if (!s.ok()) return s;
      am.primitives.push_back(std::move(pd));
    }
    if (!skip.empty()) {
      warnings->push_back(skip + "; mesh left as is");
      continue;
    }
    if (!mesh.weights.empty() && mesh.weights.size() != T)
      return Err(StatusCode::kParseError, where + ".weights: " + std::to_string(mesh.weights.size()) +
                                              " values for " + std::to_string(T) + " targets");
    std::set<int> animated_nodes;
    for (const auto& an : m.animations)
      for (const auto& ch : an.channels)
        if (ch.target_path == "weights") animated_nodes.insert(ch.target_node);
    for (size_t n = 0; n < m.nodes.size(); ++n) {
      if (m.nodes[n].mesh != mi) continue;
      am.nodes.push_back(int(n));
      if (!animated_nodes.count(int(n)))
        warnings->push_back(where + ": nodes[" + std::to_string(n) +
                            "] instances the mesh without a weight animation; after packing it "
                            "shows frame 0 of the sequence");
    }
    for (const auto& d : kv.second) {
      ClipData clip;
      Status s = ReadClip(doc, d.first, d.second, T, options, &clip);
      if (!s.ok()) return s;
      clip.first_frame = am.frame_count();
      am.clips.push_back(std::move(clip));
    }
    if (options.frame_end > 0 || options.frame_begin > 0) {
      if (am.clips.size() != 1)
        return Err(StatusCode::kInvalidArgument,
                   where + ": --frames needs a mesh driven by exactly one clip (it has " +
                       std::to_string(am.clips.size()) + ")");
      ClipData& c = am.clips[0];
      uint32_t n = uint32_t(c.times.size());
      uint32_t b = options.frame_begin, e = options.frame_end ? options.frame_end : n;
      if (b >= e || e > n)
        return Err(StatusCode::kInvalidArgument, where + ": --frames " + std::to_string(b) + ":" +
                                                     std::to_string(e) + " outside 0:" +
                                                     std::to_string(n));
      c.times = std::vector<float>(c.times.begin() + b, c.times.begin() + e);
      c.weights = std::vector<float>(c.weights.begin() + size_t(b) * T, c.weights.begin() + size_t(e) * T);
      c.at_keyframes = false;
    }
    meshes->push_back(std::move(am));
  }
  return Status::Ok();
}

}  // namespace mpgltf
