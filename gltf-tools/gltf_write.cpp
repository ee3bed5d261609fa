// pack: encoding morph-animated meshes into EXT_morph_pca_compression (gltf_write.hpp).
#include "gltf_write.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "extension.hpp"
#include "gltf_unpack.hpp"
#include "weld.hpp"

namespace mpgltf {
namespace {

struct ProgressState {
  std::string label;
  bool tty = false;
  int last_percent = -1;
  std::string last_phase;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
};

void PrintProgress(double fraction, const char* phase, void* user) {
  auto* st = static_cast<ProgressState*>(user);
  int percent = int(std::clamp(fraction, 0.0, 1.0) * 100.0 + 0.5);
  std::string ph = phase ? phase : "";
  if (percent == st->last_percent && ph == st->last_phase) return;
  // Not a terminal: one line per phase and per 10 %, so logs stay short.
  if (!st->tty && ph == st->last_phase && percent / 10 == st->last_percent / 10) return;
  st->last_percent = percent;
  st->last_phase = ph;
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - st->start).count();
  std::fprintf(stderr, st->tty ? "\r%s: %-12s %3d%% %6.1fs\x1b[K" : "%s: %s %d%% %.1fs\n",
               st->label.c_str(), ph.c_str(), percent, secs);
  std::fflush(stderr);
}

void EraseTargetNames(tinygltf::Mesh* mesh) {
  // extras.targetNames names the source targets, which the decoded form replaces.
  if (!mesh->extras.IsObject()) return;
  auto& obj = mesh->extras.Get<tinygltf::Value::Object>();
  obj.erase("targetNames");
}

}  // namespace

int64_t LayOutForProgressiveLoading(tinygltf::Model* m, const std::vector<MeshExtension>& exts,
                                    const std::vector<int>& mesh_indices) {
  if (m->buffers.size() != 1) return -1;
  // Rank of every buffer view: 0 what the first display needs besides the stream (indices,
  // vertex maps, static attributes, animation times, images, other meshes), 1 HEADER,
  // CONNECTIVITY, BASIS, GROUPING, COARSE of each mesh, 2 the LEVEL sections, 3 fallback data.
  std::vector<int> rank(m->bufferViews.size(), 0);
  std::vector<size_t> order_key(m->bufferViews.size());
  for (size_t v = 0; v < order_key.size(); ++v) order_key[v] = v;
  size_t key = order_key.size();
  for (const MeshExtension& e : exts)
    for (int v : {e.header, e.connectivity, e.basis, e.grouping, e.coarse})
      if (v >= 0 && v < int(rank.size())) rank[size_t(v)] = 1, order_key[size_t(v)] = key++;
  for (const MeshExtension& e : exts)
    for (int v : e.levels)
      if (v >= 0 && v < int(rank.size())) rank[size_t(v)] = 2, order_key[size_t(v)] = key++;
  // The decoded form's accessors of the compressed meshes: fallback data only if no other
  // accessor or image shares the view.
  std::vector<int> fallback_users(m->bufferViews.size(), 0), other_users(m->bufferViews.size(), 0);
  std::vector<bool> decoded_accessor(m->accessors.size(), false);
  auto mark = [&](int a) {
    if (a >= 0 && a < int(decoded_accessor.size())) decoded_accessor[size_t(a)] = true;
  };
  for (int mi : mesh_indices) {
    if (mi < 0 || mi >= int(m->meshes.size())) continue;
    for (const tinygltf::Primitive& p : m->meshes[size_t(mi)].primitives) {
      auto it = p.attributes.find("POSITION");
      if (it != p.attributes.end()) mark(it->second);
      for (const auto& t : p.targets)
        for (const auto& kv : t) mark(kv.second);
    }
  }
  for (const MeshExtension& e : exts)
    for (const ExtClip& c : e.clips) mark(m->animations[size_t(c.animation)].samplers[size_t(c.sampler)].output);
  for (size_t a = 0; a < m->accessors.size(); ++a) {
    const int v = m->accessors[a].bufferView;
    if (v >= 0 && v < int(rank.size())) (decoded_accessor[a] ? fallback_users : other_users)[size_t(v)]++;
  }
  for (const tinygltf::Image& im : m->images)
    if (im.bufferView >= 0 && im.bufferView < int(rank.size())) other_users[size_t(im.bufferView)]++;
  for (size_t v = 0; v < rank.size(); ++v)
    if (rank[v] == 0 && fallback_users[v] > 0 && other_users[v] == 0) rank[v] = 3;
  std::vector<size_t> order(rank.size());
  for (size_t v = 0; v < order.size(); ++v) order[v] = v;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return rank[a] != rank[b] ? rank[a] < rank[b] : order_key[a] < order_key[b];
  });
  const std::vector<unsigned char> old = m->buffers[0].data;
  std::vector<unsigned char>& data = m->buffers[0].data;
  data.clear();
  int64_t fallback_offset = -1;
  for (size_t v : order) {
    tinygltf::BufferView& bv = m->bufferViews[v];
    while (data.size() % 4) data.push_back(0);
    if (rank[v] == 3 && fallback_offset < 0) fallback_offset = int64_t(data.size());
    const size_t from = bv.byteOffset;
    bv.byteOffset = data.size();
    data.insert(data.end(), old.begin() + std::ptrdiff_t(from), old.begin() + std::ptrdiff_t(from + bv.byteLength));
  }
  while (data.size() % 4) data.push_back(0);
  return fallback_offset;
}

Status PackDocument(Document* doc, const PackOptions& options, PackReport* report) {
  std::vector<AnimatedMesh> meshes;
  Status s = ReadAnimatedMeshes(*doc, options.read, &meshes, &report->warnings);
  if (!s.ok()) return s;
  tinygltf::Model& m = doc->model;
  if (meshes.empty()) {
    // Not an error: like gltfpack, the file is written with everything passed through.
    report->warnings.push_back(doc->path + ": no mesh with morph-target animation (a weights "
                               "channel driving a mesh with POSITION targets); nothing compressed");
    CompactBuffers(&m, {}, {});
    return Status::Ok();
  }
  std::vector<MeshExtension> exts(meshes.size());
  for (size_t mi = 0; mi < meshes.size(); ++mi) {
    const AnimatedMesh& am = meshes[mi];
    std::string where = doc->path + ": " + MeshName(m, am.mesh);
    WeldResult weld;
    Weld(am, &weld);
    uint32_t distinct = weld.vertex_count;
    if (!ShouldWeld(am.gltf_vertex_count(), weld.vertex_count)) Concatenate(am, &weld);
    morphpack::DynamicMesh dm;
    dm.vertex_count = weld.vertex_count;
    dm.frame_count = am.frame_count();
    dm.triangles = weld.triangles;
    dm.positions.resize(size_t(dm.vertex_count) * dm.frame_count * 3);
    std::vector<float> frame;
    for (uint32_t f = 0; f < dm.frame_count; ++f) {
      EvaluateFrame(am, f, &frame);
      float* dst = dm.frame(f);
      for (uint32_t v = 0; v < dm.vertex_count; ++v)
        for (int a = 0; a < 3; ++a) dst[v * 3 + a] = frame[size_t(weld.representative[v]) * 3 + a];
    }
    // The source displacements are not read again (the frames are in dm): a vertex cache holds
    // one target per frame, as large as the frames themselves, so they go before the encoder
    // allocates its own copies.
    for (PrimitiveData& p : meshes[mi].primitives) std::vector<std::vector<float>>().swap(p.delta);
    morphpack::EncoderOptions eo = options.encoder;
    // The triangles go into the stream (spec 3.2) when the form allows it: required (no
    // fallback needs plain indices), one primitive, no welding, and every attribute of it
    // plain enough to be reordered with the vertices.
    tinygltf::Primitive& prim0 = m.meshes[size_t(am.mesh)].primitives[0];
    bool in_stream = options.required && !options.keep_vertex_order && am.primitives.size() == 1 &&
                     m.meshes[size_t(am.mesh)].primitives.size() == 1 && weld.vertex_count == am.gltf_vertex_count();
    for (uint32_t i = 0; in_stream && i < weld.vertex_map[0].size(); ++i) in_stream = weld.vertex_map[0][i] == i;
    for (const auto& kv : prim0.attributes) {
      if (!in_stream || kv.first == "POSITION") continue;
      const int ai = kv.second;
      in_stream = ai >= 0 && ai < int(m.accessors.size()) && !m.accessors[size_t(ai)].sparse.isSparse &&
                  m.accessors[size_t(ai)].bufferView >= 0 && m.accessors[size_t(ai)].count == dm.vertex_count;
    }
    eo.connectivity_in_stream = in_stream;
    // The error target is checked on decoded positions weighted by how many glTF vertices
    // each welded vertex stands for, which is what `eval` measures (spec A.12.8); without
    // welding every weight is 1 and none is passed.
    if (weld.vertex_count != am.gltf_vertex_count()) {
      eo.vertex_weights.assign(weld.vertex_count, 0.0);
      for (const auto& map : weld.vertex_map)
        for (uint32_t w : map) eo.vertex_weights[w] += 1.0;
    }
    // Each basis vector adds three target accessors (about 105 bytes of JSON each, with
    // min/max) and three target entries to every primitive: let the search see that cost.
    eo.container_bytes_per_basis = 330.0 * double(m.meshes[size_t(am.mesh)].primitives.size());
    ProgressState ps;
    ps.label = "pack " + MeshName(m, am.mesh);
    ps.tty = isatty(2);
    if (options.progress) {
      eo.progress = PrintProgress;
      eo.progress_user = &ps;
    }
    morphpack::EncodeResult result;
    s = morphpack::Encode(dm, eo, &result);
    if (options.progress && ps.tty && ps.last_percent >= 0) std::fprintf(stderr, "\n");
    if (!s.ok()) return s.Wrap(where + ": encoding " + std::to_string(dm.vertex_count) +
                               " welded vertices, " + std::to_string(dm.frame_count) + " frames");

    MeshExtension& e = exts[mi];
    e.vertex_count = dm.vertex_count;
    e.frame_count = dm.frame_count;
    e.basis_count = result.stats.basis_count;
    e.level_count = result.stats.level_count;
    e.step = result.stats.step;
    e.kg_error = result.stats.kg_error;
    e.max_error = result.stats.max_error;
    for (const morphpack::EncodedSection& sec : result.sections) {
      int view = AddBufferView(&m, sec.bytes.data(), sec.bytes.size());
      switch (sec.kind) {
        case morphpack::SectionKind::kHeader: e.header = view; break;
        case morphpack::SectionKind::kBasis: e.basis = view; break;
        case morphpack::SectionKind::kGrouping: e.grouping = view; break;
        case morphpack::SectionKind::kCoarse: e.coarse = view; break;
        case morphpack::SectionKind::kLevel: e.levels.push_back(view); break;
        case morphpack::SectionKind::kConnectivity: e.connectivity = view; break;
      }
    }
    if (e.header < 0 || e.basis < 0 || e.grouping < 0 || e.coarse < 0 ||
        e.levels.size() != e.level_count)
      return Err(StatusCode::kInternal, where + ": the encoder returned an incomplete section list");
    if (in_stream) {
      // The vertices now have the stream's order: the other attributes follow it (new
      // accessors, so that one shared with another primitive is left as it was).
      for (auto& kv : prim0.attributes) {
        if (kv.first == "POSITION") continue;
        const int moved = PermutedAccessor(&m, kv.second, result.vertex_order);
        if (moved < 0)
          return Err(StatusCode::kInternal, where + ".attributes." + kv.first + ": could not reorder its vertices");
        kv.second = moved;
      }
      prim0.indices = AddIndexAccessorWithoutData(&m, result.triangles.size(), dm.vertex_count - 1);
    }
    // Vertex maps; the concatenation map is not stored (spec: vertexMap omitted).
    uint32_t offset = 0;
    for (size_t pi = 0; pi < am.primitives.size(); ++pi) {
      const std::vector<uint32_t>& map = weld.vertex_map[pi];
      bool identity = true;
      for (uint32_t i = 0; i < map.size() && identity; ++i) identity = map[i] == offset + i;
      e.vertex_maps.push_back(identity ? -1 : AddIndexAccessor(&m, map, dm.vertex_count - 1, 0));
      offset += am.primitives[pi].vertex_count;
    }
    // Clips: the sampler keeps its input when sampled at its keyframes; STEP stays STEP then.
    for (const ClipData& c : am.clips) {
      ExtClip ec;
      ec.animation = c.animation;
      ec.sampler = c.sampler;
      ec.first_frame = c.first_frame;
      ec.frame_count = uint32_t(c.times.size());
      e.clips.push_back(ec);
      tinygltf::AnimationSampler& smp = m.animations[c.animation].samplers[c.sampler];
      if (!c.at_keyframes)
        smp.input = AddFloatAccessor(&m, c.times.data(), c.times.size(), TINYGLTF_TYPE_SCALAR, c.times.data());
      smp.interpolation = (c.at_keyframes && c.source_interpolation == "STEP") ? "STEP" : "LINEAR";
    }
    // Decode what was just written, through the same path a loader takes (this also checks
    // the stream), and write the decoded form.
    DecodedMesh decoded;
    s = DecodeMeshExtension(*doc, am.mesh, e, -1, false, &decoded);
    if (!s.ok()) return s.Wrap("pack: decoding the new stream failed");
    if (!options.legacy_form) {
      // Version 2 (spec 3.1): the scaling of section 2 and the stream's features in the JSON.
      VertexRanges ranges;
      ComputeVertexRanges(decoded, &ranges);
      e.form = ChooseDecodedForm(decoded, ranges);
      e.animated_boxes = AnimatedBoxes(decoded, ranges);
      e.has_features = true;
      e.features = StreamFeatures(decoded.info);
    }
    ApplyDecoded(&m, am.mesh, e, decoded, e.form, !options.required);
    EraseTargetNames(&m.meshes[am.mesh]);

    MeshReport mr;
    mr.mesh = am.mesh;
    mr.name = m.meshes[am.mesh].name;
    mr.gltf_vertices = am.gltf_vertex_count();
    mr.welded_vertices = weld.vertex_count;
    mr.distinct_trajectories = distinct;
    mr.triangles = uint32_t(weld.triangles.size() / 3);
    mr.dropped_triangles = weld.dropped_triangles;
    mr.frames = dm.frame_count;
    mr.clips = uint32_t(am.clips.size());
    mr.primitives = uint32_t(am.primitives.size());
    mr.stats = result.stats;
    report->meshes.push_back(mr);
  }
  auto add = [](std::vector<std::string>* v) {
    if (std::find(v->begin(), v->end(), kExtensionName) == v->end()) v->push_back(kExtensionName);
  };
  add(&m.extensionsUsed);
  if (options.required) add(&m.extensionsRequired);
  std::vector<int*> acc, views;
  for (MeshExtension& e : exts) {
    for (int* p : e.accessor_refs()) acc.push_back(p);
    for (int* p : e.view_refs()) views.push_back(p);
  }
  CompactBuffers(&m, acc, views);
  std::vector<int> mesh_indices;
  for (const AnimatedMesh& am : meshes) mesh_indices.push_back(am.mesh);
  const int64_t fallback_offset = options.legacy_form ? -1 : LayOutForProgressiveLoading(&m, exts, mesh_indices);
  std::vector<std::pair<int, nlohmann::ordered_json>> objects;
  for (size_t mi = 0; mi < meshes.size(); ++mi) objects.push_back({meshes[mi].mesh, ToJson(exts[mi])});
  report->fixup = [objects, fallback_offset](nlohmann::ordered_json* j) {
    for (const auto& o : objects) (*j)["meshes"][o.first]["extensions"][kExtensionName] = o.second;
    // The fallback marker (spec 8.3): loaders with the extension need no byte from here on.
    if (fallback_offset >= 0 && j->contains("buffers") && !(*j)["buffers"].empty())
      (*j)["buffers"][0]["extensions"][kExtensionName] = {{"fallbackByteOffset", fallback_offset}};
  };
  return Status::Ok();
}

}  // namespace mpgltf
