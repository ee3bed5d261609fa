// The checks of morphpack-validate (validate.hpp): file parsing, the rules of spec/README.md
// section 6, stream decoding through the C API, decoded data against the accessors.
//
// Everything read from the file is range-checked before use (STYLE.md). A check whose
// prerequisites failed is skipped, so that one broken rule gives one code: for example a
// stream is decoded only when its mesh passed R3 .. R14, and the decoded data is compared
// with the accessors only when the stream decoded.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "morphpack/morphpack.h"
#include "validate.hpp"

namespace mpvalidate {

using J = nlohmann::json;

// Implemented in validate_khronos.cpp.
void RunKhronos(const std::string& path, const Options& options, Report* report,
                std::string* khronos_version);

namespace {

constexpr const char* kExt = "EXT_morph_pca_compression";
// The largest accessor count we iterate, and the largest count of values we allocate for an
// accessor without bufferView (zeros): a hostile count cannot exhaust memory.
constexpr int64_t kMaxElements = int64_t(1) << 24;

std::string Str(int64_t v) { return std::to_string(v); }
std::string Num(double v) {
  std::ostringstream o;
  o.precision(9);
  o << v;
  return o.str();
}

// ---- JSON access ---------------------------------------------------------------------------

const J* Get(const J* o, const char* key) {
  if (!o || !o->is_object()) return nullptr;
  auto it = o->find(key);
  return it == o->end() ? nullptr : &*it;
}

// An integer value (an integral float counts, as in draft-04 validators).
bool IsInt(const J* v, int64_t* out) {
  if (!v) return false;
  if (v->is_number_unsigned()) {
    uint64_t u = v->get<uint64_t>();
    if (u > uint64_t(std::numeric_limits<int64_t>::max())) return false;
    *out = int64_t(u);
    return true;
  }
  if (v->is_number_integer()) {
    *out = v->get<int64_t>();
    return true;
  }
  if (v->is_number_float()) {
    double d = v->get<double>();
    if (!std::isfinite(d) || d != std::floor(d) || std::fabs(d) > 9007199254740992.0) return false;
    *out = int64_t(d);
    return true;
  }
  return false;
}

// Element i of root[key] if it is an object.
const J* Elem(const J& root, const char* key, int64_t i) {
  const J* a = Get(&root, key);
  if (!a || !a->is_array() || i < 0 || uint64_t(i) >= a->size()) return nullptr;
  const J* e = &(*a)[size_t(i)];
  return e->is_object() ? e : nullptr;
}

size_t ArraySize(const J& root, const char* key) {
  const J* a = Get(&root, key);
  return a && a->is_array() ? a->size() : 0;
}

bool Contains(const J* array, const std::string& s) {
  if (!array || !array->is_array()) return false;
  for (const J& e : *array)
    if (e.is_string() && e.get<std::string>() == s) return true;
  return false;
}

// Nesting depth of a JSON text, so that a hostile file cannot exhaust the recursive parser.
size_t JsonDepth(const uint8_t* p, size_t n) {
  size_t depth = 0, worst = 0;
  bool in_string = false, escape = false;
  for (size_t i = 0; i < n; ++i) {
    uint8_t c = p[i];
    if (in_string) {
      if (escape) escape = false;
      else if (c == '\\') escape = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      worst = std::max(worst, ++depth);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return worst;
}

bool Base64Decode(const std::string& s, size_t begin, std::vector<uint8_t>* out) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+' || c == '-') return 62;
    if (c == '/' || c == '_') return 63;
    return -1;
  };
  out->clear();
  uint32_t acc = 0;
  int bits = 0;
  for (size_t i = begin; i < s.size(); ++i) {
    char c = s[i];
    if (c == '=') break;
    int v = val(c);
    if (v < 0) return false;
    acc = (acc << 6) | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out->push_back(uint8_t((acc >> bits) & 0xFF));
    }
  }
  return true;
}

const char* ResultName(mpk_result r) { return mpk_result_name(r); }

// ---- The validation of one document --------------------------------------------------------

struct Buffer {
  bool tried = false;
  bool ok = false;
  std::vector<uint8_t> data;  // at least byteLength bytes when ok
  int64_t byte_length = 0;
};

struct Clip {
  int64_t animation = -1, sampler = -1, first_frame = 0, frame_count = 0;
  bool ok = false;  // R15, R16, R17 passed: its output may be compared
  int64_t output = -1;
};

struct Ext {
  int mesh = -1;
  std::string ptr;  // JSON pointer of the extension object
  bool json_ok = false;
  int64_t V = 0, F = 0, K = 0, n = 0;
  double step = 0;
  int64_t sections[4] = {-1, -1, -1, -1};
  int64_t connectivity = -1;  // sections.connectivity, -1 when absent
  std::vector<int64_t> levels;
  std::vector<int64_t> vertex_maps;  // -1: concatenation map
  // primitives[i].animatedMin / animatedMax (version 2, optional): 6 values, or empty.
  std::vector<std::vector<double>> animated_boxes;
  std::vector<Clip> clips;
  bool views_ok = false;  // R4, R5, R6
  bool prims_ok = false;  // R9, R10, R11, R12 and readable indices: the triangle list exists
  bool layout_ok = false; // R14
  std::vector<std::vector<uint32_t>> maps;  // per primitive, glTF vertex -> codec vertex
  std::vector<uint32_t> triangles;  // section 4's list, or the CONNECTIVITY section's once decoded
  int64_t connectivity_indices = -1;  // with sections.connectivity: the indices accessor
  // Version 2 (spec 3.1): decodedForm (c, D, e of section 2) and streamFeatures. Without
  // them the file is of the earlier form: c = 0, D = 1, e = 0, zero rest weights.
  bool form = false;
  double offset[3] = {0, 0, 0}, scale[3] = {1, 1, 1};
  int exponent[3] = {0, 0, 0};
  bool has_features = false;
  std::vector<std::string> features;
  // The rest weights of section 2 (mesh.weights): 3K zeros, then -c_a / D_a in f32.
  double RestWeight(int64_t t) const {
    if (t < 3 * K) return 0.0;
    const int a = int(t - 3 * K);
    const float w = float(-offset[a] / scale[a]);
    return w == 0.0f ? 0.0 : double(w);
  }

  // The section views in stream order: HEADER, [CONNECTIVITY,] BASIS, GROUPING, COARSE,
  // levels[0], ...
  std::vector<int64_t> AllViews() const {
    std::vector<int64_t> v(sections, sections + 1);
    if (connectivity >= 0) v.push_back(connectivity);
    v.insert(v.end(), sections + 1, sections + 4);
    v.insert(v.end(), levels.begin(), levels.end());
    return v;
  }
  // The `sections` key of AllViews()[i] ("header", "connectivity", "levels/0", ...).
  std::string SectionKey(size_t i) const {
    static const char* keys[4] = {"header", "basis", "grouping", "coarse"};
    const size_t fixed = connectivity >= 0 ? 5 : 4;
    if (i >= fixed) return "levels/" + std::to_string(i - fixed);
    if (connectivity >= 0) return i == 0 ? "header" : i == 1 ? "connectivity" : keys[i - 1];
    return keys[i];
  }
  // The section's name in Appendix A ("HEADER", "CONNECTIVITY", "LEVEL 2", ...).
  std::string SectionName(size_t i) const {
    static const char* names[4] = {"HEADER", "BASIS", "GROUPING", "COARSE"};
    const size_t fixed = connectivity >= 0 ? 5 : 4;
    if (i >= fixed) return "LEVEL " + std::to_string(n - int64_t(i - fixed));
    if (connectivity >= 0) return i == 0 ? "HEADER" : i == 1 ? "CONNECTIVITY" : names[i - 1];
    return names[i];
  }
  // Its name in messages ("levels[0]").
  std::string SectionWhat(size_t i) const {
    std::string k = SectionKey(i);
    return k.compare(0, 7, "levels/") == 0 ? "levels[" + k.substr(7) + "]" : k;
  }
};

struct AccessorData {
  int64_t count = 0;
  int components = 0;
  std::vector<double> values;  // count * components
};

int ComponentCount(const std::string& type) {
  if (type == "SCALAR") return 1;
  if (type == "VEC2") return 2;
  if (type == "VEC3") return 3;
  if (type == "VEC4") return 4;
  if (type == "MAT2") return 4;
  if (type == "MAT3") return 9;
  if (type == "MAT4") return 16;
  return 0;
}
int ComponentSize(int64_t ct) {
  switch (ct) {
    case 5120: case 5121: return 1;
    case 5122: case 5123: return 2;
    case 5125: case 5126: return 4;
  }
  return 0;
}

double ReadComponent(const uint8_t* p, int64_t ct) {
  switch (ct) {
    case 5120: return double(int8_t(p[0]));
    case 5121: return double(p[0]);
    case 5122: { int16_t v; std::memcpy(&v, p, 2); return v; }
    case 5123: { uint16_t v; std::memcpy(&v, p, 2); return v; }
    case 5125: { uint32_t v; std::memcpy(&v, p, 4); return v; }
    case 5126: { float v; std::memcpy(&v, p, 4); return v; }
  }
  return 0;
}

class Validator {
 public:
  Validator(const J& root, const std::vector<uint8_t>* glb_bin, const std::string& base_dir,
            Report* report, size_t max_messages)
      : root_(root), glb_bin_(glb_bin), base_dir_(base_dir), report_(report),
        max_messages_(max_messages) {}

  void Run();

 private:
  const J& root_;
  const std::vector<uint8_t>* glb_bin_;
  std::string base_dir_;
  Report* report_;
  size_t max_messages_;
  std::vector<Buffer> buffers_;
  std::set<std::string> reported_data_;  // GLTF_DATA_INVALID pointers already reported
  std::vector<Ext> exts_;

  void Add(const char* code, const std::string& pointer, const std::string& message) {
    if (report_->messages.size() >= max_messages_) {
      report_->truncated = true;
      return;
    }
    Message m;
    m.code = code;
    m.message = message;
    const CodeInfo* info = FindCode(code);
    m.severity = info ? info->severity : kError;
    m.pointer = pointer;
    report_->messages.push_back(m);
  }
  void DataError(const std::string& pointer, const std::string& message) {
    if (reported_data_.insert(pointer).second) Add("GLTF_DATA_INVALID", pointer, message);
  }
  void Checked(const char* rule) { ++report_->checked[rule]; }

  const J* Accessor(int64_t i) const { return Elem(root_, "accessors", i); }
  int64_t AccessorCount(const J* acc) const {
    int64_t c = -1;
    if (!IsInt(Get(acc, "count"), &c) || c < 0) return -1;
    return c;
  }
  bool AccessorIs(const J* acc, const char* type, int64_t component) const {
    const J* t = Get(acc, "type");
    int64_t ct = 0;
    return t && t->is_string() && t->get<std::string>() == type &&
           IsInt(Get(acc, "componentType"), &ct) && ct == component;
  }

  const Buffer* LoadBuffer(int64_t index);
  bool ViewBytes(int64_t view, const uint8_t** data, size_t* size, std::string* error);
  bool ReadAccessor(int64_t index, AccessorData* out, std::string* error);

  void ParseExtension(int mesh, const J& e, Ext* ext);
  void CheckSections(Ext* ext);
  void CheckShared();
  void CheckPrimitives(Ext* ext);
  void CheckClips(Ext* ext);
  void CheckDuplicateClips();
  void CheckDecodedShared();
  void CheckChannelsAndWeights(const Ext& ext);
  void CheckFallbackDeclared(const Ext& ext);
  void CheckStream(Ext* ext);
  void CheckFallbackBuffers();
};

const Buffer* Validator::LoadBuffer(int64_t index) {
  if (index < 0 || uint64_t(index) >= buffers_.size()) return nullptr;
  Buffer& b = buffers_[size_t(index)];
  if (b.tried) return b.ok ? &b : nullptr;
  b.tried = true;
  const J* bj = Elem(root_, "buffers", index);
  std::string ptr = "/buffers/" + Str(index);
  if (!bj || !IsInt(Get(bj, "byteLength"), &b.byte_length) || b.byte_length < 0) {
    DataError(ptr, "buffers[" + Str(index) + "] is not an object with a byteLength");
    return nullptr;
  }
  const J* uri = Get(bj, "uri");
  if (!uri) {
    if (index != 0 || !glb_bin_) {
      DataError(ptr, "buffers[" + Str(index) + "] has no uri and is not the GLB BIN chunk");
      return nullptr;
    }
    b.data = *glb_bin_;
  } else if (!uri->is_string()) {
    DataError(ptr, "buffers[" + Str(index) + "].uri is not a string");
    return nullptr;
  } else {
    const std::string u = uri->get<std::string>();
    if (u.compare(0, 5, "data:") == 0) {
      size_t comma = u.find(',');
      if (comma == std::string::npos || u.rfind(";base64", comma) == std::string::npos ||
          !Base64Decode(u, comma + 1, &b.data)) {
        DataError(ptr, "buffers[" + Str(index) + "].uri is not a base64 data URI");
        return nullptr;
      }
    } else {
      if (base_dir_.empty() || u.find("..") != std::string::npos || u.empty() || u[0] == '/' ||
          u.find(':') != std::string::npos) {
        DataError(ptr, "buffers[" + Str(index) + "].uri '" + u +
                           "' is not a relative file beside the glTF");
        return nullptr;
      }
      std::ifstream f(base_dir_ + "/" + u, std::ios::binary);
      if (!f) {
        DataError(ptr, "buffers[" + Str(index) + "]: cannot read '" + u + "'");
        return nullptr;
      }
      b.data.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
  }
  if (int64_t(b.data.size()) < b.byte_length) {
    DataError(ptr, "buffers[" + Str(index) + "] declares " + Str(b.byte_length) + " bytes, " +
                       Str(int64_t(b.data.size())) + " are present");
    return nullptr;
  }
  b.ok = true;
  return &b;
}

bool Validator::ViewBytes(int64_t view, const uint8_t** data, size_t* size, std::string* error) {
  const J* v = Elem(root_, "bufferViews", view);
  if (!v) {
    *error = "bufferViews[" + Str(view) + "] does not exist";
    return false;
  }
  int64_t buffer = -1, offset = 0, length = -1;
  if (!IsInt(Get(v, "buffer"), &buffer) || !Elem(root_, "buffers", buffer)) {
    *error = "bufferViews[" + Str(view) + "].buffer is not a valid buffer index";
    return false;
  }
  if ((Get(v, "byteOffset") && (!IsInt(Get(v, "byteOffset"), &offset) || offset < 0)) ||
      !IsInt(Get(v, "byteLength"), &length) || length < 1) {
    *error = "bufferViews[" + Str(view) + "] has an invalid byteOffset or byteLength";
    return false;
  }
  const Buffer* b = LoadBuffer(buffer);
  if (!b) {
    *error = "bufferViews[" + Str(view) + "]: buffers[" + Str(buffer) + "] cannot be loaded";
    return false;
  }
  if (offset > b->byte_length || length > b->byte_length - offset) {
    *error = "bufferViews[" + Str(view) + "] bytes " + Str(offset) + " .. " + Str(offset + length) +
             " lie outside buffers[" + Str(buffer) + "] (" + Str(b->byte_length) + " bytes)";
    return false;
  }
  *data = b->data.data() + offset;
  *size = size_t(length);
  return true;
}

bool Validator::ReadAccessor(int64_t index, AccessorData* out, std::string* error) {
  const J* a = Accessor(index);
  std::string name = "accessors[" + Str(index) + "]";
  if (!a) {
    *error = name + " does not exist";
    return false;
  }
  int64_t ct = 0, offset = 0;
  const J* type = Get(a, "type");
  out->count = AccessorCount(a);
  out->components = type && type->is_string() ? ComponentCount(type->get<std::string>()) : 0;
  if (!IsInt(Get(a, "componentType"), &ct) || ComponentSize(ct) == 0 || out->components == 0 ||
      out->count < 0 || out->count > kMaxElements ||
      (Get(a, "byteOffset") && (!IsInt(Get(a, "byteOffset"), &offset) || offset < 0))) {
    *error = name + " has an invalid componentType, type, count or byteOffset";
    return false;
  }
  const int64_t esize = ComponentSize(ct) * out->components;
  const J* bv = Get(a, "bufferView");
  const uint8_t* data = nullptr;
  size_t size = 0;
  int64_t stride = esize;
  if (bv) {
    int64_t view = -1;
    if (!IsInt(bv, &view) || !ViewBytes(view, &data, &size, error)) {
      if (error->empty()) *error = name + ".bufferView is not an index";
      *error = name + ": " + *error;
      return false;
    }
    if (const J* s = Get(Elem(root_, "bufferViews", view), "byteStride")) {
      if (!IsInt(s, &stride) || stride < esize || stride > 252) {
        *error = name + ": bufferViews[" + Str(view) + "].byteStride is invalid for its elements";
        return false;
      }
    }
    // Checked before anything is allocated.
    if (out->count > 0 && (offset > int64_t(size) ||
                           (out->count - 1) * stride + esize > int64_t(size) - offset)) {
      *error = name + " runs past the end of bufferViews[" + Str(view) + "]";
      return false;
    }
  } else if (out->count * out->components > kMaxElements) {
    *error = name + " has no bufferView and too many elements to check";
    return false;
  }
  out->values.assign(size_t(out->count * out->components), 0.0);
  if (bv) {
    const int64_t csize = ComponentSize(ct);
    for (int64_t i = 0; i < out->count; ++i)
      for (int c = 0; c < out->components; ++c)
        out->values[size_t(i * out->components + c)] =
            ReadComponent(data + offset + i * stride + c * csize, ct);
  }
  if (const J* sp = Get(a, "sparse")) {
    int64_t n = 0, ict = 0, iview = -1, vview = -1, ioff = 0, voff = 0;
    const J* si = Get(sp, "indices");
    const J* sv = Get(sp, "values");
    const uint8_t *idata = nullptr, *vdata = nullptr;
    size_t isize = 0, vsize = 0;
    if (!IsInt(Get(sp, "count"), &n) || n < 1 || n > out->count ||
        !IsInt(Get(si, "componentType"), &ict) || (ict != 5121 && ict != 5123 && ict != 5125) ||
        !IsInt(Get(si, "bufferView"), &iview) || !IsInt(Get(sv, "bufferView"), &vview) ||
        (Get(si, "byteOffset") && !IsInt(Get(si, "byteOffset"), &ioff)) ||
        (Get(sv, "byteOffset") && !IsInt(Get(sv, "byteOffset"), &voff)) || ioff < 0 || voff < 0 ||
        !ViewBytes(iview, &idata, &isize, error) || !ViewBytes(vview, &vdata, &vsize, error) ||
        n * ComponentSize(ict) > int64_t(isize) - ioff || n * esize > int64_t(vsize) - voff) {
      *error = name + ".sparse is invalid or runs past its buffer views";
      return false;
    }
    for (int64_t i = 0; i < n; ++i) {
      double target = ReadComponent(idata + ioff + i * ComponentSize(ict), ict);
      if (target >= double(out->count)) {
        *error = name + ".sparse index " + Num(target) + " is out of range";
        return false;
      }
      for (int c = 0; c < out->components; ++c)
        out->values[size_t(int64_t(target) * out->components + c)] =
            ReadComponent(vdata + voff + i * esize + c * ComponentSize(ct), ct);
    }
  }
  return true;
}

// R3: the JSON schema of the extension object (spec section 3, spec/schema/).
void Validator::ParseExtension(int mesh, const J& e, Ext* x) {
  x->mesh = mesh;
  x->ptr = "/meshes/" + Str(mesh) + "/extensions/" + kExt;
  const char* code = "EXT_PROPERTY_INVALID";
  bool ok = true;
  auto fail = [&](const std::string& pointer, const std::string& what) {
    Add(code, pointer, what);
    ok = false;
  };
  if (!e.is_object()) {
    fail(x->ptr, "the extension object is not a JSON object");
    return;
  }
  Checked("R3");
  auto integer = [&](const J* o, const std::string& ptr, const char* key, int64_t minimum,
                     int64_t* out) {
    const J* v = Get(o, key);
    if (!v) return fail(ptr, std::string("required property '") + key + "' is missing");
    if (!IsInt(v, out)) return fail(ptr + "/" + key, std::string("'") + key + "' is not an integer");
    if (*out < minimum)
      fail(ptr + "/" + key, std::string("'") + key + "' is " + Str(*out) + ", less than " + Str(minimum));
  };
  integer(&e, x->ptr, "vertexCount", 1, &x->V);
  integer(&e, x->ptr, "frameCount", 1, &x->F);
  integer(&e, x->ptr, "basisCount", 0, &x->K);
  integer(&e, x->ptr, "levelCount", 0, &x->n);
  const std::string sp = x->ptr + "/sections";
  const J* s = Get(&e, "sections");
  if (!s) fail(x->ptr, "required property 'sections' is missing");
  else if (!s->is_object()) fail(sp, "'sections' is not an object");
  else {
    const char* names[4] = {"header", "basis", "grouping", "coarse"};
    for (int i = 0; i < 4; ++i) integer(s, sp, names[i], 0, &x->sections[i]);
    // Optional: the CONNECTIVITY section (A.15).
    if (Get(s, "connectivity")) integer(s, sp, "connectivity", 0, &x->connectivity);
    const J* lv = Get(s, "levels");
    if (!lv) fail(sp, "required property 'levels' is missing");
    else if (!lv->is_array()) fail(sp + "/levels", "'levels' is not an array");
    else
      for (size_t i = 0; i < lv->size(); ++i) {
        int64_t v = -1;
        if (!IsInt(&(*lv)[i], &v) || v < 0)
          fail(sp + "/levels/" + Str(int64_t(i)), "a level view is not a glTFid (integer >= 0)");
        x->levels.push_back(v);
      }
  }
  const J* pr = Get(&e, "primitives");
  if (!pr) fail(x->ptr, "required property 'primitives' is missing");
  else if (!pr->is_array() || pr->empty()) fail(x->ptr + "/primitives", "'primitives' is not a non-empty array");
  else
    for (size_t i = 0; i < pr->size(); ++i) {
      std::string pp = x->ptr + "/primitives/" + Str(int64_t(i));
      const J& po = (*pr)[i];
      int64_t map = -1;
      std::vector<double> box;
      if (!po.is_object()) fail(pp, "a primitive entry is not an object");
      else if (Get(&po, "vertexMap")) integer(&po, pp, "vertexMap", 0, &map);
      const J* amin = Get(&po, "animatedMin");
      const J* amax = Get(&po, "animatedMax");
      if (amin || amax) {
        bool good = amin && amax && amin->is_array() && amax->is_array() && amin->size() == 3 && amax->size() == 3;
        for (size_t a = 0; good && a < 3; ++a)
          good = (*amin)[a].is_number() && (*amax)[a].is_number() && std::isfinite((*amin)[a].get<double>()) &&
                 std::isfinite((*amax)[a].get<double>());
        if (!good) fail(pp, "'animatedMin' and 'animatedMax' must both be arrays of 3 finite numbers");
        // float32 values (spec 3.3): the JSON number rounded to float32.
        for (size_t a = 0; good && a < 6; ++a)
          box.push_back(double(float((a < 3 ? (*amin)[a] : (*amax)[a - 3]).get<double>())));
      }
      x->vertex_maps.push_back(map);
      x->animated_boxes.push_back(box);
    }
  const J* cl = Get(&e, "clips");
  if (!cl) fail(x->ptr, "required property 'clips' is missing");
  else if (!cl->is_array() || cl->empty()) fail(x->ptr + "/clips", "'clips' is not a non-empty array");
  else
    for (size_t i = 0; i < cl->size(); ++i) {
      std::string cp = x->ptr + "/clips/" + Str(int64_t(i));
      const J& co = (*cl)[i];
      Clip c;
      if (!co.is_object()) {
        fail(cp, "a clip is not an object");
      } else {
        integer(&co, cp, "animation", 0, &c.animation);
        integer(&co, cp, "sampler", 0, &c.sampler);
        integer(&co, cp, "firstFrame", 0, &c.first_frame);
        // frameCount >= 1 is R17's (CLIP_RANGE_INVALID); R3 checks that it is an integer.
        integer(&co, cp, "frameCount", std::numeric_limits<int64_t>::min(), &c.frame_count);
      }
      x->clips.push_back(c);
    }
  const J* q = Get(&e, "quantizationStep");
  if (!q) fail(x->ptr, "required property 'quantizationStep' is missing");
  else if (!q->is_number() || !(q->get<double>() > 0) || !std::isfinite(q->get<double>()))
    fail(x->ptr + "/quantizationStep", "'quantizationStep' is not a number > 0");
  else x->step = q->get<double>();
  for (const char* key : {"kgError", "maxError"}) {
    const J* v = Get(&e, key);
    if (v && (!v->is_number() || !(v->get<double>() >= 0)))
      fail(x->ptr + "/" + key, std::string("'") + key + "' is not a number >= 0");
  }
  // Version 2: decodedForm and streamFeatures, both or neither.
  const J* df = Get(&e, "decodedForm");
  const J* sf = Get(&e, "streamFeatures");
  if (bool(df) != bool(sf))
    fail(x->ptr, std::string("'") + (df ? "streamFeatures" : "decodedForm") +
                     "' is missing: decodedForm and streamFeatures are both present (version 2) or both absent");
  if (sf) {
    x->has_features = true;
    std::set<std::string> seen;
    if (!sf->is_array()) fail(x->ptr + "/streamFeatures", "'streamFeatures' is not an array");
    for (size_t i = 0; sf->is_array() && i < sf->size(); ++i) {
      const J& f = (*sf)[i];
      if (!f.is_string() || !seen.insert(f.get<std::string>()).second) {
        fail(x->ptr + "/streamFeatures/" + Str(int64_t(i)), "a feature is not a string, or is listed twice");
        break;
      }
      x->features.push_back(f.get<std::string>());
    }
  }
  if (df) {
    x->form = true;
    const std::string dp = x->ptr + "/decodedForm";
    auto triple = [&](const char* key, auto check, auto store) {
      const J* v = Get(df, key);
      if (!df->is_object() || !v) return fail(df->is_object() ? dp : x->ptr, std::string("'decodedForm.") + key + "' is missing");
      if (!v->is_array() || v->size() != 3) return fail(dp + "/" + key, std::string("'") + key + "' is not an array of 3 numbers");
      for (size_t a = 0; a < 3; ++a) {
        const J& n = (*v)[a];
        if (!n.is_number() || !check(n.get<double>()))
          return fail(dp + "/" + key + "/" + Str(int64_t(a)), std::string("'") + key + "' element is out of range");
        store(a, n.get<double>());
      }
    };
    // Spec 3.5 (R3): read as float32 (rounded to nearest), c_a is finite and D_a finite and > 0;
    // a JSON number that overflows to an infinity or rounds to 0 is out of range.
    // (Rounded to nearest, |v| reads as a finite float32 below 2^128 - 2^103, the midpoint between
    // FLT_MAX and 2^128; tested before the conversion, which overflows beyond.)
    const auto f32_finite = [](double v) { return std::fabs(v) < std::ldexp(1.0, 128) - std::ldexp(1.0, 103); };
    triple("baseOffset", [&](double v) { return f32_finite(v); },
           [&](size_t a, double v) { x->offset[a] = double(float(v)); });
    triple("meanScale", [&](double v) { return v > 0 && f32_finite(v) && float(v) > 0; },
           [&](size_t a, double v) { x->scale[a] = double(float(v)); });
    triple("basisExponent", [](double v) { return v == std::floor(v) && v >= -126 && v <= 103; },
           [&](size_t a, double v) { x->exponent[a] = int(v); });
  }
  x->json_ok = ok;
}

// R4, R6 (R5 across meshes in CheckShared).
void Validator::CheckSections(Ext* x) {
  bool ok = true;
  const std::string sp = x->ptr + "/sections";
  const std::vector<int64_t> all = x->AllViews();
  for (size_t i = 0; i < all.size(); ++i) {
    int64_t v = all[i];
    std::string ptr = sp + "/" + x->SectionKey(i);
    Checked("R4");
    const J* bv = Elem(root_, "bufferViews", v);
    if (!bv) {
      Add("SECTION_VIEW_INVALID", ptr, "bufferViews[" + Str(v) + "] does not exist");
      ok = false;
      continue;
    }
    if (Get(bv, "byteStride") || Get(bv, "target")) {
      Add("SECTION_VIEW_INVALID", ptr, "bufferViews[" + Str(v) + "] has byteStride or target");
      ok = false;
      continue;
    }
    const uint8_t* data;
    size_t size;
    std::string error;
    if (!ViewBytes(v, &data, &size, &error)) {
      Add("SECTION_VIEW_INVALID", ptr, error);
      ok = false;
    }
  }
  Checked("R6");
  if (int64_t(x->levels.size()) != x->n) {
    Add("SECTION_COUNT_MISMATCH", sp + "/levels",
        "sections.levels has " + Str(int64_t(x->levels.size())) + " entries, levelCount is " +
            Str(x->n));
    ok = false;
  }
  x->views_ok = ok;
}

// R5: a section view belongs to one section only and to no accessor or image.
void Validator::CheckShared() {
  std::map<int64_t, std::string> used;  // view -> who uses it
  for (size_t i = 0; i < ArraySize(root_, "accessors"); ++i) {
    const J* a = Elem(root_, "accessors", int64_t(i));
    int64_t v;
    if (IsInt(Get(a, "bufferView"), &v)) used.emplace(v, "accessors[" + Str(int64_t(i)) + "]");
    const J* sp = Get(a, "sparse");
    if (IsInt(Get(Get(sp, "indices"), "bufferView"), &v))
      used.emplace(v, "accessors[" + Str(int64_t(i)) + "].sparse.indices");
    if (IsInt(Get(Get(sp, "values"), "bufferView"), &v))
      used.emplace(v, "accessors[" + Str(int64_t(i)) + "].sparse.values");
  }
  for (size_t i = 0; i < ArraySize(root_, "images"); ++i) {
    int64_t v;
    if (IsInt(Get(Elem(root_, "images", int64_t(i)), "bufferView"), &v))
      used.emplace(v, "images[" + Str(int64_t(i)) + "]");
  }
  for (Ext& x : exts_) {
    if (!x.json_ok) continue;
    std::vector<int64_t> views = x.AllViews();
    for (size_t i = 0; i < views.size(); ++i) {
      std::string ptr = x.ptr + "/sections/" + x.SectionKey(i);
      std::string what = x.SectionWhat(i);
      Checked("R5");
      auto it = used.find(views[i]);
      if (it != used.end()) {
        Add("SECTION_VIEW_SHARED", ptr,
            "bufferViews[" + Str(views[i]) + "] is already used by " + it->second);
        x.views_ok = false;
      } else {
        used.emplace(views[i], "meshes[" + Str(x.mesh) + "] sections." + what);
      }
    }
  }
}

// R9, R10, R11, R12, R14; builds the vertex maps and the triangle list of section 4.
void Validator::CheckPrimitives(Ext* x) {
  const J* mesh = Elem(root_, "meshes", x->mesh);
  const J* prims = Get(mesh, "primitives");
  const std::string mp = "/meshes/" + Str(x->mesh);
  if (!prims || !prims->is_array()) {
    DataError(mp, "meshes[" + Str(x->mesh) + "].primitives is not an array");
    return;
  }
  Checked("R9");
  if (prims->size() != x->vertex_maps.size()) {
    Add("PRIMITIVE_COUNT_MISMATCH", x->ptr + "/primitives",
        "the extension has " + Str(int64_t(x->vertex_maps.size())) + " primitive entries, the mesh " +
            Str(int64_t(prims->size())) + " primitives");
    return;
  }
  // R24: with sections.connectivity the mesh has one primitive (spec section 4).
  const bool conn = x->connectivity >= 0;
  if (conn) {
    Checked("R24");
    if (prims->size() != 1) {
      Add("CONNECTIVITY_LAYOUT_INVALID", mp + "/primitives",
          "with sections.connectivity (" + x->ptr + "/sections/connectivity) the mesh must have exactly "
          "one primitive, it has " + Str(int64_t(prims->size())));
      return;
    }
  }
  bool ok = true, layout = true;
  int64_t offset = 0;  // o_i of the concatenation map
  const int64_t targets = 3 * x->K + 3;
  x->maps.assign(prims->size(), {});
  std::vector<std::vector<uint32_t>> local(prims->size());  // glTF triangles per primitive
  for (size_t p = 0; p < prims->size(); ++p) {
    const J* prim = &(*prims)[p];
    const std::string pp = mp + "/primitives/" + Str(int64_t(p));
    const std::string xp = x->ptr + "/primitives/" + Str(int64_t(p));
    if (!prim->is_object()) {
      DataError(pp, "the primitive is not an object");
      ok = layout = false;
      continue;
    }
    // R14: POSITION and the targets.
    Checked("R14");
    int64_t pos = -1, n_p = -1;
    const J* pos_acc = IsInt(Get(Get(prim, "attributes"), "POSITION"), &pos) ? Accessor(pos) : nullptr;
    if (!pos_acc || (n_p = AccessorCount(pos_acc)) < 0) {
      Add("TARGET_LAYOUT_INVALID", pp + "/attributes", "the primitive has no valid POSITION accessor");
      ok = layout = false;
      continue;
    }
    if (!AccessorIs(pos_acc, "VEC3", 5126)) {
      Add("TARGET_LAYOUT_INVALID", pp + "/attributes/POSITION",
          "POSITION accessors[" + Str(pos) + "] is not VEC3 FLOAT");
      layout = false;
    }
    // R14 (spec section 12): Draco would supply POSITION and the indices in its own vertex
    // order, without morph targets; the decoded form needs both in the glTF order.
    if (Get(Get(prim, "extensions"), "KHR_draco_mesh_compression")) {
      Add("TARGET_LAYOUT_INVALID", pp + "/extensions/KHR_draco_mesh_compression",
          "a primitive of a compressed mesh has KHR_draco_mesh_compression (Draco supplies POSITION in its own "
          "vertex order and no morph targets)");
      layout = false;
    }
    if (n_p > kMaxElements) {
      DataError("/accessors/" + Str(pos), "POSITION count " + Str(n_p) + " is too large to check");
      ok = layout = false;
      continue;
    }
    const int64_t o_i = offset;  // the concatenation map's offset of this primitive
    offset += n_p;
    const J* tg = Get(prim, "targets");
    int64_t nt = tg && tg->is_array() ? int64_t(tg->size()) : 0;
    if (nt != targets) {
      Add("TARGET_LAYOUT_INVALID", tg ? pp + "/targets" : pp,
          "the primitive has " + Str(nt) + " morph targets, 3K + 3 = " + Str(targets));
      layout = false;
    } else {
      for (int64_t t = 0; t < nt; ++t) {
        const J* to = &(*tg)[size_t(t)];
        int64_t ta = -1;
        const J* tacc = nullptr;
        std::string tp = pp + "/targets/" + Str(t);
        if (!to->is_object() || to->size() != 1 || !IsInt(Get(to, "POSITION"), &ta) ||
            !(tacc = Accessor(ta))) {
          Add("TARGET_LAYOUT_INVALID", tp, "target " + Str(t) + " does not have exactly one attribute, a valid POSITION");
          layout = false;
        } else if (!AccessorIs(tacc, "VEC3", 5126) || AccessorCount(tacc) != n_p) {
          Add("TARGET_LAYOUT_INVALID", tp + "/POSITION",
              "target " + Str(t) + " POSITION accessors[" + Str(ta) + "] is not VEC3 FLOAT with " +
                  Str(n_p) + " elements");
          layout = false;
        }
      }
    }
    // R10: triangles.
    Checked("R10");
    int64_t mode = 4;
    if (Get(prim, "mode") && (!IsInt(Get(prim, "mode"), &mode) || mode != 4)) {
      Add("PRIMITIVE_MODE_NOT_TRIANGLES", pp + "/mode", "mode is not 4 (TRIANGLES)");
      ok = false;
      continue;
    }
    std::vector<uint32_t>& tri = local[p];
    if (conn) {
      // R24: no vertexMap, an indices accessor without data of its own, POSITION count V.
      if (x->vertex_maps[p] >= 0) {
        Add("CONNECTIVITY_LAYOUT_INVALID", xp + "/vertexMap",
            "with sections.connectivity the primitive must not have a vertexMap");
        ok = false;
        continue;
      }
      int64_t ia = -1;
      const J* acc = IsInt(Get(prim, "indices"), &ia) ? Accessor(ia) : nullptr;
      if (!acc) {
        Add("CONNECTIVITY_LAYOUT_INVALID", Get(prim, "indices") ? pp + "/indices" : pp,
            "with sections.connectivity the primitive must have a valid indices accessor");
        ok = false;
        continue;
      }
      int64_t ct = 0;
      const J* type = Get(acc, "type");
      const bool type_ok = type && type->is_string() && type->get<std::string>() == "SCALAR" &&
                           IsInt(Get(acc, "componentType"), &ct) &&
                           (ct == 5125 || (ct == 5123 && x->V <= 65535));
      if (!type_ok || Get(acc, "bufferView") || Get(acc, "sparse") || AccessorCount(acc) < 0) {
        Add("CONNECTIVITY_LAYOUT_INVALID", pp + "/indices",
            "with sections.connectivity indices accessors[" + Str(ia) + "] must be SCALAR UNSIGNED_INT (or "
            "UNSIGNED_SHORT when vertexCount <= 65535) with neither bufferView nor sparse");
        ok = false;
        continue;
      }
      if (n_p != x->V) {
        Add("CONNECTIVITY_LAYOUT_INVALID", pp + "/attributes/POSITION",
            "with sections.connectivity the POSITION count " + Str(n_p) + " must equal vertexCount " + Str(x->V));
        ok = false;
        continue;
      }
      // Its count (3T) is checked against the HEADER in CheckStream.
      x->connectivity_indices = ia;
      for (int64_t i = 0; i < n_p; ++i) x->maps[p].push_back(uint32_t(i));
      continue;
    }
    if (const J* ij = Get(prim, "indices")) {
      int64_t ia = -1;
      AccessorData d;
      std::string error;
      if (!IsInt(ij, &ia) || !Accessor(ia)) {
        DataError(pp + "/indices", "indices is not a valid accessor index");
        ok = false;
        continue;
      }
      if (AccessorCount(Accessor(ia)) % 3 != 0) {
        Add("PRIMITIVE_MODE_NOT_TRIANGLES", pp + "/indices",
            "the index count " + Str(AccessorCount(Accessor(ia))) + " is not a multiple of 3");
        ok = false;
        continue;
      }
      if (!ReadAccessor(ia, &d, &error) || d.components != 1) {
        DataError("/accessors/" + Str(ia), error.empty() ? "indices accessor is not SCALAR" : error);
        ok = false;
        continue;
      }
      bool in_range = true;
      for (double v : d.values) {
        // Out-of-range and NaN values are reported, never converted (that would be UB).
        const bool good = v >= 0 && v < double(n_p);
        if (!good) in_range = false;
        tri.push_back(good ? uint32_t(v) : 0u);
      }
      if (!in_range) {
        DataError("/accessors/" + Str(ia), "an index is not below the POSITION count " + Str(n_p));
        ok = false;
        continue;
      }
    } else {
      if (n_p % 3 != 0) {
        Add("PRIMITIVE_MODE_NOT_TRIANGLES", pp,
            "the primitive has no indices and its POSITION count " + Str(n_p) + " is not a multiple of 3");
        ok = false;
        continue;
      }
      for (int64_t i = 0; i < n_p; ++i) tri.push_back(uint32_t(i));
    }
    // R11, R12: the vertex map.
    std::vector<uint32_t>& map = x->maps[p];
    if (x->vertex_maps[p] >= 0) {
      Checked("R11");
      int64_t vm = x->vertex_maps[p];
      const J* acc = Accessor(vm);
      bool norm = acc && Get(acc, "normalized") && Get(acc, "normalized")->is_boolean() &&
                  Get(acc, "normalized")->get<bool>();
      int64_t ct = 0;
      const J* type = Get(acc, "type");
      if (!acc) {
        Add("VERTEX_MAP_INVALID", xp + "/vertexMap", "accessors[" + Str(vm) + "] does not exist");
        ok = false;
        continue;
      }
      if (!type || !type->is_string() || type->get<std::string>() != "SCALAR" ||
          !IsInt(Get(acc, "componentType"), &ct) || (ct != 5121 && ct != 5123 && ct != 5125) ||
          norm || Get(acc, "sparse") || !Get(acc, "bufferView") || AccessorCount(acc) != n_p) {
        // Spec 3.3: with a bufferView (core glTF reads an accessor without one as zeros).
        Add("VERTEX_MAP_INVALID", xp + "/vertexMap",
            "accessors[" + Str(vm) + "] is not a SCALAR unsigned integer accessor with a bufferView, not "
            "normalized, not sparse, with the POSITION count " + Str(n_p));
        ok = false;
        continue;
      }
      AccessorData d;
      std::string error;
      if (!ReadAccessor(vm, &d, &error)) {
        DataError("/accessors/" + Str(vm), error);
        ok = false;
        continue;
      }
      Checked("R12");
      for (size_t i = 0; i < d.values.size(); ++i) {
        if (d.values[i] >= double(x->V)) {
          Add("VERTEX_MAP_OUT_OF_RANGE", xp + "/vertexMap",
              "element " + Str(int64_t(i)) + " is " + Num(d.values[i]) + ", vertexCount is " + Str(x->V));
          ok = false;
          break;
        }
        map.push_back(uint32_t(d.values[i]));
      }
    } else {
      Checked("R12");
      if (o_i + n_p > x->V) {
        Add("VERTEX_MAP_OUT_OF_RANGE", xp,
            "the concatenation map takes codec vertices " + Str(o_i) + " .. " + Str(o_i + n_p - 1) +
                ", vertexCount is " + Str(x->V));
        ok = false;
      }
      for (int64_t i = 0; i < n_p && ok; ++i) map.push_back(uint32_t(o_i + i));
    }
  }
  x->layout_ok = layout;
  x->prims_ok = ok;
  if (!ok || conn) return;  // with connectivity the triangles come from the stream
  // Section 4: the codec's triangle list, degenerate welded triangles dropped.
  for (size_t p = 0; p < local.size(); ++p) {
    const std::vector<uint32_t>& map = x->maps[p];
    for (size_t t = 0; t + 2 < local[p].size(); t += 3) {
      uint32_t a = map[local[p][t]], b = map[local[p][t + 1]], c = map[local[p][t + 2]];
      if (a == b || b == c || a == c) continue;
      x->triangles.insert(x->triangles.end(), {a, b, c});
    }
  }
}

// R15, R16, R17.
void Validator::CheckClips(Ext* x) {
  const int64_t targets = 3 * x->K + 3;
  for (size_t c = 0; c < x->clips.size(); ++c) {
    Clip& clip = x->clips[c];
    const std::string cp = x->ptr + "/clips/" + Str(int64_t(c));
    bool ok = true;
    Checked("R17");
    if (clip.frame_count < 1 || clip.first_frame + clip.frame_count > x->F) {
      Add("CLIP_RANGE_INVALID", cp + "/frameCount",
          "frames " + Str(clip.first_frame) + " + " + Str(clip.frame_count) +
              " do not lie within frameCount " + Str(x->F));
      ok = false;
    }
    Checked("R15");
    const J* anim = Elem(root_, "animations", clip.animation);
    if (!anim) {
      Add("CLIP_SAMPLER_INVALID", cp + "/animation", "animations[" + Str(clip.animation) + "] does not exist");
      continue;
    }
    const std::string ap = "/animations/" + Str(clip.animation);
    const J* samplers = Get(anim, "samplers");
    const J* sampler = nullptr;
    if (samplers && samplers->is_array() && uint64_t(clip.sampler) < samplers->size() &&
        (*samplers)[size_t(clip.sampler)].is_object())
      sampler = &(*samplers)[size_t(clip.sampler)];
    if (!sampler) {
      Add("CLIP_SAMPLER_INVALID", cp + "/sampler",
          "animations[" + Str(clip.animation) + "].samplers[" + Str(clip.sampler) + "] does not exist");
      continue;
    }
    const std::string sp = ap + "/samplers/" + Str(clip.sampler);
    const J* interp = Get(sampler, "interpolation");
    if (interp && !(interp->is_string() && (interp->get<std::string>() == "LINEAR" ||
                                            interp->get<std::string>() == "STEP"))) {
      Add("CLIP_SAMPLER_INVALID", sp + "/interpolation", "the interpolation is not LINEAR or STEP");
      ok = false;
    }
    int64_t input = -1;
    const J* in_acc = IsInt(Get(sampler, "input"), &input) ? Accessor(input) : nullptr;
    if (!in_acc || AccessorCount(in_acc) != clip.frame_count) {
      Add("CLIP_SAMPLER_INVALID", sp + "/input",
          "the input accessor does not exist or its count is not the clip's frameCount " +
              Str(clip.frame_count));
      ok = false;
    }
    const J* channels = Get(anim, "channels");
    for (size_t ch = 0; channels && channels->is_array() && ch < channels->size(); ++ch) {
      const J* cj = &(*channels)[ch];
      int64_t s = -1, node = -1, node_mesh = -1;
      if (!IsInt(Get(cj, "sampler"), &s) || s != clip.sampler) continue;
      const J* target = Get(cj, "target");
      const J* path = Get(target, "path");
      bool good = path && path->is_string() && path->get<std::string>() == "weights" &&
                  IsInt(Get(target, "node"), &node) && Elem(root_, "nodes", node) &&
                  IsInt(Get(Elem(root_, "nodes", node), "mesh"), &node_mesh) &&
                  node_mesh == x->mesh;
      if (!good) {
        Add("CLIP_SAMPLER_INVALID", ap + "/channels/" + Str(int64_t(ch)),
            "a channel using the clip's sampler does not target the weights of a node with mesh " +
                Str(x->mesh));
        ok = false;
      }
    }
    Checked("R16");
    int64_t output = -1;
    const J* out_acc = IsInt(Get(sampler, "output"), &output) ? Accessor(output) : nullptr;
    if (!out_acc || !AccessorIs(out_acc, "SCALAR", 5126) ||
        AccessorCount(out_acc) != clip.frame_count * targets) {
      Add("CLIP_OUTPUT_INVALID", sp + "/output",
          "the output accessor is not SCALAR FLOAT with frameCount * (3K + 3) = " +
              Str(clip.frame_count * targets) + " elements");
      ok = false;
    }
    clip.output = output;
    clip.ok = ok;
  }
}

// R18.
void Validator::CheckDuplicateClips() {
  std::set<std::pair<int64_t, int64_t>> seen;
  for (const Ext& x : exts_) {
    if (!x.json_ok) continue;
    for (size_t c = 0; c < x.clips.size(); ++c) {
      Checked("R18");
      if (!seen.insert({x.clips[c].animation, x.clips[c].sampler}).second)
        Add("CLIP_DUPLICATE", x.ptr + "/clips/" + Str(int64_t(c)),
            "animations[" + Str(x.clips[c].animation) + "].samplers[" + Str(x.clips[c].sampler) +
                "] is listed by an earlier clip");
    }
  }
}

// Spec section 10: 2^-16 (1 + M), M the largest magnitude of the attribute's values.
double Tolerance(double magnitude) { return std::ldexp(1.0, -16) * (1.0 + std::fabs(magnitude)); }

// R19, R20.
void Validator::CheckChannelsAndWeights(const Ext& x) {
  std::set<std::pair<int64_t, int64_t>> listed;
  for (const Clip& c : x.clips) listed.insert({c.animation, c.sampler});
  for (size_t a = 0; a < ArraySize(root_, "animations"); ++a) {
    const J* channels = Get(Elem(root_, "animations", int64_t(a)), "channels");
    for (size_t ch = 0; channels && channels->is_array() && ch < channels->size(); ++ch) {
      const J* cj = &(*channels)[ch];
      const J* target = Get(cj, "target");
      // R19 (spec section 12): a KHR_animation_pointer channel must not drive the weights of
      // this mesh or of a node that instantiates it; only the clips do.
      const J* pointer = Get(Get(Get(target, "extensions"), "KHR_animation_pointer"), "pointer");
      if (pointer && pointer->is_string()) {
        const std::string ptr = pointer->get<std::string>();
        auto names_weights = [&](const std::string& prefix) {
          return ptr.compare(0, prefix.size(), prefix) == 0 &&
                 (ptr.size() == prefix.size() || ptr[prefix.size()] == '/');
        };
        bool hit = names_weights("/meshes/" + Str(x.mesh) + "/weights");
        for (size_t nd = 0; !hit && nd < ArraySize(root_, "nodes"); ++nd) {
          int64_t nm = -1;
          if (IsInt(Get(Elem(root_, "nodes", int64_t(nd)), "mesh"), &nm) && nm == x.mesh)
            hit = names_weights("/nodes/" + Str(int64_t(nd)) + "/weights");
        }
        if (hit) {
          Checked("R19");
          Add("WEIGHTS_CHANNEL_UNLISTED", "/animations/" + Str(int64_t(a)) + "/channels/" + Str(int64_t(ch)),
              "a KHR_animation_pointer channel (" + ptr + ") drives the weights of mesh " + Str(x.mesh) +
                  ", which only its clips may drive");
        }
      }
      const J* path = Get(target, "path");
      int64_t node = -1, node_mesh = -1, s = -1;
      if (!path || !path->is_string() || path->get<std::string>() != "weights" ||
          !IsInt(Get(target, "node"), &node) ||
          !IsInt(Get(Elem(root_, "nodes", node), "mesh"), &node_mesh) || node_mesh != x.mesh)
        continue;
      Checked("R19");
      IsInt(Get(cj, "sampler"), &s);
      if (!listed.count({int64_t(a), s}))
        Add("WEIGHTS_CHANNEL_UNLISTED", "/animations/" + Str(int64_t(a)) + "/channels/" + Str(int64_t(ch)),
            "the channel drives the weights of mesh " + Str(x.mesh) + " with samplers[" + Str(s) +
                "], which is not one of its clips");
    }
  }
  const int64_t targets = 3 * x.K + 3;
  // Section 10's tolerance, its magnitude per axis: the rest weights t with t mod 3 = a.
  double magnitude[3] = {0, 0, 0};
  for (int64_t t = 0; t < targets; ++t) magnitude[t % 3] = std::max(magnitude[t % 3], std::fabs(x.RestWeight(t)));
  auto check_weights = [&](const J* w, const std::string& ptr) {
    if (!w) return;
    Checked("R20");
    bool ok = w->is_array() && int64_t(w->size()) == targets;
    for (size_t i = 0; ok && i < w->size(); ++i)
      ok = (*w)[i].is_number() && std::fabs((*w)[i].get<double>() - x.RestWeight(int64_t(i))) <= Tolerance(magnitude[i % 3]);
    if (!ok)
      Add("DEFAULT_WEIGHTS_INVALID", ptr,
          x.form ? "the weights are not the " + Str(targets) + " weights of codec frame 0 (3K zeros, then -c/D)"
                 : "the weights are not " + Str(targets) + " zeros (3K + 3)");
  };
  const std::string mwp = "/meshes/" + Str(x.mesh);
  if (x.form && !Get(Elem(root_, "meshes", x.mesh), "weights")) {
    Checked("R20");
    Add("DEFAULT_WEIGHTS_INVALID", mwp, "mesh.weights is missing: with decodedForm it holds the weights of codec frame 0");
  }
  check_weights(Get(Elem(root_, "meshes", x.mesh), "weights"), mwp + "/weights");
  for (size_t n = 0; n < ArraySize(root_, "nodes"); ++n) {
    const J* node = Elem(root_, "nodes", int64_t(n));
    int64_t m = -1;
    if (IsInt(Get(node, "mesh"), &m) && m == x.mesh)
      check_weights(Get(node, "weights"), "/nodes/" + Str(int64_t(n)) + "/weights");
  }
}

// The accessors of the decoded form of a mesh: base POSITION, target POSITION, clip outputs,
// and with sections.connectivity the indices (spec sections 2 and 4).
std::vector<std::pair<int64_t, std::string>> DecodedAccessors(const J& root, const Ext& x) {
  std::vector<std::pair<int64_t, std::string>> decoded;
  const J* prims = Get(Elem(root, "meshes", x.mesh), "primitives");
  const std::string mp = "/meshes/" + Str(x.mesh) + "/primitives/";
  for (size_t p = 0; prims && prims->is_array() && p < prims->size(); ++p) {
    const J* prim = &(*prims)[p];
    const std::string pp = mp + Str(int64_t(p));
    int64_t a;
    if (IsInt(Get(Get(prim, "attributes"), "POSITION"), &a)) decoded.push_back({a, pp + "/attributes/POSITION"});
    if (x.connectivity >= 0 && IsInt(Get(prim, "indices"), &a)) decoded.push_back({a, pp + "/indices"});
    const J* tg = Get(prim, "targets");
    for (size_t t = 0; tg && tg->is_array() && t < tg->size(); ++t)
      if (IsInt(Get(&(*tg)[t], "POSITION"), &a)) decoded.push_back({a, pp + "/targets/" + Str(int64_t(t)) + "/POSITION"});
  }
  for (const Clip& c : x.clips) {
    int64_t out;
    const J* sampler = nullptr;
    const J* samplers = Get(Elem(root, "animations", c.animation), "samplers");
    if (samplers && samplers->is_array() && c.sampler >= 0 && uint64_t(c.sampler) < samplers->size())
      sampler = &(*samplers)[size_t(c.sampler)];
    if (IsInt(Get(sampler, "output"), &out))
      decoded.push_back({out, "/animations/" + Str(c.animation) + "/samplers/" + Str(c.sampler) + "/output"});
  }
  return decoded;
}

// R2: the required form may leave the decoded accessors without bufferView; the fallback
// form may not. R26: none of them is sparse.
void Validator::CheckFallbackDeclared(const Ext& x) {
  const std::vector<std::pair<int64_t, std::string>> decoded = DecodedAccessors(root_, x);
  for (const auto& d : decoded) {
    const J* acc = Accessor(d.first);
    Checked("R26");
    if (acc && Get(acc, "sparse")) {
      Add("DECODED_ACCESSOR_SPARSE", "/accessors/" + Str(d.first) + "/sparse",
          "accessors[" + Str(d.first) + "] (" + d.second + ") belongs to the decoded form of mesh " + Str(x.mesh) +
              " and must not be sparse");
      return;
    }
  }
  Checked("R2");
  if (Contains(Get(&root_, "extensionsRequired"), kExt)) return;
  for (const auto& d : decoded) {
    const J* acc = Accessor(d.first);
    if (acc && !Get(acc, "bufferView")) {
      Add("EXT_REQUIRED_WITHOUT_FALLBACK", "/accessors/" + Str(d.first),
          "accessors[" + Str(d.first) + "] of the decoded form of mesh " + Str(x.mesh) +
              " has no bufferView, and " + kExt + " is not in extensionsRequired");
      return;
    }
  }
}


// R30: every accessor of a compressed mesh's decoded form (section 2, with
// sections.connectivity its indices) and every vertexMap accessor is used once in the asset,
// at its place: the extension supplies or owns its data (section 12), so a second user would
// get the data of another place (or zeros). Checked only where the place itself passed its rule
// (R9 .. R14 for primitives, R15 .. R17 for clips): a misplaced accessor is that rule's.
void Validator::CheckDecodedShared() {
  std::map<int64_t, std::vector<std::string>> uses;  // accessor -> every place that names it
  auto use = [&](const J* v, const std::string& ptr) {
    int64_t a;
    if (IsInt(v, &a)) uses[a].push_back(ptr);
  };
  auto use_all = [&](const J* o, const std::string& ptr) {
    if (!o || !o->is_object()) return;
    for (auto it = o->begin(); it != o->end(); ++it) use(&it.value(), ptr + "/" + it.key());
  };
  for (size_t m = 0; m < ArraySize(root_, "meshes"); ++m) {
    const J* mesh = Elem(root_, "meshes", int64_t(m));
    const J* prims = Get(mesh, "primitives");
    const std::string mp = "/meshes/" + Str(int64_t(m));
    for (size_t p = 0; prims && prims->is_array() && p < prims->size(); ++p) {
      const J* prim = &(*prims)[p];
      const std::string pp = mp + "/primitives/" + Str(int64_t(p));
      use_all(Get(prim, "attributes"), pp + "/attributes");
      use(Get(prim, "indices"), pp + "/indices");
      const J* tg = Get(prim, "targets");
      for (size_t t = 0; tg && tg->is_array() && t < tg->size(); ++t)
        use_all(&(*tg)[t], pp + "/targets/" + Str(int64_t(t)));
    }
    const J* xp = Get(Get(Get(mesh, "extensions"), kExt), "primitives");
    for (size_t p = 0; xp && xp->is_array() && p < xp->size(); ++p)
      use(Get(&(*xp)[p], "vertexMap"), mp + "/extensions/" + kExt + "/primitives/" + Str(int64_t(p)) + "/vertexMap");
  }
  for (size_t a = 0; a < ArraySize(root_, "animations"); ++a) {
    const J* samplers = Get(Elem(root_, "animations", int64_t(a)), "samplers");
    for (size_t i = 0; samplers && samplers->is_array() && i < samplers->size(); ++i) {
      const std::string sp = "/animations/" + Str(int64_t(a)) + "/samplers/" + Str(int64_t(i));
      use(Get(&(*samplers)[i], "input"), sp + "/input");
      use(Get(&(*samplers)[i], "output"), sp + "/output");
    }
  }
  for (size_t i = 0; i < ArraySize(root_, "skins"); ++i)
    use(Get(Elem(root_, "skins", int64_t(i)), "inverseBindMatrices"), "/skins/" + Str(int64_t(i)) + "/inverseBindMatrices");
  for (size_t i = 0; i < ArraySize(root_, "nodes"); ++i)
    use_all(Get(Get(Get(Elem(root_, "nodes", int64_t(i)), "extensions"), "EXT_mesh_gpu_instancing"), "attributes"),
            "/nodes/" + Str(int64_t(i)) + "/extensions/EXT_mesh_gpu_instancing/attributes");
  std::set<int64_t> reported;
  for (const Ext& x : exts_) {
    if (!x.json_ok) continue;
    std::vector<std::pair<int64_t, std::string>> owned;
    if (x.prims_ok && x.layout_ok) {
      for (const auto& d : DecodedAccessors(root_, x))
        if (d.second.compare(0, 11, "/animations") != 0) owned.push_back(d);
      for (size_t p = 0; p < x.vertex_maps.size(); ++p)
        if (x.vertex_maps[p] >= 0)
          owned.push_back({x.vertex_maps[p], x.ptr + "/primitives/" + Str(int64_t(p)) + "/vertexMap"});
    }
    for (const Clip& c : x.clips)
      if (c.ok && c.output >= 0)
        owned.push_back({c.output, "/animations/" + Str(c.animation) + "/samplers/" + Str(c.sampler) + "/output"});
    for (const auto& d : owned) {
      Checked("R30");
      const std::vector<std::string>& u = uses[d.first];
      if (u.size() <= 1 || !reported.insert(d.first).second) continue;
      std::string others;
      for (const std::string& ptr : u)
        if (ptr != d.second) others += (others.empty() ? "" : ", ") + ptr;
      Add("DECODED_ACCESSOR_SHARED", "/accessors/" + Str(d.first),
          "accessors[" + Str(d.first) + "] (" + d.second + ") belongs to the decoded form of mesh " + Str(x.mesh) +
              " and is also used by " + others);
    }
  }
}

struct DecoderDeleter {
  void operator()(mpk_decoder* d) const { mpk_decoder_destroy(d); }
};

// R7, R8, R13, R21, R22, R23, R24 (the index count), R25.
void Validator::CheckStream(Ext* x) {
  std::vector<int64_t> views = x->AllViews();
  std::vector<std::pair<const uint8_t*, size_t>> bytes(views.size());
  for (size_t i = 0; i < views.size(); ++i) {
    std::string error;
    if (!ViewBytes(views[i], &bytes[i].first, &bytes[i].second, &error)) return;  // R4 reported it
  }
  auto section_name = [&](size_t i) {
    return x->SectionName(i) + " section (bufferViews[" + Str(views[i]) + "])";
  };
  auto section_ptr = [&](size_t i) { return x->ptr + "/sections/" + x->SectionKey(i); };
  Checked("R21");
  mpk_info info;
  mpk_result r = mpk_read_header(bytes[0].first, bytes[0].second, &info);
  if (r != MPK_OK) {
    Add("STREAM_INVALID", section_ptr(0),
        section_name(0) + ": " + ResultName(r) + ": " + mpk_result_string(r));
    return;
  }
  Checked("R7");
  bool header_ok = true;
  auto field = [&](const char* key, int64_t json, uint32_t header, const char* letter) {
    if (json != int64_t(header)) {
      Add("HEADER_MISMATCH", x->ptr + "/" + key,
          std::string(key) + " is " + Str(json) + ", the HEADER's " + letter + " is " + Str(header));
      header_ok = false;
    }
  };
  field("vertexCount", x->V, info.vertex_count, "V");
  field("frameCount", x->F, info.frame_count, "F");
  field("basisCount", x->K, info.basis_count, "K");
  field("levelCount", x->n, info.level_count, "n");
  Checked("R8");
  // R8: the JSON number read as float32 equals the HEADER's float32 bit for bit (a writer
  // prints 9 significant digits or the binary64 of the float32, which always read back).
  const double header_step = double(info.coefficient_step);
  if (!(float(x->step) == info.coefficient_step))
    Add("STEP_MISMATCH", x->ptr + "/quantizationStep",
        "quantizationStep " + Num(x->step) + " differs from the HEADER's step " + Num(header_step));
  // R25: sections.connectivity and the HEADER's connectivity flag (A.3, A.15) agree.
  const bool conn = x->connectivity >= 0;
  if (conn || info.has_connectivity) {
    Checked("R25");
    if (conn != (info.has_connectivity != 0)) {
      Add("CONNECTIVITY_MISMATCH", conn ? x->ptr + "/sections/connectivity" : x->ptr + "/sections",
          conn ? "sections.connectivity is present, but the HEADER (" + section_name(0) +
                     ") has no connectivity flag (flags bit 0)"
               : "the HEADER (" + section_name(0) +
                     ") flags a CONNECTIVITY section (flags bit 0), but sections.connectivity is absent");
      return;
    }
  }
  // R27 (after R25, which a cleared connectivity flag breaks first): streamFeatures names exactly the HEADER's feature flags (version 2).
  if (x->has_features) {
    Checked("R27");
    std::set<std::string> want, got(x->features.begin(), x->features.end());
    if (info.has_connectivity) want.insert("connectivity");
    if (info.has_static_tables) want.insert("staticTables");
    if (got != want) {
      std::string w, g;
      for (const std::string& f : want) w += (w.empty() ? "" : ", ") + f;
      for (const std::string& f : got) g += (g.empty() ? "" : ", ") + f;
      Add("STREAM_FEATURES_MISMATCH", x->ptr + "/streamFeatures",
          "streamFeatures names [" + g + "], the HEADER (" + section_name(0) + ") has the features [" + w + "]");
      return;
    }
  }
  if (!header_ok || !x->prims_ok || !x->views_ok) return;
  if (conn) {
    // R24: the indices accessor holds the CONNECTIVITY triangle list, 3T indices.
    const int64_t count = AccessorCount(Accessor(x->connectivity_indices));
    if (count != 3 * int64_t(info.triangle_count)) {
      Add("CONNECTIVITY_LAYOUT_INVALID", "/meshes/" + Str(x->mesh) + "/primitives/0/indices",
          "with sections.connectivity indices accessors[" + Str(x->connectivity_indices) + "] has count " +
              Str(count) + ", 3T = " + Str(3 * int64_t(info.triangle_count)) + " (HEADER)");
      return;
    }
  } else {
    Checked("R13");
    if (x->triangles.size() != 3 * size_t(info.triangle_count)) {
      Add("TRIANGLE_COUNT_MISMATCH", x->ptr,
          "the primitives give " + Str(int64_t(x->triangles.size() / 3)) +
              " triangles (degenerate welded triangles dropped), the HEADER's T is " +
              Str(info.triangle_count));
      return;
    }
  }
  // R21: decode every section through the C API; with a CONNECTIVITY section the decoder gets
  // no triangles (it decodes them from that section, the next one).
  mpk_decoder* raw = nullptr;
  r = mpk_decoder_create(bytes[0].first, bytes[0].second, conn ? nullptr : x->triangles.data(),
                         conn ? 0 : x->triangles.size(), &raw);
  std::unique_ptr<mpk_decoder, DecoderDeleter> dec(raw);
  if (r != MPK_OK) {
    Add("STREAM_INVALID", section_ptr(0),
        section_name(0) + (conn ? "" : " with the triangle list of section 4") + ": " + ResultName(r) + ": " +
            mpk_result_string(r));
    return;
  }
  for (size_t i = 1; i < views.size(); ++i) {
    r = mpk_decoder_add_section(dec.get(), bytes[i].first, bytes[i].second);
    if (r != MPK_OK) {
      std::string detail = mpk_decoder_last_message(dec.get());
      Add("STREAM_INVALID", section_ptr(i),
          section_name(i) + ": " + ResultName(r) + ": " + (detail.empty() ? mpk_result_string(r) : detail));
      return;
    }
    if (conn && i == 1) {
      // The triangle list the CONNECTIVITY section carries (the indices accessor's content).
      size_t count = 0;
      r = mpk_decoder_get_indices(dec.get(), nullptr, 0, &count);
      if (r == MPK_OK && count == size_t(info.triangle_count)) {
        x->triangles.assign(3 * count, 0);
        r = mpk_decoder_get_indices(dec.get(), x->triangles.data(), count, &count);
      }
      if (r != MPK_OK || count != size_t(info.triangle_count)) {
        Add("STREAM_INVALID", section_ptr(i),
            section_name(i) + ": the decoder gives " + Str(int64_t(count)) + " triangles (" + ResultName(r) +
                "), the HEADER's T is " + Str(info.triangle_count));
        return;
      }
    }
  }
  // The decoded data (section 2), computed in f64 from the decoder's m, B_k, s and q.
  const size_t V = info.vertex_count, F = info.frame_count, K = info.basis_count;
  std::vector<float> mean(3 * F), basis(K * 3 * F);
  std::vector<int32_t> q(V * K);
  if (mpk_decoder_get_basis(dec.get(), mean.data(), basis.data()) != MPK_OK ||
      mpk_decoder_get_quantized(dec.get(), q.data(), q.size()) != MPK_OK) {
    Add("STREAM_INVALID", x->ptr, "the decoder gives no basis or coefficients after the last section");
    return;
  }
  const double s = info.coefficient_step;
  // Frame 0 of codec vertex v, and the base position (frame 0 moved by c, section 2).
  auto frame0 = [&](size_t v, size_t a) {
    double p = mean[a * F];
    for (size_t k = 0; k < K; ++k) p += double(q[v * K + k]) * s * double(basis[k * 3 * F + a * F]);
    return p;
  };
  auto base = [&](size_t v, size_t a) { return frame0(v, a) + x->offset[a]; };
  if (!x->layout_ok) return;
  const J* prims = Get(Elem(root_, "meshes", x->mesh), "primitives");
  const size_t T = 3 * K + 3;
  for (size_t p = 0; p < x->maps.size(); ++p) {
    const J* prim = &(*prims)[p];
    const std::vector<uint32_t>& map = x->maps[p];
    const std::string pp = "/meshes/" + Str(x->mesh) + "/primitives/" + Str(int64_t(p));
    // Accessor t = -1: base POSITION; t = 0 .. T-1: target t.
    for (int64_t t = -1; t < int64_t(T); ++t) {
      int64_t acc_index = -1;
      if (t < 0) IsInt(Get(Get(prim, "attributes"), "POSITION"), &acc_index);
      else IsInt(Get(&(*Get(prim, "targets"))[size_t(t)], "POSITION"), &acc_index);
      const J* acc = Accessor(acc_index);
      const std::string what = (t < 0 ? std::string("base POSITION") : "target " + Str(t) + " POSITION") +
                               " accessors[" + Str(acc_index) + "]";
      // The decoded value of vertex i, axis a.
      auto value = [&](size_t i, size_t a) -> double {
        if (t < 0) return base(map[i], a);
        size_t k = size_t(t) / 3, axis = size_t(t) % 3;
        if (a != axis) return 0.0;
        if (k < K) return std::ldexp(double(q[map[i] * K + k]), x->exponent[axis]);
        return x->scale[axis];
      };
      // R22: min / max.
      Checked("R22");
      double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
      for (size_t i = 0; i < map.size(); ++i)
        for (size_t a = 0; a < 3; ++a) {
          double v = value(i, a);
          lo[a] = std::min(lo[a], v);
          hi[a] = std::max(hi[a], v);
        }
      double magnitude = 0;
      for (size_t a = 0; a < 3; ++a) magnitude = std::max({magnitude, std::fabs(lo[a]), std::fabs(hi[a])});
      const J* jmin = Get(acc, "min");
      const J* jmax = Get(acc, "max");
      std::string problem;
      if (!map.empty()) {
        if (!jmin || !jmax || !jmin->is_array() || !jmax->is_array() || jmin->size() != 3 ||
            jmax->size() != 3) {
          problem = "has no min and max of 3 numbers";
        } else {
          for (size_t a = 0; a < 3 && problem.empty(); ++a) {
            const J& mn = (*jmin)[a];
            const J& mx = (*jmax)[a];
            if (!mn.is_number() || !mx.is_number()) {
              problem = "has a min or max that is not a number";
              break;
            }
            double fmn = mn.get<double>(), fmx = mx.get<double>();
            bool good = t < 0 ? std::fabs(fmn - lo[a]) <= Tolerance(magnitude) && std::fabs(fmx - hi[a]) <= Tolerance(magnitude)
                              : float(fmn) == float(lo[a]) && float(fmx) == float(hi[a]);
            if (!good)
              problem = "has min[" + Str(int64_t(a)) + "] " + Num(fmn) + ", max[" + Str(int64_t(a)) + "] " +
                        Num(fmx) + "; the decoded data's bounds are " + Num(lo[a]) + ", " + Num(hi[a]);
          }
        }
      }
      if (!problem.empty()) Add("MIN_MAX_MISMATCH", "/accessors/" + Str(acc_index), what + " " + problem);
      // R23: fallback data.
      if (!Get(acc, "bufferView")) continue;
      Checked("R23");
      AccessorData d;
      std::string error;
      if (!ReadAccessor(acc_index, &d, &error)) {
        DataError("/accessors/" + Str(acc_index), error);
        continue;
      }
      for (size_t i = 0; i < map.size(); ++i) {
        size_t a = 0;
        for (; a < 3; ++a) {
          double want = value(i, a), got = d.values[i * 3 + a];
          bool good = t < 0 ? std::fabs(got - want) <= Tolerance(magnitude) : float(got) == float(want);
          if (!good) break;
        }
        if (a < 3) {
          Add("FALLBACK_MISMATCH", "/accessors/" + Str(acc_index),
              what + ": vertex " + Str(int64_t(i)) + " axis " + Str(int64_t(a)) + " is " +
                  Num(d.values[i * 3 + a]) + ", the decoded form is " + Num(value(i, a)));
          break;
        }
      }
    }
  }
  // R23 for the clip weights.
  for (size_t c = 0; c < x->clips.size(); ++c) {
    const Clip& clip = x->clips[c];
    const J* acc = Accessor(clip.output);
    if (!clip.ok || !acc || !Get(acc, "bufferView")) continue;
    Checked("R23");
    AccessorData d;
    std::string error;
    if (!ReadAccessor(clip.output, &d, &error)) {
      DataError("/accessors/" + Str(clip.output), error);
      continue;
    }
    auto expected = [&](size_t g, size_t t) {
      size_t k = t / 3, a = t % 3;
      return k < K ? std::ldexp(s * (double(basis[k * 3 * F + a * F + g]) - double(basis[k * 3 * F + a * F])),
                                -x->exponent[a])
                   : (double(mean[a * F + g]) - double(mean[a * F]) - x->offset[a]) / x->scale[a];
    };
    // Section 10: the magnitude of a weight's tolerance is per axis, over the clip's frames and
    // the weights t with t mod 3 = a (the basis weights of a flat axis carry 2^-e_a and are
    // huge; they must not loosen the weights of the other axes).
    double magnitude[3] = {0, 0, 0};
    for (int64_t j = 0; j < clip.frame_count; ++j)
      for (size_t t = 0; t < T; ++t)
        magnitude[t % 3] = std::max(magnitude[t % 3], std::fabs(expected(size_t(clip.first_frame + j), t)));
    bool done = false;
    for (int64_t j = 0; j < clip.frame_count && !done; ++j) {
      const size_t g = size_t(clip.first_frame + j);
      for (size_t t = 0; t < T && !done; ++t) {
        double want = expected(g, t);
        double got = d.values[size_t(j) * T + t];
        if (!(std::fabs(got - want) <= Tolerance(magnitude[t % 3]))) {
          Add("FALLBACK_MISMATCH", "/accessors/" + Str(clip.output),
              "clip " + Str(int64_t(c)) + " output accessors[" + Str(clip.output) + "]: frame " + Str(j) +
                  " weight " + Str(int64_t(t)) + " is " + Num(got) + ", the decoded form is " + Num(want));
          done = true;
        }
      }
    }
  }
  // R29 (version 2): the box an engine derives from the accessors' min/max (three.js
  // computeBounds: the base box grown per axis by the largest |min|, |max| over the targets)
  // contains every decoded frame of the primitive.
  if (!x->form) return;
  std::vector<double> vlo(V * 3, INFINITY), vhi(V * 3, -INFINITY);
  for (size_t v = 0; v < V; ++v)
    for (size_t a = 0; a < 3; ++a)
      for (size_t g = 0; g < F; ++g) {
        double p = mean[a * F + g];
        for (size_t k = 0; k < K; ++k) p += double(q[v * K + k]) * s * double(basis[k * 3 * F + a * F + g]);
        vlo[v * 3 + a] = std::min(vlo[v * 3 + a], p);
        vhi[v * 3 + a] = std::max(vhi[v * 3 + a], p);
      }
  auto bounds = [&](int64_t acc_index, double* mn, double* mx) {
    const J* acc = Accessor(acc_index);
    const J* jmin = Get(acc, "min");
    const J* jmax = Get(acc, "max");
    if (!jmin || !jmax || !jmin->is_array() || !jmax->is_array() || jmin->size() != 3 || jmax->size() != 3) return false;
    for (size_t a = 0; a < 3; ++a) {
      if (!(*jmin)[a].is_number() || !(*jmax)[a].is_number()) return false;
      mn[a] = (*jmin)[a].get<double>();
      mx[a] = (*jmax)[a].get<double>();
    }
    return true;
  };
  for (size_t p = 0; p < x->maps.size(); ++p) {
    const J* prim = &(*prims)[p];
    const std::string pp = "/meshes/" + Str(x->mesh) + "/primitives/" + Str(int64_t(p));
    double lo[3], hi[3], grow[3] = {0, 0, 0};
    int64_t acc_index = -1;
    IsInt(Get(Get(prim, "attributes"), "POSITION"), &acc_index);
    if (!bounds(acc_index, lo, hi)) continue;  // R22 reported it
    bool ok = true;
    for (size_t t = 0; t < T && ok; ++t) {
      double mn[3], mx[3];
      IsInt(Get(&(*Get(prim, "targets"))[t], "POSITION"), &acc_index);
      ok = bounds(acc_index, mn, mx);
      for (size_t a = 0; a < 3 && ok; ++a) grow[a] = std::max({grow[a], std::fabs(mn[a]), std::fabs(mx[a])});
    }
    // The primitive's animated box in the extension object, when given: it bounds the same
    // positions, each side within the tolerance of section 10.
    const std::vector<double>& box = x->animated_boxes[p];
    if (!box.empty() && !x->maps[p].empty()) {
      Checked("R29");
      for (size_t a = 0; a < 3; ++a) {
        double plo = INFINITY, phi = -INFINITY, magnitude = 0;
        for (uint32_t v : x->maps[p]) {
          plo = std::min(plo, vlo[v * 3 + a]);
          phi = std::max(phi, vhi[v * 3 + a]);
        }
        magnitude = std::max(std::fabs(plo), std::fabs(phi));
        if (!(box[a] <= plo && box[a + 3] >= phi && plo - box[a] <= Tolerance(magnitude) &&
              box[a + 3] - phi <= Tolerance(magnitude))) {
          Add("DERIVED_BOUNDS_INVALID", x->ptr + "/primitives/" + Str(int64_t(p)),
              "animatedMin/animatedMax give " + Num(box[a]) + " .. " + Num(box[a + 3]) + " on axis " +
                  Str(int64_t(a)) + ", the decoded positions span " + Num(plo) + " .. " + Num(phi));
          break;
        }
      }
    }
    if (!ok) continue;
    Checked("R29");
    for (uint32_t v : x->maps[p]) {
      size_t a = 0;
      while (a < 3 && vlo[v * 3 + a] >= lo[a] - grow[a] && vhi[v * 3 + a] <= hi[a] + grow[a]) ++a;
      if (a < 3) {
        Add("DERIVED_BOUNDS_INVALID", pp,
            "the box derived from the POSITION and target min/max spans " + Num(lo[a] - grow[a]) + " .. " +
                Num(hi[a] + grow[a]) + " on axis " + Str(int64_t(a)) + ", codec vertex " + Str(int64_t(v)) +
                " reaches " + Num(vlo[v * 3 + a]) + " .. " + Num(vhi[v * 3 + a]));
        break;
      }
    }
  }
}

void Validator::CheckFallbackBuffers() {
  // R28: a buffer's fallbackByteOffset N: bytes N .. byteLength - 1 belong only to buffer
  // views that only accessors of the decoded form use (spec 8.3).
  std::set<int64_t> decoded;
  for (const Ext& x : exts_)
    if (x.json_ok)
      for (const auto& d : DecodedAccessors(root_, x)) decoded.insert(d.first);
  std::map<int64_t, std::string> other;  // view -> a user that is not a decoded-form accessor
  for (size_t i = 0; i < ArraySize(root_, "accessors"); ++i) {
    const J* a = Elem(root_, "accessors", int64_t(i));
    int64_t v;
    if (IsInt(Get(a, "bufferView"), &v) && !decoded.count(int64_t(i))) other.emplace(v, "accessors[" + Str(int64_t(i)) + "]");
    const J* sp = Get(a, "sparse");
    if (IsInt(Get(Get(sp, "indices"), "bufferView"), &v)) other.emplace(v, "accessors[" + Str(int64_t(i)) + "].sparse");
    if (IsInt(Get(Get(sp, "values"), "bufferView"), &v)) other.emplace(v, "accessors[" + Str(int64_t(i)) + "].sparse");
  }
  for (size_t i = 0; i < ArraySize(root_, "images"); ++i) {
    int64_t v;
    if (IsInt(Get(Elem(root_, "images", int64_t(i)), "bufferView"), &v)) other.emplace(v, "images[" + Str(int64_t(i)) + "]");
  }
  for (const Ext& x : exts_)
    if (x.json_ok)
      for (int64_t v : x.AllViews()) other.emplace(v, "meshes[" + Str(x.mesh) + "] sections");
  for (size_t b = 0; b < ArraySize(root_, "buffers"); ++b) {
    const J* buf = Elem(root_, "buffers", int64_t(b));
    const J* marker = Get(Get(buf, "extensions"), kExt);
    if (!marker) continue;
    Checked("R28");
    const std::string bp = "/buffers/" + Str(int64_t(b)) + "/extensions/" + kExt;
    int64_t n = -1, length = -1;
    IsInt(Get(buf, "byteLength"), &length);
    if (!marker->is_object() || !IsInt(Get(marker, "fallbackByteOffset"), &n) || n < 0 || length < 0 || n > length) {
      Add("FALLBACK_BUFFER_INVALID", bp,
          "the marker needs fallbackByteOffset, an integer from 0 to the buffer's byteLength " + Str(length));
      continue;
    }
    for (size_t v = 0; v < ArraySize(root_, "bufferViews"); ++v) {
      const J* bv = Elem(root_, "bufferViews", int64_t(v));
      int64_t vb = -1, off = 0, len = 0;
      if (!IsInt(Get(bv, "buffer"), &vb) || vb != int64_t(b)) continue;
      IsInt(Get(bv, "byteOffset"), &off);
      IsInt(Get(bv, "byteLength"), &len);
      if (off + len <= n) continue;
      auto it = other.find(int64_t(v));
      if (it != other.end()) {
        Add("FALLBACK_BUFFER_INVALID", bp + "/fallbackByteOffset",
            "bufferViews[" + Str(int64_t(v)) + "] (bytes " + Str(off) + " .. " + Str(off + len - 1) +
                ") lies at or after fallbackByteOffset " + Str(n) + " but is used by " + it->second +
                ", which a loader with the extension needs");
        break;
      }
    }
  }
}

void Validator::Run() {
  buffers_.resize(ArraySize(root_, "buffers"));
  for (size_t m = 0; m < ArraySize(root_, "meshes"); ++m) {
    const J* mesh = Elem(root_, "meshes", int64_t(m));
    const J* e = Get(Get(mesh, "extensions"), kExt);
    if (!e) continue;
    exts_.emplace_back();
    ParseExtension(int(m), *e, &exts_.back());
  }
  if (Contains(Get(&root_, "extensionsUsed"), kExt)) {
    // R31 (section 7): the extension is declared only where a mesh has its object; a buffer's
    // fallback marker alone does not count.
    Checked("R31");
    if (exts_.empty())
      Add("EXT_UNUSED", "/extensionsUsed",
          std::string(kExt) + " is in extensionsUsed, but no mesh has its extension object");
  }
  if (exts_.empty()) return;
  Checked("R1");
  if (!Contains(Get(&root_, "extensionsUsed"), kExt))
    Add("EXT_NOT_DECLARED", Get(&root_, "extensionsUsed") ? "/extensionsUsed" : "",
        std::string(kExt) + " is used by meshes[" + Str(exts_[0].mesh) + "] but not declared in extensionsUsed");
  for (Ext& x : exts_)
    if (x.json_ok) CheckSections(&x);
  CheckShared();
  for (Ext& x : exts_) {
    if (!x.json_ok) continue;
    CheckPrimitives(&x);
    CheckClips(&x);
  }
  CheckDuplicateClips();
  for (Ext& x : exts_) {
    if (!x.json_ok) continue;
    CheckChannelsAndWeights(x);
    CheckFallbackDeclared(x);
    if (!x.form)
      Add("DECODED_FORM_LEGACY", x.ptr,
          "the extension object has no decodedForm: a file of the earlier form (extension version 1), "
          "whose integer targets make the bounds engines derive from min/max far too large; it is read "
          "with c = 0, D = 1, e = 0 (spec section 14)");
    CheckStream(&x);
  }
  CheckDecodedShared();
  CheckFallbackBuffers();
}

std::string NowIso() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string BaseName(const std::string& path) {
  size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void ValidateInto(const std::vector<uint8_t>& bytes, const std::string& base_dir,
                  const Options& options, Report* report) {
  auto file_error = [&](const std::string& msg) {
    Message m;
    m.code = "FILE_INVALID";
    m.message = msg;
    m.severity = kError;
    report->messages.push_back(m);
  };
  const bool glb = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  report->mime_type = glb ? "model/gltf-binary" : "model/gltf+json";
  const uint8_t* json_data = bytes.data();
  size_t json_size = bytes.size();
  std::vector<uint8_t> bin;
  bool has_bin = false;
  if (glb) {
    auto u32 = [&](size_t at) {
      uint32_t v;
      std::memcpy(&v, bytes.data() + at, 4);
      return v;
    };
    if (bytes.size() < 20) return file_error("GLB: " + Str(int64_t(bytes.size())) + " bytes, fewer than a header and a chunk header");
    if (u32(4) != 2) return file_error("GLB: version " + Str(u32(4)) + ", expected 2");
    if (u32(8) != bytes.size())
      return file_error("GLB: the header declares " + Str(u32(8)) + " bytes, the file has " + Str(int64_t(bytes.size())));
    uint32_t jlen = u32(12);
    if (u32(16) != 0x4E4F534Au) return file_error("GLB: the first chunk is not JSON");
    if (jlen > bytes.size() - 20) return file_error("GLB: the JSON chunk runs past the end of the file");
    json_data = bytes.data() + 20;
    json_size = jlen;
    size_t at = 20 + size_t(jlen);
    if (at + 8 <= bytes.size()) {
      uint32_t blen = u32(at);
      if (u32(at + 4) == 0x004E4942u) {
        if (blen > bytes.size() - at - 8) return file_error("GLB: the BIN chunk runs past the end of the file");
        bin.assign(bytes.begin() + long(at + 8), bytes.begin() + long(at + 8 + blen));
        has_bin = true;
      }
    } else if (at != bytes.size()) {
      return file_error("GLB: " + Str(int64_t(bytes.size() - at)) + " bytes after the JSON chunk are not a chunk");
    }
  }
  if (JsonDepth(json_data, json_size) > 64) return file_error("the JSON is nested more than 64 levels deep");
  J root;
  try {
    root = J::parse(json_data, json_data + json_size);
  } catch (const std::exception& e) {
    return file_error(std::string("the JSON cannot be parsed: ") + e.what());
  }
  if (!root.is_object()) return file_error("the JSON root is not an object");
  Validator v(root, has_bin ? &bin : nullptr, base_dir, report, options.max_messages);
  v.Run();
}

}  // namespace

int Report::Count(int severity) const {
  int n = 0;
  for (const Message& m : messages) n += m.severity == severity;
  return n;
}

bool Report::HasCode(const std::string& code) const {
  for (const Message& m : messages)
    if (m.code == code) return true;
  return false;
}

#ifndef MORPHPACK_VERSION
#define MORPHPACK_VERSION "0.0.0"
#endif
static const char* kVersion = "morphpack-validate " MORPHPACK_VERSION;

Report ValidateBytes(const std::vector<uint8_t>& bytes, const std::string& name,
                     const std::string& base_dir, const Options& options) {
  Report report;
  report.uri = BaseName(name);
  report.validator_version = kVersion;
  report.validated_at = NowIso();
  try {
    ValidateInto(bytes, base_dir, options, &report);
  } catch (const std::exception& e) {
    // Defensive: a check that throws (allocation failure) becomes an error, not a crash.
    Message m;
    m.code = "FILE_INVALID";
    m.message = std::string("the validator could not finish: ") + e.what();
    report.messages.push_back(m);
  }
  Message skipped;
  skipped.code = "KHRONOS_VALIDATOR_SKIPPED";
  skipped.severity = kInfo;
  skipped.message = options.khronos ? "the Khronos glTF-Validator is run only on files"
                                    : "the Khronos glTF-Validator was not run (--no-khronos)";
  report.messages.push_back(skipped);
  return report;
}

Report ValidateFile(const std::string& path, const Options& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    Report report;
    report.uri = BaseName(path);
    report.validator_version = kVersion;
    report.validated_at = NowIso();
    report.mime_type = "model/gltf+json";
    Message m;
    m.code = "FILE_INVALID";
    m.message = "cannot open '" + path + "'";
    report.messages.push_back(m);
    return report;
  }
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  size_t slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  Options own = options;
  own.khronos = false;
  Report report = ValidateBytes(bytes, path, dir, own);
  report.messages.pop_back();  // the "not run" message; the Khronos run decides below
  if (!options.khronos) {
    Message skipped;
    skipped.code = "KHRONOS_VALIDATOR_SKIPPED";
    skipped.severity = kInfo;
    skipped.message = "the Khronos glTF-Validator was not run (--no-khronos)";
    report.messages.push_back(skipped);
    return report;
  }
  Report khronos;
  std::string khronos_version;
  RunKhronos(path, options, &khronos, &khronos_version);
  if (!khronos_version.empty()) report.validator_version += " (glTF-Validator " + khronos_version + ")";
  // Core glTF first, then the extension's own messages.
  khronos.messages.insert(khronos.messages.end(), report.messages.begin(), report.messages.end());
  report.messages.swap(khronos.messages);
  report.truncated = report.truncated || khronos.truncated;
  return report;
}

std::string ReportToJson(const Report& report) {
  nlohmann::ordered_json o;
  o["uri"] = report.uri;
  o["mimeType"] = report.mime_type;
  o["validatorVersion"] = report.validator_version;
  o["validatedAt"] = report.validated_at;
  nlohmann::ordered_json issues;
  issues["numErrors"] = report.Count(kError);
  issues["numWarnings"] = report.Count(kWarning);
  issues["numInfos"] = report.Count(kInfo);
  issues["numHints"] = report.Count(kHint);
  issues["messages"] = nlohmann::ordered_json::array();
  for (const Message& m : report.messages) {
    nlohmann::ordered_json j;
    j["code"] = m.code;
    j["message"] = m.message;
    j["severity"] = m.severity;
    if (m.offset >= 0 && m.pointer.empty()) j["offset"] = m.offset;
    else j["pointer"] = m.pointer;
    issues["messages"].push_back(j);
  }
  issues["truncated"] = report.truncated;
  o["issues"] = issues;
  return o.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace mpvalidate
