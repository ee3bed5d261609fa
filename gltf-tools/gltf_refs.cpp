// Reference checks of a loaded glTF (gltf_refs.hpp).
#include "gltf_refs.hpp"

#include <string>

namespace mpgltf {
namespace {

class RefChecker {
 public:
  RefChecker(const tinygltf::Model& m, const std::string& path) : m_(m), path_(path) {}

  // `index` of `field` must be -1 (absent) or name one of `count` objects of `kind`.
  void Ref(int index, size_t count, const std::string& field, const char* kind, bool optional = true) {
    if (!status_.ok()) return;
    if (index == -1 && optional) return;
    if (index < 0 || size_t(index) >= count)
      status_ = Err(StatusCode::kParseError, path_ + ": " + field + ": " + kind + " " + std::to_string(index) +
                                                 " does not exist (" + std::to_string(count) + " " + kind +
                                                 (count == 1 ? "" : "s") + ")");
  }
  void Accessor(int i, const std::string& f, bool optional = true) { Ref(i, m_.accessors.size(), f, "accessor", optional); }
  void View(int i, const std::string& f, bool optional = true) { Ref(i, m_.bufferViews.size(), f, "bufferView", optional); }
  void Node(int i, const std::string& f, bool optional = true) { Ref(i, m_.nodes.size(), f, "node", optional); }
  void Texture(int i, const std::string& f) { Ref(i, m_.textures.size(), f, "texture"); }

  Status Run() {
    for (size_t i = 0; i < m_.accessors.size(); ++i) {
      const tinygltf::Accessor& a = m_.accessors[i];
      const std::string f = "accessors[" + std::to_string(i) + "]";
      View(a.bufferView, f + ".bufferView");
      if (a.sparse.isSparse) {
        View(a.sparse.indices.bufferView, f + ".sparse.indices.bufferView", false);
        View(a.sparse.values.bufferView, f + ".sparse.values.bufferView", false);
      }
    }
    for (size_t i = 0; i < m_.meshes.size(); ++i)
      for (size_t j = 0; j < m_.meshes[i].primitives.size(); ++j) {
        const tinygltf::Primitive& p = m_.meshes[i].primitives[j];
        const std::string f = "meshes[" + std::to_string(i) + "].primitives[" + std::to_string(j) + "]";
        for (const auto& [name, index] : p.attributes) Accessor(index, f + ".attributes." + name, false);
        Accessor(p.indices, f + ".indices");
        Ref(p.material, m_.materials.size(), f + ".material", "material");
        for (size_t t = 0; t < p.targets.size(); ++t)
          for (const auto& [name, index] : p.targets[t]) Accessor(index, f + ".targets[" + std::to_string(t) + "]." + name, false);
      }
    for (size_t i = 0; i < m_.nodes.size(); ++i) {
      const tinygltf::Node& n = m_.nodes[i];
      const std::string f = "nodes[" + std::to_string(i) + "]";
      Ref(n.mesh, m_.meshes.size(), f + ".mesh", "mesh");
      Ref(n.skin, m_.skins.size(), f + ".skin", "skin");
      Ref(n.camera, m_.cameras.size(), f + ".camera", "camera");
      for (size_t c = 0; c < n.children.size(); ++c) Node(n.children[c], f + ".children[" + std::to_string(c) + "]", false);
    }
    for (size_t i = 0; i < m_.scenes.size(); ++i)
      for (size_t k = 0; k < m_.scenes[i].nodes.size(); ++k)
        Node(m_.scenes[i].nodes[k], "scenes[" + std::to_string(i) + "].nodes[" + std::to_string(k) + "]", false);
    Ref(m_.defaultScene, m_.scenes.size(), "scene", "scene");
    for (size_t i = 0; i < m_.skins.size(); ++i) {
      const tinygltf::Skin& s = m_.skins[i];
      const std::string f = "skins[" + std::to_string(i) + "]";
      Accessor(s.inverseBindMatrices, f + ".inverseBindMatrices");
      Node(s.skeleton, f + ".skeleton");
      for (size_t k = 0; k < s.joints.size(); ++k) Node(s.joints[k], f + ".joints[" + std::to_string(k) + "]", false);
    }
    for (size_t i = 0; i < m_.animations.size(); ++i) {
      const tinygltf::Animation& a = m_.animations[i];
      const std::string f = "animations[" + std::to_string(i) + "]";
      for (size_t s = 0; s < a.samplers.size(); ++s) {
        Accessor(a.samplers[s].input, f + ".samplers[" + std::to_string(s) + "].input", false);
        Accessor(a.samplers[s].output, f + ".samplers[" + std::to_string(s) + "].output", false);
      }
      for (size_t c = 0; c < a.channels.size(); ++c) {
        const std::string fc = f + ".channels[" + std::to_string(c) + "]";
        Ref(a.channels[c].sampler, a.samplers.size(), fc + ".sampler", "sampler", false);
        Node(a.channels[c].target_node, fc + ".target.node");
      }
    }
    for (size_t i = 0; i < m_.textures.size(); ++i) {
      const std::string f = "textures[" + std::to_string(i) + "]";
      Ref(m_.textures[i].source, m_.images.size(), f + ".source", "image");
      Ref(m_.textures[i].sampler, m_.samplers.size(), f + ".sampler", "sampler");
    }
    for (size_t i = 0; i < m_.materials.size(); ++i) {
      const tinygltf::Material& mat = m_.materials[i];
      const std::string f = "materials[" + std::to_string(i) + "]";
      Texture(mat.pbrMetallicRoughness.baseColorTexture.index, f + ".pbrMetallicRoughness.baseColorTexture.index");
      Texture(mat.pbrMetallicRoughness.metallicRoughnessTexture.index, f + ".pbrMetallicRoughness.metallicRoughnessTexture.index");
      Texture(mat.normalTexture.index, f + ".normalTexture.index");
      Texture(mat.occlusionTexture.index, f + ".occlusionTexture.index");
      Texture(mat.emissiveTexture.index, f + ".emissiveTexture.index");
    }
    return status_;
  }

 private:
  const tinygltf::Model& m_;
  const std::string& path_;
  Status status_;
};

}  // namespace

Status CheckReferences(const tinygltf::Model& model, const std::string& path) {
  return RefChecker(model, path).Run();
}

}  // namespace mpgltf
