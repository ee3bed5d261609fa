// The vertex-cache glTF (sample.hpp).
#include "sample.hpp"

#include <cmath>

namespace mpgltf {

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
  std::vector<float> delta(size_t(V) * 3);
  for (uint32_t f = 0; f < F; ++f) {
    const float* p = dm.frame(f);
    for (size_t i = 0; i < delta.size(); ++i) delta[i] = p[i] - f0[i];
    std::map<std::string, int> target;
    target["POSITION"] = AddFloatAccessor(m, delta.data(), V, TINYGLTF_TYPE_VEC3, delta.data(),
                                          TINYGLTF_TARGET_ARRAY_BUFFER);
    prim.targets.push_back(target);
  }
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
  tinygltf::AnimationChannel ch;
  ch.sampler = 0;
  ch.target_node = 0;
  ch.target_path = "weights";
  anim.channels.push_back(ch);
  m->animations.push_back(anim);
  CompactBuffers(m, {}, {});
}

}  // namespace mpgltf
