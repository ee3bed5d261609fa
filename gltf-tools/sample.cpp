// The vertex-cache glTF (sample.hpp).
#include "sample.hpp"

#include <cmath>

namespace mpgltf {
namespace {

// Target f of `prim` holds frame f minus `base` (frames: F frames of V positions).
void AddFrameTargets(const float* base, const float* frames, uint32_t V, uint32_t F, tinygltf::Model* m,
                     tinygltf::Primitive* prim) {
  std::vector<float> delta(size_t(V) * 3);
  for (uint32_t f = 0; f < F; ++f) {
    const float* p = frames + size_t(f) * V * 3;
    for (size_t i = 0; i < delta.size(); ++i) delta[i] = p[i] - base[i];
    std::map<std::string, int> target;
    target["POSITION"] = AddFloatAccessor(m, delta.data(), V, TINYGLTF_TYPE_VEC3, delta.data(),
                                          TINYGLTF_TARGET_ARRAY_BUFFER);
    prim->targets.push_back(target);
  }
}

// One LINEAR weight animation playing F targets in turn (at f / fps, target f has weight 1),
// with a channel to each of `nodes`.
void AddFrameAnimation(uint32_t F, const VertexCacheOptions& options, const std::vector<int>& nodes,
                       tinygltf::Model* m) {
  std::vector<float> times(F), weights(size_t(F) * F, 0.0f);
  for (uint32_t f = 0; f < F; ++f) {
    times[f] = float(f / options.fps);
    weights[size_t(f) * F + f] = 1.0f;
  }
  tinygltf::Animation anim;
  anim.name = options.name;
  tinygltf::AnimationSampler s;
  s.input = AddFloatAccessor(m, times.data(), F, TINYGLTF_TYPE_SCALAR, times.data());
  s.output = AddFloatAccessor(m, weights.data(), weights.size(), TINYGLTF_TYPE_SCALAR);
  s.interpolation = "LINEAR";
  anim.samplers.push_back(s);
  for (int n : nodes) {
    tinygltf::AnimationChannel ch;
    ch.sampler = 0;
    ch.target_node = n;
    ch.target_path = "weights";
    anim.channels.push_back(ch);
  }
  m->animations.push_back(anim);
}

}  // namespace

void BuildVertexCacheModel(const morphpack::DynamicMesh& dm, const VertexCacheOptions& options,
                           tinygltf::Model* m) {
  *m = tinygltf::Model();
  m->asset.version = "2.0";
  m->asset.generator = "morphpack";
  const uint32_t V = dm.vertex_count, F = dm.frame_count;
  const float* f0 = dm.frame(0);
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      AddFloatAccessor(m, f0, V, TINYGLTF_TYPE_VEC3, f0, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (options.normals) {
    std::vector<double> n(size_t(V) * 3, 0.0);
    for (size_t t = 0; t + 2 < dm.triangles.size(); t += 3) {
      const float* a = f0 + dm.triangles[t] * 3;
      const float* b = f0 + dm.triangles[t + 1] * 3;
      const float* c = f0 + dm.triangles[t + 2] * 3;
      double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
      double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) n[size_t(dm.triangles[t + k]) * 3 + i] += cr[i];
    }
    std::vector<float> nf(n.size());
    for (uint32_t v = 0; v < V; ++v) {
      double l = std::sqrt(n[v * 3] * n[v * 3] + n[v * 3 + 1] * n[v * 3 + 1] + n[v * 3 + 2] * n[v * 3 + 2]);
      for (int i = 0; i < 3; ++i) nf[v * 3 + i] = l > 0 ? float(n[v * 3 + i] / l) : (i == 2 ? 1.0f : 0.0f);
    }
    prim.attributes["NORMAL"] = AddFloatAccessor(m, nf.data(), V, TINYGLTF_TYPE_VEC3, nullptr,
                                                 TINYGLTF_TARGET_ARRAY_BUFFER);
  }
  uint32_t max_index = 0;
  for (uint32_t i : dm.triangles) max_index = std::max(max_index, i);
  prim.indices = AddIndexAccessor(m, dm.triangles, max_index, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  AddFrameTargets(f0, dm.positions.data(), V, F, m, &prim);
  tinygltf::Mesh mesh;
  mesh.name = options.name;
  mesh.primitives.push_back(prim);
  mesh.weights.assign(F, 0.0);
  m->meshes.push_back(mesh);
  tinygltf::Node node;
  node.name = options.name;
  node.mesh = 0;
  m->nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  m->scenes.push_back(scene);
  m->defaultScene = 0;

  AddFrameAnimation(F, options, {0}, m);
  CompactBuffers(m, {}, {});
}

Status AttachPointCache(const morphpack::PointCache& cache, uint32_t begin, uint32_t end,
                        const VertexCacheOptions& options, const std::string& where, tinygltf::Model* m) {
  if (end == 0 || end > cache.frame_count) end = cache.frame_count;
  if (begin >= end)
    return Err(StatusCode::kInvalidArgument, where + "--frames select nothing of the cache's " +
                                                 std::to_string(cache.frame_count) + " frames");
  int found_mesh = -1, found_prim = -1;
  for (size_t mi = 0; mi < m->meshes.size(); ++mi)
    for (size_t pi = 0; pi < m->meshes[mi].primitives.size(); ++pi) {
      auto it = m->meshes[mi].primitives[pi].attributes.find("POSITION");
      if (it == m->meshes[mi].primitives[pi].attributes.end()) continue;
      size_t count = 0;
      Status s = AccessorCount(*m, it->second, "meshes[" + std::to_string(mi) + "].primitives[" + std::to_string(pi) + "].attributes.POSITION", &count);
      if (!s.ok()) return s.Wrap(where.substr(0, where.size() - 2));
      if (count != cache.point_count) continue;
      if (found_mesh >= 0)
        return Err(StatusCode::kInvalidArgument,
                   where + "meshes[" + std::to_string(found_mesh) + "] and meshes[" + std::to_string(mi) +
                       "] both have a primitive of " + std::to_string(count) + " vertices: which one the cache animates is ambiguous");
      found_mesh = int(mi);
      found_prim = int(pi);
    }
  if (found_mesh < 0)
    return Err(StatusCode::kInvalidArgument, where + "no primitive has " + std::to_string(cache.point_count) +
                                                 " vertices, the point cache's point count");
  tinygltf::Mesh& mesh = m->meshes[size_t(found_mesh)];
  tinygltf::Primitive& prim = mesh.primitives[size_t(found_prim)];
  const std::string field = "meshes[" + std::to_string(found_mesh) + "]";
  for (const tinygltf::Primitive& p : mesh.primitives)
    if (!p.targets.empty())
      return Err(StatusCode::kInvalidArgument, where + field + ": already has morph targets; a point cache replaces none");
  if (mesh.primitives.size() != 1)
    return Err(StatusCode::kInvalidArgument, where + field + ": has " + std::to_string(mesh.primitives.size()) +
                                                 " primitives; a point cache animates a mesh of one primitive");
  std::vector<int> nodes;
  for (size_t n = 0; n < m->nodes.size(); ++n)
    if (m->nodes[n].mesh == found_mesh) nodes.push_back(int(n));
  if (nodes.empty()) return Err(StatusCode::kInvalidArgument, where + field + ": no node instances it");
  std::vector<float> base;
  Status s = ReadFloats(*m, prim.attributes["POSITION"], 3, field + ".primitives[0].attributes.POSITION", &base);
  if (!s.ok()) return s.Wrap(where.substr(0, where.size() - 2));
  const uint32_t V = cache.point_count, F = end - begin;
  AddFrameTargets(base.data(), cache.positions.data() + size_t(begin) * V * 3, V, F, m, &prim);
  mesh.weights.assign(F, 0.0);
  for (int n : nodes) m->nodes[size_t(n)].weights.clear();
  AddFrameAnimation(F, options, nodes, m);
  return Status::Ok();
}

}  // namespace mpgltf
