// The mesh extension object: JSON in and out (extension.hpp, spec/README.md).
#include "extension.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

namespace mpgltf {

std::vector<int> MeshExtension::section_views() const {
  std::vector<int> v = {header};
  if (connectivity >= 0) v.push_back(connectivity);
  v.insert(v.end(), {basis, grouping, coarse});
  v.insert(v.end(), levels.begin(), levels.end());
  return v;
}

std::vector<int*> MeshExtension::accessor_refs() {
  std::vector<int*> r;
  for (int& a : vertex_maps) r.push_back(&a);
  return r;
}

std::vector<int*> MeshExtension::view_refs() {
  std::vector<int*> r = {&header, &basis, &grouping, &coarse};
  if (connectivity >= 0) r.push_back(&connectivity);
  for (int& l : levels) r.push_back(&l);
  return r;
}

bool HasExtension(const tinygltf::Mesh& mesh) { return mesh.extensions.count(kExtensionName) > 0; }

double ShortestFloat(float f) {
  char buf[32];
  for (int p = 6; p <= 9; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, double(f));
    if (float(std::strtod(buf, nullptr)) == f) break;
  }
  return std::strtod(buf, nullptr);
}

nlohmann::ordered_json ToJson(const MeshExtension& e) {
  nlohmann::ordered_json o;
  o["vertexCount"] = e.vertex_count;
  o["frameCount"] = e.frame_count;
  o["basisCount"] = e.basis_count;
  o["levelCount"] = e.level_count;
  o["sections"] = {{"header", e.header}};
  if (e.connectivity >= 0) o["sections"]["connectivity"] = e.connectivity;
  o["sections"]["basis"] = e.basis;
  o["sections"]["grouping"] = e.grouping;
  o["sections"]["coarse"] = e.coarse;
  o["sections"]["levels"] = e.levels;
  o["primitives"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < e.vertex_maps.size(); ++i) {
    const int m = e.vertex_maps[i];
    nlohmann::ordered_json p = nlohmann::ordered_json::object();
    if (m >= 0) p["vertexMap"] = m;
    if (i < e.animated_boxes.size() && e.animated_boxes[i].size() == 6) {
      nlohmann::ordered_json lo = nlohmann::ordered_json::array(), hi = nlohmann::ordered_json::array();
      for (int a = 0; a < 3; ++a) {
        lo.push_back(ShortestFloat(e.animated_boxes[i][size_t(a)]));
        hi.push_back(ShortestFloat(e.animated_boxes[i][size_t(a) + 3]));
      }
      p["animatedMin"] = lo;
      p["animatedMax"] = hi;
    }
    o["primitives"].push_back(p);
  }
  o["clips"] = nlohmann::ordered_json::array();
  for (const ExtClip& c : e.clips)
    o["clips"].push_back({{"animation", c.animation},
                          {"sampler", c.sampler},
                          {"firstFrame", c.first_frame},
                          {"frameCount", c.frame_count}});
  o["quantizationStep"] = e.step;
  if (e.kg_error >= 0) o["kgError"] = e.kg_error;
  if (e.max_error >= 0) o["maxError"] = e.max_error;
  if (e.has_features) o["streamFeatures"] = e.features;
  if (e.form.present) {
    nlohmann::ordered_json off = nlohmann::ordered_json::array(), sc = nlohmann::ordered_json::array(),
                           ex = nlohmann::ordered_json::array();
    for (int a = 0; a < 3; ++a) {
      const double c = ShortestFloat(e.form.offset[a]);
      if (c == std::floor(c) && std::fabs(c) < 1e15) off.push_back(int64_t(c)); else off.push_back(c);
      const double d = ShortestFloat(e.form.mean_scale[a]);
      if (d == std::floor(d) && std::fabs(d) < 1e15) sc.push_back(int64_t(d)); else sc.push_back(d);
      ex.push_back(e.form.exponent[a]);
    }
    o["decodedForm"] = {{"baseOffset", off}, {"meanScale", sc}, {"basisExponent", ex}};
  }
  return o;
}

namespace {

using Json = nlohmann::ordered_json;

struct Parser {
  std::string where;
  Status status;

  bool Fail(const char* code, const std::string& what) {
    if (status.ok()) status = Err(StatusCode::kParseError, std::string(code) + ": " + where + what);
    return false;
  }
  static bool IsUint(const Json& v) {
    if (v.is_number_unsigned()) return true;
    if (v.is_number_integer()) return v.get<int64_t>() >= 0;
    if (v.is_number_float()) {
      double d = v.get<double>();
      return d >= 0 && d == std::floor(d) && d < 4294967296.0;
    }
    return false;
  }
  bool Uint(const Json& o, const char* key, const std::string& path, uint32_t* out) {
    if (!o.contains(key)) return Fail("EXT_PROPERTY_INVALID", path + "." + key + ": missing");
    const Json& v = o[key];
    if (!IsUint(v) || v.get<double>() > 4294967295.0)
      return Fail("EXT_PROPERTY_INVALID", path + "." + key + ": not a non-negative integer");
    *out = uint32_t(v.get<double>());
    return true;
  }
  bool IndexValue(const Json& v, size_t limit, int* out, const char* code, const std::string& path) {
    if (!IsUint(v)) return Fail("EXT_PROPERTY_INVALID", path + ": not an index");
    double d = v.get<double>();
    if (d >= double(limit)) return Fail(code, path + ": " + std::to_string(uint64_t(d)) + " out of range");
    *out = int(d);
    return true;
  }
  bool Index(const Json& o, const char* key, size_t limit, int* out, const char* code,
             const std::string& path) {
    if (!o.contains(key)) return Fail("EXT_PROPERTY_INVALID", path + "." + key + ": missing");
    return IndexValue(o[key], limit, out, code, path + "." + key);
  }
};

}  // namespace

bool HasExtensionJson(const Document& doc, int mesh) {
  const Json& j = doc.json;
  return j.contains("meshes") && j["meshes"].is_array() && size_t(mesh) < j["meshes"].size() &&
         j["meshes"][mesh].is_object() && j["meshes"][mesh].contains("extensions") &&
         j["meshes"][mesh]["extensions"].is_object() &&
         j["meshes"][mesh]["extensions"].contains(kExtensionName);
}

Status ParseExtension(const Document& doc, int mesh_index, MeshExtension* e) {
  const tinygltf::Model& m = doc.model;
  const tinygltf::Mesh& mesh = m.meshes[mesh_index];
  Parser p;
  p.where = doc.path + ": " + MeshName(m, mesh_index) + ".extensions." + kExtensionName;
  *e = MeshExtension();
  if (!HasExtensionJson(doc, mesh_index)) {
    p.Fail("EXT_PROPERTY_INVALID", ": missing");
    return p.status;
  }
  const Json& o = doc.json["meshes"][mesh_index]["extensions"][kExtensionName];
  if (!o.is_object()) {
    p.Fail("EXT_PROPERTY_INVALID", ": not an object");
    return p.status;
  }
  p.Uint(o, "vertexCount", "", &e->vertex_count);
  p.Uint(o, "frameCount", "", &e->frame_count);
  p.Uint(o, "basisCount", "", &e->basis_count);
  p.Uint(o, "levelCount", "", &e->level_count);
  if (!p.status.ok()) return p.status;
  if (e->vertex_count == 0 || e->frame_count == 0)
    p.Fail("EXT_PROPERTY_INVALID", ": vertexCount and frameCount must be at least 1");
  // SECTION_VIEW_INVALID, SECTION_COUNT_MISMATCH, SECTION_VIEW_SHARED
  if (!o.contains("sections") || !o["sections"].is_object()) {
    p.Fail("EXT_PROPERTY_INVALID", ".sections: missing or not an object");
    return p.status;
  }
  const Json& s = o["sections"];
  size_t nv = m.bufferViews.size();
  p.Index(s, "header", nv, &e->header, "SECTION_VIEW_INVALID", ".sections");
  p.Index(s, "basis", nv, &e->basis, "SECTION_VIEW_INVALID", ".sections");
  p.Index(s, "grouping", nv, &e->grouping, "SECTION_VIEW_INVALID", ".sections");
  p.Index(s, "coarse", nv, &e->coarse, "SECTION_VIEW_INVALID", ".sections");
  if (s.contains("connectivity")) p.Index(s, "connectivity", nv, &e->connectivity, "SECTION_VIEW_INVALID", ".sections");
  if (!s.contains("levels") || !s["levels"].is_array()) {
    p.Fail("EXT_PROPERTY_INVALID", ".sections.levels: missing or not an array");
    return p.status;
  }
  const Json& lv = s["levels"];
  if (lv.size() != e->level_count)
    p.Fail("SECTION_COUNT_MISMATCH", ".sections.levels: " + std::to_string(lv.size()) +
                                         " views for levelCount " + std::to_string(e->level_count));
  for (size_t i = 0; i < lv.size() && p.status.ok(); ++i) {
    int v = -1;
    p.IndexValue(lv[i], nv, &v, "SECTION_VIEW_INVALID", ".sections.levels[" + std::to_string(i) + "]");
    e->levels.push_back(v);
  }
  if (!p.status.ok()) return p.status;
  std::set<int> seen;
  for (int v : e->section_views()) {
    if (!seen.insert(v).second)
      p.Fail("SECTION_VIEW_SHARED", ".sections: bufferViews[" + std::to_string(v) + "] used twice");
    const tinygltf::BufferView& bv = m.bufferViews[v];
    if (bv.byteStride != 0 || bv.target != 0)
      p.Fail("SECTION_VIEW_INVALID", ".sections: bufferViews[" + std::to_string(v) +
                                         "] has byteStride or target");
  }
  // PRIMITIVE_COUNT_MISMATCH, VERTEX_MAP_INVALID (the JSON part)
  if (!o.contains("primitives") || !o["primitives"].is_array()) {
    p.Fail("EXT_PROPERTY_INVALID", ".primitives: missing or not an array");
    return p.status;
  }
  const Json& pr = o["primitives"];
  if (pr.size() != mesh.primitives.size())
    p.Fail("PRIMITIVE_COUNT_MISMATCH", ".primitives: " + std::to_string(pr.size()) +
                                           " entries, the mesh has " +
                                           std::to_string(mesh.primitives.size()) + " primitives");
  for (size_t i = 0; i < pr.size() && p.status.ok(); ++i) {
    const Json& po = pr[i];
    std::string path = ".primitives[" + std::to_string(i) + "]";
    if (!po.is_object()) {
      p.Fail("EXT_PROPERTY_INVALID", path + ": not an object");
      break;
    }
    int map = -1;
    if (po.contains("vertexMap")) p.Index(po, "vertexMap", m.accessors.size(), &map, "VERTEX_MAP_INVALID", path);
    e->vertex_maps.push_back(map);
  }
  // CLIP_SAMPLER_INVALID, CLIP_RANGE_INVALID, CLIP_DUPLICATE (the JSON part)
  if (!o.contains("clips") || !o["clips"].is_array() || o["clips"].empty()) {
    p.Fail("EXT_PROPERTY_INVALID", ".clips: missing, empty or not an array");
    return p.status;
  }
  const Json& cl = o["clips"];
  std::set<std::pair<int, int>> samplers;
  for (size_t i = 0; i < cl.size() && p.status.ok(); ++i) {
    const Json& co = cl[i];
    std::string path = ".clips[" + std::to_string(i) + "]";
    if (!co.is_object()) {
      p.Fail("EXT_PROPERTY_INVALID", path + ": not an object");
      break;
    }
    ExtClip c;
    if (!p.Index(co, "animation", m.animations.size(), &c.animation, "CLIP_SAMPLER_INVALID", path)) break;
    if (!p.Index(co, "sampler", m.animations[c.animation].samplers.size(), &c.sampler,
                 "CLIP_SAMPLER_INVALID", path))
      break;
    if (!samplers.insert({c.animation, c.sampler}).second)
      p.Fail("CLIP_DUPLICATE", path + ": the sampler is listed twice");
    p.Uint(co, "firstFrame", path, &c.first_frame);
    p.Uint(co, "frameCount", path, &c.frame_count);
    if (p.status.ok() && (c.frame_count == 0 || c.first_frame >= e->frame_count ||
                          c.frame_count > e->frame_count - c.first_frame))
      p.Fail("CLIP_RANGE_INVALID", path + ": frames " + std::to_string(c.first_frame) + " + " +
                                       std::to_string(c.frame_count) + " outside frameCount " +
                                       std::to_string(e->frame_count));
    e->clips.push_back(c);
  }
  if (!p.status.ok()) return p.status;
  if (!o.contains("quantizationStep") || !o["quantizationStep"].is_number() ||
      !(o["quantizationStep"].get<double>() > 0))
    p.Fail("EXT_PROPERTY_INVALID", ".quantizationStep: missing or not a positive number");
  else
    e->step = o["quantizationStep"].get<double>();
  for (const char* key : {"kgError", "maxError"}) {
    if (!o.contains(key)) continue;
    const Json& v = o[key];
    if (!v.is_number() || !(v.get<double>() >= 0))
      p.Fail("EXT_PROPERTY_INVALID", std::string(".") + key + ": not a non-negative number");
    else
      (std::string(key) == "kgError" ? e->kg_error : e->max_error) = v.get<double>();
  }
  // Version 2 (spec 3.1): streamFeatures and decodedForm, both or neither (a file without
  // them is of the earlier form, read as c = 0, D = 1, exponent 0).
  const bool has_form = o.contains("decodedForm"), has_features = o.contains("streamFeatures");
  if (has_form != has_features)
    p.Fail("EXT_PROPERTY_INVALID", std::string(has_form ? ".streamFeatures" : ".decodedForm") +
                                       ": missing (decodedForm and streamFeatures go together)");
  if (has_features) {
    const Json& f = o["streamFeatures"];
    e->has_features = true;
    std::set<std::string> seen_features;
    if (!f.is_array()) p.Fail("EXT_PROPERTY_INVALID", ".streamFeatures: not an array");
    for (size_t i = 0; f.is_array() && i < f.size(); ++i) {
      if (!f[i].is_string() || !seen_features.insert(f[i].get<std::string>()).second) {
        p.Fail("EXT_PROPERTY_INVALID", ".streamFeatures[" + std::to_string(i) + "]: not a string, or listed twice");
        break;
      }
      e->features.push_back(f[i].get<std::string>());
    }
  }
  if (has_form) {
    const Json& d = o["decodedForm"];
    auto triple = [&](const char* key, auto check, auto store) {
      if (!d.is_object() || !d.contains(key) || !d[key].is_array() || d[key].size() != 3) {
        p.Fail("EXT_PROPERTY_INVALID", std::string(".decodedForm.") + key + ": missing or not an array of 3");
        return;
      }
      for (int a = 0; a < 3; ++a)
        if (!d[key][a].is_number() || !check(d[key][a].get<double>())) {
          p.Fail("EXT_PROPERTY_INVALID", std::string(".decodedForm.") + key + "[" + std::to_string(a) + "]: out of range");
          return;
        } else {
          store(a, d[key][a].get<double>());
        }
    };
    e->form.present = true;
    triple("baseOffset", [](double v) { return std::isfinite(v) && std::fabs(v) < 3.4e38; },
           [&](int a, double v) { e->form.offset[a] = float(v); });
    triple("meanScale", [](double v) { return std::isfinite(v) && v > 0 && v < 3.4e38 && float(v) > 0; },
           [&](int a, double v) { e->form.mean_scale[a] = float(v); });
    triple("basisExponent", [](double v) { return v == std::floor(v) && v >= -126 && v <= 103; },
           [&](int a, double v) { e->form.exponent[a] = int(v); });
  }
  return p.status;
}

}  // namespace mpgltf
