// Loading, saving and checked accessor access (gltf_model.hpp).
#include "gltf_model.hpp"
#include "gltf_refs.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace mpgltf {
namespace {

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Keeps the undecoded bytes of each image: tinygltf calls this for every image it loads
// (file URI, data URI or buffer view).
struct ImageCapture {
  std::map<int, std::vector<unsigned char>> bytes;
};

bool CaptureImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void* user) {
  auto* capture = static_cast<ImageCapture*>(user);
  capture->bytes[index].assign(bytes, bytes + size);
  image->image.clear();
  return true;
}

// Never called for buffer-view images (the only kind SaveDocument writes); returning false
// keeps tinygltf from encoding anything.
bool NoImageWrite(const std::string*, const std::string*, const tinygltf::Image*, bool,
                  std::string*, void*) {
  return false;
}

std::string MimeFromUri(const std::string& uri) {
  if (uri.compare(0, 5, "data:") == 0) {
    size_t semi = uri.find(';');
    if (semi != std::string::npos) return uri.substr(5, semi - 5);
    return "application/octet-stream";
  }
  std::string l = Lower(uri);
  if (EndsWith(l, ".png")) return "image/png";
  if (EndsWith(l, ".jpg") || EndsWith(l, ".jpeg")) return "image/jpeg";
  if (EndsWith(l, ".webp")) return "image/webp";
  if (EndsWith(l, ".ktx2")) return "image/ktx2";
  return "application/octet-stream";
}

const char* kUnsupportedInputExtensions[] = {
    "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_meshopt_compression",
    "EXT_mesh_gpu_instancing"};

}  // namespace

std::string MeshName(const tinygltf::Model& model, int mesh) {
  std::string s = "meshes[" + std::to_string(mesh) + "]";
  if (mesh >= 0 && mesh < int(model.meshes.size()) && !model.meshes[mesh].name.empty())
    s += " '" + model.meshes[mesh].name + "'";
  return s;
}

bool SamePath(const std::string& a, const std::string& b) {
  if (a == b) return true;
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

Status LoadDocument(const std::string& path, Document* doc) {
  struct stat st;
  if (stat(path.c_str(), &st) != 0) return Err(StatusCode::kIoError, path + ": no such file");
  if (!S_ISREG(st.st_mode)) return Err(StatusCode::kIoError, path + ": not a regular file");
  tinygltf::TinyGLTF loader;
  ImageCapture capture;
  loader.SetImageLoader(CaptureImage, &capture);
  std::string err, warn;
  bool ok;
  std::string l = Lower(path);
  bool binary = EndsWith(l, ".glb");
  if (!binary && !EndsWith(l, ".gltf")) {
    // Decide by the magic bytes.
    std::ifstream f(path, std::ios::binary);
    char magic[4] = {};
    f.read(magic, 4);
    binary = std::memcmp(magic, "glTF", 4) == 0;
  }
  doc->model = tinygltf::Model();
  doc->path = path;
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
  // The JSON text: the whole .gltf, or the first chunk of a .glb (tinygltf checks its framing).
  std::string text = bytes;
  if (binary && bytes.size() >= 20) {
    uint32_t len = 0;
    std::memcpy(&len, bytes.data() + 12, 4);
    text = bytes.substr(20, std::min<size_t>(len, bytes.size() - 20));
  }
  doc->json = nlohmann::ordered_json::parse(text, nullptr, false);
  // tinygltf rejects a primitive whose indices accessor has no bufferView, which core glTF
  // allows ("extensions MAY override zeros") and which spec 3.2 uses for the stream's
  // triangles (KHR_draco_mesh_compression does the same). Such primitives are parsed without
  // their indices, which are put back afterwards.
  std::vector<std::pair<std::pair<size_t, size_t>, int>> dataless_indices;
  std::string patched;
  if (doc->json.is_object() && doc->json.contains("meshes") && doc->json["meshes"].is_array() &&
      doc->json.contains("accessors") && doc->json["accessors"].is_array()) {
    nlohmann::ordered_json j = doc->json;
    const auto& acc = j["accessors"];
    for (size_t mi = 0; mi < j["meshes"].size(); ++mi) {
      auto& mesh = j["meshes"][mi];
      if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array()) continue;
      for (size_t pi = 0; pi < mesh["primitives"].size(); ++pi) {
        auto& prim = mesh["primitives"][pi];
        if (!prim.is_object() || !prim.contains("indices") || !prim["indices"].is_number_unsigned()) continue;
        const uint64_t ai = prim["indices"].get<uint64_t>();
        if (ai >= acc.size() || !acc[ai].is_object() || acc[ai].contains("bufferView")) continue;
        dataless_indices.push_back({{mi, pi}, int(ai)});
        prim.erase("indices");
      }
    }
    if (!dataless_indices.empty()) {
      std::string js = j.dump();
      if (binary && bytes.size() >= 20) {
        uint32_t len = 0;
        std::memcpy(&len, bytes.data() + 12, 4);
        const size_t rest_at = 20 + std::min<size_t>(len, bytes.size() - 20);
        while (js.size() % 4) js.push_back(' ');
        const uint32_t json_len = uint32_t(js.size());
        const uint32_t total = uint32_t(12 + 8 + js.size() + (bytes.size() - rest_at));
        patched.assign(bytes.data(), 8);
        patched.append(reinterpret_cast<const char*>(&total), 4);
        patched.append(reinterpret_cast<const char*>(&json_len), 4);
        patched.append(bytes.data() + 16, 4);  // chunk type JSON
        patched += js;
        patched.append(bytes.data() + rest_at, bytes.size() - rest_at);
      } else {
        patched = js;
      }
    }
  }
  const size_t slash = path.find_last_of('/');
  const std::string base_dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
  const std::string& input = patched.empty() ? bytes : patched;
  if (binary)
    ok = loader.LoadBinaryFromMemory(&doc->model, &err, &warn, reinterpret_cast<const unsigned char*>(input.data()),
                                     unsigned(input.size()), base_dir);
  else
    ok = loader.LoadASCIIFromString(&doc->model, &err, &warn, input.data(), unsigned(input.size()), base_dir);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    std::replace(err.begin(), err.end(), '\n', ';');
    return Err(StatusCode::kParseError, path + ": " + (err.empty() ? "cannot parse glTF" : err));
  }
  for (const auto& d : dataless_indices) {
    if (d.first.first < doc->model.meshes.size() && d.first.second < doc->model.meshes[d.first.first].primitives.size())
      doc->model.meshes[d.first.first].primitives[d.first.second].indices = d.second;
  }
  if (!warn.empty()) doc->warnings.push_back(path + ": " + warn);
  if (doc->json.is_discarded() || !doc->json.is_object())
    return Err(StatusCode::kParseError, path + ": the JSON does not parse");
  for (const std::string& ext : doc->model.extensionsUsed)
    for (const char* bad : kUnsupportedInputExtensions)
      if (ext == bad)
        return Err(StatusCode::kUnsupported,
                   path + ": extensionsUsed: " + ext +
                       " is not supported in input (decompress the file first)");
  tinygltf::Model& m = doc->model;
  Status refs = CheckReferences(m, path);
  if (!refs.ok()) return refs;
  // Buffers and views must be consistent before anything reads them.
  for (size_t i = 0; i < m.bufferViews.size(); ++i) {
    const tinygltf::BufferView& bv = m.bufferViews[i];
    std::string where = path + ": bufferViews[" + std::to_string(i) + "]";
    if (bv.buffer < 0 || bv.buffer >= int(m.buffers.size()))
      return Err(StatusCode::kParseError, where + ".buffer: index out of range");
    size_t size = m.buffers[bv.buffer].data.size();
    if (bv.byteOffset > size || bv.byteLength > size - bv.byteOffset)
      return Err(StatusCode::kParseError, where + ": byteOffset + byteLength (" +
                                              std::to_string(bv.byteOffset + bv.byteLength) +
                                              ") exceeds buffer size " + std::to_string(size));
    if (bv.byteStride != 0 && (bv.byteStride < 4 || bv.byteStride > 252))
      return Err(StatusCode::kParseError, where + ".byteStride: out of range [4, 252]");
  }
  // Images by URI become buffer-view images with their original bytes.
  for (size_t i = 0; i < m.images.size(); ++i) {
    tinygltf::Image& im = m.images[i];
    if (im.bufferView >= 0) {
      if (im.bufferView >= int(m.bufferViews.size()))
        return Err(StatusCode::kParseError,
                   path + ": images[" + std::to_string(i) + "].bufferView: index out of range");
      continue;
    }
    auto it = capture.bytes.find(int(i));
    if (it == capture.bytes.end()) {
      if (im.uri.empty())
        return Err(StatusCode::kParseError,
                   path + ": images[" + std::to_string(i) + "]: neither uri nor bufferView");
      continue;  // not loaded by tinygltf: keep the URI as it is
    }
    if (im.mimeType.empty()) im.mimeType = MimeFromUri(im.uri);
    im.bufferView = AddBufferView(&m, it->second.data(), it->second.size());
    im.uri.clear();
  }
  return Status::Ok();
}

int ComponentCount(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    case TINYGLTF_TYPE_MAT2: return 4;
    case TINYGLTF_TYPE_MAT3: return 9;
    case TINYGLTF_TYPE_MAT4: return 16;
    default: return 0;
  }
}

int ComponentSize(int component) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

namespace {

// Checks that `count` elements of `elem_size` bytes at `offset` with `stride` fit the view.
Status CheckRange(const tinygltf::Model& m, int view, size_t offset, size_t count,
                  size_t elem_size, size_t stride, const std::string& where) {
  if (view < 0 || view >= int(m.bufferViews.size()))
    return Err(StatusCode::kParseError, where + ".bufferView: index out of range");
  const tinygltf::BufferView& bv = m.bufferViews[view];
  if (count == 0) return Status::Ok();
  // (count - 1) * stride + elem_size + offset <= byteLength, without overflow.
  size_t len = bv.byteLength;
  if (offset > len || elem_size > len - offset ||
      (count - 1) > (len - offset - elem_size) / std::max<size_t>(stride, 1))
    return Err(StatusCode::kParseError,
               where + ": " + std::to_string(count) + " elements do not fit bufferViews[" +
                   std::to_string(view) + "] (byteLength " + std::to_string(len) + ")");
  return Status::Ok();
}

double ReadComponent(const unsigned char* p, int component, bool normalized) {
  switch (component) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float f;
      std::memcpy(&f, p, 4);
      return f;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v = static_cast<int8_t>(*p);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? *p / 255.0 : *p;
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
  return 0.0;
}

// Reads accessor elements as doubles, sparse substitution applied.
Status ReadRaw(const tinygltf::Model& m, int index, int components, const std::string& what,
               std::vector<double>* out, int* component_type) {
  std::string where = what + " (accessors[" + std::to_string(index) + "])";
  if (index < 0 || index >= int(m.accessors.size()))
    return Err(StatusCode::kParseError, what + ": accessor index " + std::to_string(index) +
                                            " out of range");
  const tinygltf::Accessor& a = m.accessors[index];
  int nc = ComponentCount(a.type);
  int cs = ComponentSize(a.componentType);
  if (nc == 0 || cs == 0) return Err(StatusCode::kParseError, where + ": unknown type");
  if (components != 0 && nc != components)
    return Err(StatusCode::kParseError,
               where + ": type has " + std::to_string(nc) + " components, expected " +
                   std::to_string(components));
  if (a.count > (size_t(1) << 28))
    return Err(StatusCode::kParseError, where + ": count " + std::to_string(a.count) + " too large");
  *component_type = a.componentType;
  out->assign(a.count * nc, 0.0);
  size_t elem = size_t(nc) * cs;
  if (a.bufferView >= 0) {
    size_t stride = elem;
    if (m.bufferViews.size() > size_t(a.bufferView) && m.bufferViews[a.bufferView].byteStride)
      stride = m.bufferViews[a.bufferView].byteStride;
    Status s = CheckRange(m, a.bufferView, a.byteOffset, a.count, elem, stride, where);
    if (!s.ok()) return s;
    const tinygltf::BufferView& bv = m.bufferViews[a.bufferView];
    const unsigned char* base = m.buffers[bv.buffer].data.data() + bv.byteOffset + a.byteOffset;
    for (size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < nc; ++c)
        (*out)[i * nc + c] = ReadComponent(base + i * stride + c * cs, a.componentType, a.normalized);
  }
  if (a.sparse.isSparse) {
    size_t n = size_t(std::max(a.sparse.count, 0));
    if (n > a.count) return Err(StatusCode::kParseError, where + ".sparse.count exceeds count");
    int ics = ComponentSize(a.sparse.indices.componentType);
    if (ics == 0 || a.sparse.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
      return Err(StatusCode::kParseError, where + ".sparse.indices.componentType: invalid");
    Status s = CheckRange(m, a.sparse.indices.bufferView, size_t(std::max(a.sparse.indices.byteOffset, 0)),
                          n, ics, ics, where + ".sparse.indices");
    if (!s.ok()) return s;
    s = CheckRange(m, a.sparse.values.bufferView, size_t(std::max(a.sparse.values.byteOffset, 0)), n,
                   elem, elem, where + ".sparse.values");
    if (!s.ok()) return s;
    const tinygltf::BufferView& ib = m.bufferViews[a.sparse.indices.bufferView];
    const tinygltf::BufferView& vb = m.bufferViews[a.sparse.values.bufferView];
    const unsigned char* ip = m.buffers[ib.buffer].data.data() + ib.byteOffset + a.sparse.indices.byteOffset;
    const unsigned char* vp = m.buffers[vb.buffer].data.data() + vb.byteOffset + a.sparse.values.byteOffset;
    for (size_t i = 0; i < n; ++i) {
      size_t target = size_t(ReadComponent(ip + i * ics, a.sparse.indices.componentType, false));
      if (target >= a.count)
        return Err(StatusCode::kParseError, where + ".sparse.indices[" + std::to_string(i) +
                                                "]: " + std::to_string(target) + " out of range");
      for (int c = 0; c < nc; ++c)
        (*out)[target * nc + c] = ReadComponent(vp + i * elem + c * cs, a.componentType, a.normalized);
    }
  }
  return Status::Ok();
}

}  // namespace

Status AccessorCount(const tinygltf::Model& m, int index, const std::string& what, size_t* count) {
  if (index < 0 || index >= int(m.accessors.size()))
    return Err(StatusCode::kParseError, what + ": accessor index " + std::to_string(index) +
                                            " out of range");
  *count = m.accessors[index].count;
  return Status::Ok();
}

Status ReadFloats(const tinygltf::Model& m, int index, int components, const std::string& what,
                  std::vector<float>* out) {
  std::vector<double> raw;
  int ct = 0;
  Status s = ReadRaw(m, index, components, what, &raw, &ct);
  if (!s.ok()) return s;
  out->resize(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!std::isfinite(raw[i])) {
      int nc = ComponentCount(m.accessors[index].type);
      return Err(StatusCode::kParseError,
                 what + " (accessors[" + std::to_string(index) + "]): element " +
                     std::to_string(i / nc) + " is not finite");
    }
    (*out)[i] = static_cast<float>(raw[i]);
  }
  return Status::Ok();
}

Status ReadIndices(const tinygltf::Model& m, int index, uint32_t limit, const std::string& what,
                   std::vector<uint32_t>* out) {
  std::vector<double> raw;
  int ct = 0;
  Status s = ReadRaw(m, index, 1, what, &raw, &ct);
  if (!s.ok()) return s;
  if (ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
      ct != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
    return Err(StatusCode::kParseError, what + ": componentType is not an unsigned integer");
  out->resize(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    if (raw[i] >= limit)
      return Err(StatusCode::kParseError,
                 what + " (accessors[" + std::to_string(index) + "]): index " +
                     std::to_string(uint64_t(raw[i])) + " at position " + std::to_string(i) +
                     " out of range (vertex count " + std::to_string(limit) + ")");
    (*out)[i] = static_cast<uint32_t>(raw[i]);
  }
  return Status::Ok();
}

int AddBufferView(tinygltf::Model* m, const void* data, size_t size, int target) {
  tinygltf::Buffer b;
  const unsigned char* p = static_cast<const unsigned char*>(data);
  b.data.assign(p, p + size);
  m->buffers.push_back(std::move(b));
  tinygltf::BufferView bv;
  bv.buffer = int(m->buffers.size()) - 1;
  bv.byteOffset = 0;
  bv.byteLength = size;
  bv.target = target;
  m->bufferViews.push_back(bv);
  return int(m->bufferViews.size()) - 1;
}

int AddFloatAccessor(tinygltf::Model* m, const float* data, size_t count, int type,
                     const float* minmax_source, int target) {
  tinygltf::Accessor a;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.type = type;
  a.count = count;
  a.bufferView = -1;
  int nc = ComponentCount(type);
  if (data) a.bufferView = AddBufferView(m, data, count * nc * sizeof(float), target);
  if (minmax_source && count > 0) {
    a.minValues.assign(nc, std::numeric_limits<double>::infinity());
    a.maxValues.assign(nc, -std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < count; ++i)
      for (int c = 0; c < nc; ++c) {
        double v = minmax_source[i * nc + c];
        a.minValues[c] = std::min(a.minValues[c], v);
        a.maxValues[c] = std::max(a.maxValues[c], v);
      }
  }
  m->accessors.push_back(std::move(a));
  return int(m->accessors.size()) - 1;
}

int AddIndexAccessor(tinygltf::Model* m, const std::vector<uint32_t>& values, uint32_t max_value,
                     int target) {
  tinygltf::Accessor a;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = values.size();
  // Core glTF forbids the largest value of the component type in indices (primitive
  // restart): UNSIGNED_SHORT holds at most 65534.
  if (max_value < 65535) {
    std::vector<uint16_t> v(values.begin(), values.end());
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    a.bufferView = AddBufferView(m, v.data(), v.size() * 2, target);
  } else {
    a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    a.bufferView = AddBufferView(m, values.data(), values.size() * 4, target);
  }
  m->accessors.push_back(std::move(a));
  return int(m->accessors.size()) - 1;
}

int AddIndexAccessorWithoutData(tinygltf::Model* m, size_t count, uint32_t max_value) {
  tinygltf::Accessor a;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = count;
  a.componentType = max_value < 65535 ? TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT : TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  m->accessors.push_back(std::move(a));
  return int(m->accessors.size()) - 1;
}

int PermutedAccessor(tinygltf::Model* m, int accessor, const std::vector<uint32_t>& new_from_old) {
  if (accessor < 0 || accessor >= int(m->accessors.size())) return -1;
  const tinygltf::Accessor src = m->accessors[size_t(accessor)];
  if (src.sparse.isSparse || src.bufferView < 0 || src.bufferView >= int(m->bufferViews.size())) return -1;
  if (new_from_old.size() != src.count) return -1;
  const size_t elem = size_t(ComponentSize(src.componentType)) * size_t(ComponentCount(src.type));
  if (elem == 0) return -1;
  const tinygltf::BufferView& bv = m->bufferViews[size_t(src.bufferView)];
  if (bv.buffer < 0 || bv.buffer >= int(m->buffers.size())) return -1;
  const size_t stride = bv.byteStride ? bv.byteStride : elem;
  const std::vector<unsigned char>& data = m->buffers[size_t(bv.buffer)].data;
  const size_t begin = bv.byteOffset + src.byteOffset;
  if (src.count > 0 && (begin + (src.count - 1) * stride + elem > data.size() ||
                        src.byteOffset + (src.count - 1) * stride + elem > bv.byteLength))
    return -1;
  std::vector<unsigned char> out(src.count * elem);
  for (size_t i = 0; i < src.count; ++i) {
    if (new_from_old[i] >= src.count) return -1;
    std::memcpy(out.data() + size_t(new_from_old[i]) * elem, data.data() + begin + i * stride, elem);
  }
  tinygltf::Accessor a = src;
  a.byteOffset = 0;
  a.bufferView = AddBufferView(m, out.data(), out.size(), bv.target);
  m->accessors.push_back(std::move(a));
  return int(m->accessors.size()) - 1;
}

void CompactBuffers(tinygltf::Model* m, std::vector<int*> extra_accessors,
                    std::vector<int*> extra_views) {
  // 1. Which accessors are referenced.
  std::vector<int*> acc_refs = std::move(extra_accessors);
  for (auto& mesh : m->meshes)
    for (auto& p : mesh.primitives) {
      for (auto& kv : p.attributes) acc_refs.push_back(&kv.second);
      if (p.indices >= 0) acc_refs.push_back(&p.indices);
      for (auto& t : p.targets)
        for (auto& kv : t) acc_refs.push_back(&kv.second);
    }
  for (auto& an : m->animations)
    for (auto& s : an.samplers) {
      acc_refs.push_back(&s.input);
      acc_refs.push_back(&s.output);
    }
  for (auto& sk : m->skins)
    if (sk.inverseBindMatrices >= 0) acc_refs.push_back(&sk.inverseBindMatrices);
  std::vector<int> acc_map(m->accessors.size(), -1);
  for (int* r : acc_refs)
    if (*r >= 0 && *r < int(acc_map.size())) acc_map[*r] = 0;
  std::vector<tinygltf::Accessor> accessors;
  for (size_t i = 0; i < m->accessors.size(); ++i)
    if (acc_map[i] == 0) {
      acc_map[i] = int(accessors.size());
      accessors.push_back(std::move(m->accessors[i]));
    }
  for (int* r : acc_refs)
    if (*r >= 0 && *r < int(acc_map.size())) *r = acc_map[*r];
  m->accessors = std::move(accessors);

  // 2. Which buffer views are referenced.
  std::vector<int*> view_refs = std::move(extra_views);
  for (auto& a : m->accessors) {
    if (a.bufferView >= 0) view_refs.push_back(&a.bufferView);
    if (a.sparse.isSparse) {
      view_refs.push_back(&a.sparse.indices.bufferView);
      view_refs.push_back(&a.sparse.values.bufferView);
    }
  }
  for (auto& im : m->images)
    if (im.bufferView >= 0) view_refs.push_back(&im.bufferView);
  std::vector<int> view_map(m->bufferViews.size(), -1);
  for (int* r : view_refs)
    if (*r >= 0 && *r < int(view_map.size())) view_map[*r] = 0;

  // 3. One buffer with every kept view, each at a 4-byte aligned offset.
  tinygltf::Buffer merged;
  if (!m->buffers.empty()) {
    merged.name = m->buffers[0].name;
    merged.extras = m->buffers[0].extras;
  }
  // Sized once: growing by doubling would hold up to twice the data besides the source
  // buffers, and a vertex cache's buffers are as large as all its frames.
  size_t total = 0;
  for (size_t i = 0; i < m->bufferViews.size(); ++i)
    if (view_map[i] == 0) total += (m->bufferViews[i].byteLength + 3) / 4 * 4;
  merged.data.reserve(merged.data.size() + total);
  std::vector<tinygltf::BufferView> views;
  for (size_t i = 0; i < m->bufferViews.size(); ++i) {
    if (view_map[i] != 0) continue;
    tinygltf::BufferView bv = std::move(m->bufferViews[i]);
    while (merged.data.size() % 4) merged.data.push_back(0);
    const auto& src = m->buffers[bv.buffer].data;
    size_t offset = merged.data.size();
    merged.data.insert(merged.data.end(), src.begin() + bv.byteOffset,
                       src.begin() + bv.byteOffset + bv.byteLength);
    bv.buffer = 0;
    bv.byteOffset = offset;
    view_map[i] = int(views.size());
    views.push_back(std::move(bv));
  }
  while (merged.data.size() % 4) merged.data.push_back(0);
  for (int* r : view_refs)
    if (*r >= 0 && *r < int(view_map.size())) *r = view_map[*r];
  m->bufferViews = std::move(views);
  m->buffers.clear();
  if (!merged.data.empty()) m->buffers.push_back(std::move(merged));
}

Status WriteFileAtomic(const std::string& path, const std::string& bytes) {
  std::string tmp = path + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) return Err(StatusCode::kIoError, path + ": cannot create " + tmp);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      return Err(StatusCode::kIoError, path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return Err(StatusCode::kIoError, path + ": cannot rename " + tmp + " into place");
  }
  return Status::Ok();
}

namespace {

// The shortest decimal that reads back as the same float32: accessor min/max are float32
// values, and tinygltf prints them as doubles with 17 digits.
void ShortenFloats(nlohmann::ordered_json* arr) {
  for (auto& v : *arr) {
    if (!v.is_number_float()) continue;
    float f = float(v.get<double>());
    char buf[32];
    for (int p = 6; p <= 9; ++p) {
      std::snprintf(buf, sizeof buf, "%.*g", p, double(f));
      if (float(std::strtod(buf, nullptr)) == f) break;
    }
    double d = std::strtod(buf, nullptr);
    // Integral values print without ".0" (decoded-form targets hold integers).
    if (d == std::floor(d) && std::fabs(d) < 9007199254740992.0)
      v = int64_t(d);
    else
      v = d;
  }
}

void Pad(std::string* s, char c) {
  while (s->size() % 4) s->push_back(c);
}

}  // namespace

Status SaveDocument(tinygltf::Model* model, const std::string& out_path,
                    const std::string& input_path, const JsonFixup& fixup) {
  if (!input_path.empty() && SamePath(out_path, input_path))
    return Err(StatusCode::kInvalidArgument,
               out_path + ": refusing to overwrite the input file; choose another -o");
  std::string l = Lower(out_path);
  bool binary = EndsWith(l, ".glb");
  if (!binary && !EndsWith(l, ".gltf"))
    return Err(StatusCode::kInvalidArgument, out_path + ": output must end in .glb or .gltf");
  // Buffers must already be merged into buffer 0 (CompactBuffers); a .gltf gets a .bin beside.
  if (model->buffers.size() > 1)
    return Err(StatusCode::kInternal, out_path + ": buffers not compacted");
  std::string bin_name, bin_path;
  if (!binary && !model->buffers.empty()) {
    size_t slash = out_path.find_last_of('/');
    std::string base = out_path.substr(slash == std::string::npos ? 0 : slash + 1);
    bin_name = base.substr(0, base.size() - 5) + ".bin";
    bin_path = out_path.substr(0, out_path.size() - 5) + ".bin";
    if (!input_path.empty() && SamePath(bin_path, input_path))
      return Err(StatusCode::kInvalidArgument, bin_path + ": refusing to overwrite the input");
  }
  // tinygltf serializes the JSON (with a 1-byte placeholder for the buffer, which stream mode
  // would embed as base64); the buffer and the container are written here.
  tinygltf::TinyGLTF writer;
  writer.SetImageWriter(NoImageWrite, nullptr);
  std::vector<unsigned char> data;
  if (!model->buffers.empty()) {
    data.swap(model->buffers[0].data);
    model->buffers[0].data.assign(1, 0);
    model->buffers[0].uri.clear();
  }
  std::ostringstream os;
  bool ok = writer.WriteGltfSceneToStream(model, os, false, false);
  if (!model->buffers.empty()) data.swap(model->buffers[0].data);  // data: the placeholder again
  if (!ok) return Err(StatusCode::kIoError, out_path + ": tinygltf could not serialize the model");
  static const std::vector<unsigned char> kNone;
  const std::vector<unsigned char>& buffer = model->buffers.empty() ? kNone : model->buffers[0].data;
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(os.str(), nullptr, false);
  if (j.is_discarded()) return Err(StatusCode::kInternal, out_path + ": JSON re-parse failed");
  if (!model->buffers.empty()) {
    auto& b = j["buffers"][0];
    b.erase("uri");
    b["byteLength"] = buffer.size();
    if (!binary) b["uri"] = bin_name;
  }
  if (j.contains("accessors"))
    for (auto& a : j["accessors"]) {
      if (a.contains("min")) ShortenFloats(&a["min"]);
      if (a.contains("max")) ShortenFloats(&a["max"]);
    }
  for (const char* key : {"meshes", "nodes"})
    if (j.contains(key))
      for (auto& o : j[key])
        if (o.contains("weights")) ShortenFloats(&o["weights"]);
  if (fixup) fixup(&j);
  if (!binary) {
    if (!model->buffers.empty()) {
      Status s = WriteFileAtomic(bin_path, std::string(buffer.begin(), buffer.end()));
      if (!s.ok()) return s;
    }
    return WriteFileAtomic(out_path, j.dump(2) + "\n");
  }
  // GLB 2.0: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros.
  std::string js = j.dump();
  Pad(&js, ' ');
  std::string bin(buffer.begin(), buffer.end());
  Pad(&bin, '\0');
  std::string glb;
  auto u32 = [&glb](uint32_t v) {
    for (int i = 0; i < 4; ++i) glb.push_back(char((v >> (8 * i)) & 0xff));
  };
  size_t total = 12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > 0xffffffffull) return Err(StatusCode::kInvalidArgument, out_path + ": larger than 4 GiB");
  glb.reserve(total);
  glb += "glTF";
  u32(2);
  u32(uint32_t(total));
  u32(uint32_t(js.size()));
  glb += "JSON";
  glb += js;
  if (!bin.empty()) {
    u32(uint32_t(bin.size()));
    glb += "BIN";
    glb.push_back('\0');
    glb += bin;
  }
  return WriteFileAtomic(out_path, glb);
}

}  // namespace mpgltf
