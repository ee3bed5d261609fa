// make_vectors: writes the decoder conformance vectors of conformance/vectors/ (spec A.13);
// conformance/README.md ("Decoder vectors: file formats") documents every file.
//
// Valid vectors. For each: NAME.mpk, a standalone container (spec A.10); NAME.q.bin, the
// quantized coefficients after the full decode (int32 little-endian, V x K, vertex-major);
// NAME.pos.bin, the positions of the first and last frame after the full decode (float32
// little-endian, V x 3 each); NAME.json, the FNV-1a 64 hash of the quantized coefficients
// after every prefix of levels, and the tolerance positions must meet. The first eight are
// made by the encoder from generated samples; the others by the encoder from meshes made
// here (hubs, a split face, degenerate and duplicate triangles, a single triangle) or, where
// the encoder cannot force a path (predictor orders, alpha = 1, K = 0, subnormal steps,
// degree-3 removals), written section by section from a plan (stream_writer.cpp).
// manifests/valid.json lists every valid vector with the decoder paths it covers (measured from its
// bytes, vectors.cpp AnalyzeCoverage) and the hashes of its triangles after every prefix.
//
// Invalid vectors. invalid/NAME.mpk, each a valid vector with the smallest change that
// breaks one rule of spec/bitstream.md or spec/connectivity.md (the CRC recomputed unless the
// rule is the CRC's); manifests/invalid.json gives each one's rule, expected result code and where the
// decoding stops, and lists the rules no vector reaches, with the reason.
//
//   make_vectors OUT_DIR
//
// The first eight vectors pin bitstream versions 1.0, 1.1 and 1.2: they must come out byte
// for byte the same (conformance/README.md says how that is checked).
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bitstream/crc32.h"
#include "bitstream/section_decoder.h"
#include "bitstream/section_encoder.h"
#include "coding/basis_decoder.h"
#include "decimation/decimation_mesh.h"
#include "entropy/range_encoder.h"
#include "entropy/static_encoder.h"
#include "conformance/stream_writer.hpp"
#include "conformance/vectors.hpp"
#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;
using Json = nlohmann::ordered_json;

namespace {

struct Case {
  const char* name;
  SampleShape shape;
  uint32_t resolution, frames, basis;
  double step;
  int levels;
  const char* what;
  bool connectivity = false;  // bitstream 1.1: the triangles in a CONNECTIVITY section (A.15)
  bool static_tables = false; // bitstream 1.2: static-table coding (A.16)
};

const Case kCases[] = {
    {"blob-3-levels", SampleShape::kBlob, 12, 16, 6, 0.002, 3, "closed surface, three decimation levels"},
    {"sheet-2-levels", SampleShape::kSheet, 12, 12, 5, 0.003, 2, "open sheet with a boundary, two levels"},
    {"components-0-levels", SampleShape::kComponents, 10, 10, 6, 0.002, 0,
     "three components, parallelogram prediction only"},
    {"nonmanifold-4-levels", SampleShape::kNonManifold, 10, 12, 4, 0.004, 4,
     "shared vertex and a three-triangle edge, four levels"},
    {"blob-3-levels-connectivity", SampleShape::kBlob, 12, 16, 6, 0.002, 3,
     "version 1.1: closed surface, three levels, triangles in the CONNECTIVITY section", true},
    {"nonmanifold-4-levels-connectivity", SampleShape::kNonManifold, 10, 12, 4, 0.004, 4,
     "version 1.1: shared vertex and a three-triangle edge, four levels, CONNECTIVITY section", true},
    {"blob-3-levels-static", SampleShape::kBlob, 12, 16, 6, 0.002, 3,
     "version 1.2: closed surface, three levels, CONNECTIVITY section, static-table coding", true, true},
    {"components-0-levels-static", SampleShape::kComponents, 10, 10, 6, 0.002, 0,
     "version 1.2: three components, no levels, static-table coding, triangles in the container", false, true},
};

bool WriteFile(const std::string& path, const void* data, size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(size));
  return bool(f);
}

bool WriteText(const std::string& path, const std::string& text) { return WriteFile(path, text.data(), text.size()); }

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "make_vectors: %s\n", what.c_str());
  std::exit(1);
}

// NAME.mpk, .q.bin, .pos.bin and .json (the format of the first eight vectors; with
// `with_triangles` also triangleCount and trianglesHashFnv1a64).
void WriteVector(const std::string& out, const std::string& name, const std::string& what,
                 const std::vector<uint8_t>& container, bool with_triangles) {
  VectorExpectation e;
  Status st = ComputeExpectation(container, &e);
  if (!st.ok()) Die(name + ": " + st.message);
  const std::string base = out + "/" + name;
  bool ok = WriteFile(base + ".mpk", container.data(), container.size()) &&
            WriteFile(base + ".q.bin", e.quantized.data(), e.quantized.size() * 4) &&
            WriteFile(base + ".pos.bin", e.positions.data(), e.positions.size() * 4);
  std::ofstream j(base + ".json");
  j << "{\n  \"description\": \"" << what << "\",\n  \"stream\": \"" << name << ".mpk\",\n"
    << "  \"vertexCount\": " << e.vertex_count << ",\n  \"frameCount\": " << e.frame_count
    << ",\n  \"basisCount\": " << e.basis_count << ",\n  \"levelCount\": " << e.level_count << ",\n"
    << "  \"quantizedHashFnv1a64\": [";
  for (size_t i = 0; i < e.prefix_hashes.size(); ++i) j << (i ? ", " : "") << "\"" << Hex64(e.prefix_hashes[i]) << "\"";
  j << "],\n  \"quantized\": \"" << name << ".q.bin\",\n  \"positions\": \"" << name << ".pos.bin\",\n"
    << "  \"positionFrames\": [0, " << e.frame_count - 1 << "],\n"
    << "  \"positionTolerance\": " << e.position_tolerance;
  if (with_triangles) {
    // The decoded full-resolution triangle list, so that a decoder can check that part alone.
    j << ",\n  \"triangleCount\": " << e.triangles.size() / 3 << ",\n  \"trianglesHashFnv1a64\": \""
      << Hex64(Fnv1a64(e.triangles)) << "\"";
  }
  j << "\n}\n";
  if (!ok || !j) Die("cannot write " + base + ".*");
  std::printf("%s: %zu bytes, V=%u K=%u levels=%u\n", name.c_str(), container.size(), e.vertex_count, e.basis_count,
              e.level_count);
}

// ---------------------------------------------------------------------------------------
// Meshes for the new vectors: rest positions, then a smooth deformation per frame.

DynamicMesh Animate(uint32_t V, const std::vector<float>& rest, const std::vector<uint32_t>& triangles, uint32_t F) {
  DynamicMesh m;
  m.vertex_count = V;
  m.frame_count = F;
  m.triangles = triangles;
  m.positions.resize(size_t(V) * F * 3);
  for (uint32_t f = 0; f < F; ++f) {
    const double t = double(f) / std::max<uint32_t>(F - 1, 1);
    for (uint32_t v = 0; v < V; ++v) {
      const double x = rest[3 * v], y = rest[3 * v + 1], z = rest[3 * v + 2];
      float* p = m.frame(f) + 3 * size_t(v);
      p[0] = float(x + 0.10 * std::sin(2.0 * t + 1.7 * y) + 0.3 * t);
      p[1] = float(y + 0.08 * std::cos(1.5 * t + 2.1 * x));
      p[2] = float(z + 0.15 * std::sin(3.0 * t + x + 0.5 * y) * (0.5 + 0.5 * x * x));
    }
  }
  return m;
}

// A disc: a hub of `D` triangles (the hub is the last vertex, and its triangles come last,
// so that the traversal reaches it by the hub rule), an inner ring and an outer ring.
DynamicMesh HubDisc(uint32_t D, uint32_t F) {
  std::vector<float> rest;
  std::vector<uint32_t> tri, hub;
  for (uint32_t ring = 1; ring <= 2; ++ring) {
    for (uint32_t i = 0; i < D; ++i) {
      const double a = 6.283185307179586 * (i + 0.5 * (ring - 1)) / D;
      rest.insert(rest.end(), {float(ring * std::cos(a)), float(ring * std::sin(a)), 0.0f});
    }
  }
  const uint32_t c = 2 * D;
  rest.insert(rest.end(), {0.0f, 0.0f, 0.2f});
  for (uint32_t i = 0; i < D; ++i) {
    const uint32_t r0 = i, r1 = (i + 1) % D, o0 = D + i, o1 = D + (i + 1) % D;
    tri.insert(tri.end(), {r0, o0, o1, r0, o1, r1});
    hub.insert(hub.end(), {c, r0, r1});
  }
  tri.insert(tri.end(), hub.begin(), hub.end());
  return Animate(2 * D + 1, rest, tri, F);
}

// A strip of 2(D+1) vertices and a hub with D triangles (hub, strip vertex, pendant vertex):
// the hub has no gate triangle when the traversal reaches it (DELTA by the hub rule).
DynamicMesh HubPendant(uint32_t D, uint32_t F) {
  std::vector<float> rest;
  std::vector<uint32_t> tri;
  for (uint32_t i = 0; i <= D; ++i) {
    rest.insert(rest.end(), {float(i) * 0.1f, 0.0f, 0.0f});
    rest.insert(rest.end(), {float(i) * 0.1f, 0.1f, 0.0f});
  }
  for (uint32_t i = 0; i < D; ++i) {
    const uint32_t a0 = 2 * i, b0 = 2 * i + 1, a1 = 2 * i + 2, b1 = 2 * i + 3;
    tri.insert(tri.end(), {a0, a1, b0, a1, b1, b0});
  }
  const uint32_t h = 2 * (D + 1);
  rest.insert(rest.end(), {0.5f * float(D) * 0.1f, -1.0f, 0.3f});
  for (uint32_t i = 0; i < D; ++i) {
    const uint32_t y = h + 1 + i;
    rest.insert(rest.end(), {float(i) * 0.1f + 0.05f, -0.3f, -0.1f});
    tri.insert(tri.end(), {h, 2 * i, y});
  }
  return Animate(h + 1 + D, rest, tri, F);
}

// The blob with some triangles split at their centroid: vertices of degree 3.
DynamicMesh SplitFaces(uint32_t resolution, uint32_t F, uint32_t every) {
  DynamicMesh base = MakeSampleSequence(SampleShape::kBlob, resolution, F);
  const uint32_t V0 = base.vertex_count, T0 = base.triangle_count();
  std::vector<uint32_t> tri;
  std::vector<std::array<uint32_t, 3>> split;
  for (uint32_t t = 0; t < T0; ++t) {
    const uint32_t* c = base.triangles.data() + 3 * size_t(t);
    if (t % every != every / 2) {
      tri.insert(tri.end(), c, c + 3);
      continue;
    }
    const uint32_t m = V0 + uint32_t(split.size());
    split.push_back({c[0], c[1], c[2]});
    tri.insert(tri.end(), {c[0], c[1], m, c[1], c[2], m, c[2], c[0], m});
  }
  DynamicMesh m;
  m.vertex_count = V0 + uint32_t(split.size());
  m.frame_count = F;
  m.triangles = tri;
  m.positions.resize(size_t(m.vertex_count) * F * 3);
  for (uint32_t f = 0; f < F; ++f) {
    std::copy_n(base.frame(f), size_t(V0) * 3, m.frame(f));
    for (size_t s = 0; s < split.size(); ++s) {
      for (int a = 0; a < 3; ++a) {
        float sum = 0;
        for (uint32_t u : split[s]) sum += base.frame(f)[3 * size_t(u) + size_t(a)];
        m.frame(f)[3 * (V0 + s) + size_t(a)] = sum / 3.0f * 1.02f;  // slightly off the face
      }
    }
  }
  return m;
}

// The sheet with extra triangles: a degenerate one (a, a, b) first (the first root triangle),
// then the sheet, a duplicate of its first triangle, a reversed copy of its second, a
// separate triangle sharing no vertex, and two vertices that no triangle uses.
DynamicMesh Soup(uint32_t resolution, uint32_t F) {
  DynamicMesh base = MakeSampleSequence(SampleShape::kSheet, resolution, F);
  const uint32_t V0 = base.vertex_count;
  std::vector<float> rest(base.frame(0), base.frame(0) + size_t(V0) * 3);
  std::vector<uint32_t> tri = {base.triangles[0], base.triangles[0], base.triangles[1]};  // the first root triangle
  tri.insert(tri.end(), base.triangles.begin(), base.triangles.end());
  tri.insert(tri.end(), {tri[3], tri[4], tri[5]});
  tri.insert(tri.end(), {tri[8], tri[7], tri[6]});
  tri.insert(tri.end(), {V0, V0 + 1, V0 + 2});
  rest.insert(rest.end(), {2.0f, 0.0f, 0.0f, 2.5f, 0.0f, 0.0f, 2.0f, 0.5f, 0.0f, -1.0f, -1.0f, 0.5f, 3.0f, 3.0f, -0.5f});
  return Animate(V0 + 5, rest, tri, F);
}

DynamicMesh SingleTriangle(uint32_t F) {
  return Animate(3, {0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f}, {0, 1, 2}, F);
}

EncodeResult EncodeOrDie(const std::string& name, const DynamicMesh& mesh, uint32_t K, double step, int levels,
                         bool connectivity, bool static_tables) {
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kFixed;
  o.basis_count = K;
  o.step = step;
  o.max_levels = levels;
  o.connectivity_in_stream = connectivity;
  o.static_tables = static_tables;
  o.rdo_lambda = 0.0;
  EncodeResult r;
  Status st = Encode(mesh, o, &r);
  if (!st.ok()) Die(name + ": " + st.message);
  return r;
}

// The quantized basis and coefficients of an encoder stream (no connectivity section):
// the material a plan starts from.
void Extract(const std::string& name, const DynamicMesh& mesh, const EncodeResult& r, StreamPlan* plan) {
  StreamHeader h;
  std::string msg;
  if (ReadHeaderSection(r.sections[0].bytes.data(), r.sections[0].bytes.size(), &h, &msg) != 0) Die(name + ": " + msg);
  SectionView sv;
  ParseSection(r.sections[1].bytes.data(), r.sections[1].bytes.size(), &sv, &msg);
  plan->basis = QuantizedBasis();
  plan->basis.frame_count = h.frame_count;
  plan->basis.basis_count = h.basis_count;
  if (DecodeBasisPayload(sv.payload, sv.payload_size, &plan->basis, &msg, h.has_static_tables()) != 0) {
    Die(name + ": " + msg);
  }
  VectorExpectation e;
  Status st = ComputeExpectation(PackContainer(mesh, r), &e);
  if (!st.ok()) Die(name + ": " + st.message);
  plan->vertex_count = h.vertex_count;
  plan->frame_count = h.frame_count;
  plan->basis_count = h.basis_count;
  plan->step = h.step;
  plan->triangles = mesh.triangles;
  plan->q = e.quantized;
}

std::vector<uint8_t> WriteOrDie(const std::string& name, const StreamPlan& plan, WrittenStream* ws = nullptr) {
  WrittenStream local;
  WrittenStream& w = ws ? *ws : local;
  Status st = WriteStream(plan, &w);
  if (!st.ok()) Die(name + ": " + st.message);
  // The writer's claim, checked: the decoder rebuilds exactly the plan's coefficients.
  VectorExpectation e;
  st = ComputeExpectation(w.container, &e);
  if (!st.ok()) Die(name + ": the written stream does not decode: " + st.message);
  if (e.quantized != w.q) Die(name + ": the written stream decodes to other coefficients");
  return w.container;
}

struct Variant {
  const char* suffix;
  const char* what;
  bool connectivity, static_tables;
};
const Variant kVariants[] = {
    {"", "version 1.0", false, false},
    {"-connectivity", "version 1.1 (CONNECTIVITY section)", true, false},
    {"-static", "version 1.2 (CONNECTIVITY section, static-table coding)", true, true},
};

struct ValidVector {
  std::string name, what, made_by;
};

// ---------------------------------------------------------------------------------------
// Invalid vectors: a container taken apart, edited, put together again.

struct Parts {
  uint32_t version = 1, V = 0, T = 0;
  std::vector<uint32_t> indices;
  std::vector<std::vector<uint8_t>> sections;
  // Overrides of the container fields (for the rules of A.10).
  int64_t count_override = -1;
};

uint32_t U32At(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24);
}
void PutU32(std::vector<uint8_t>* b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) (*b)[at + size_t(i)] = uint8_t(v >> (8 * i));
}

Parts Split(const std::vector<uint8_t>& c) {
  Parts p;
  p.version = U32At(c, 4);
  p.V = U32At(c, 8);
  p.T = U32At(c, 12);
  const uint32_t count = U32At(c, 16);
  size_t at = 20 + 4 * size_t(count);
  if (p.version == 1) {
    for (uint32_t i = 0; i < 3 * p.T; ++i, at += 4) p.indices.push_back(U32At(c, at));
  }
  for (uint32_t i = 0; i < count; ++i) {
    const uint32_t size = U32At(c, 20 + 4 * size_t(i));
    p.sections.emplace_back(c.begin() + std::ptrdiff_t(at), c.begin() + std::ptrdiff_t(at + size));
    at += size;
  }
  return p;
}

std::vector<uint8_t> Join(const Parts& p) {
  ByteWriter w;
  for (char c : {'M', 'P', 'K', 'C'}) w.U8(uint8_t(c));
  w.U32(p.version);
  w.U32(p.V);
  w.U32(p.T);
  w.U32(p.count_override >= 0 ? uint32_t(p.count_override) : uint32_t(p.sections.size()));
  for (const auto& s : p.sections) w.U32(uint32_t(s.size()));
  for (uint32_t i : p.indices) w.U32(i);
  for (const auto& s : p.sections) w.Append(s);
  return std::move(w.bytes);
}

// The payload of a framed section, and the section framed again with a correct CRC.
std::vector<uint8_t> Payload(const std::vector<uint8_t>& s) { return {s.begin() + 2, s.end() - 4}; }
std::vector<uint8_t> Frame(uint8_t type, uint8_t index, const std::vector<uint8_t>& payload) {
  return FrameSection(type, index, payload);
}
void FixCrc(std::vector<uint8_t>* s) {
  const uint32_t crc = Crc32(s->data(), s->size() - 4);
  PutU32(s, s->size() - 4, crc);
}
// Edits payload byte `at` of section `i` (CRC recomputed).
void SetPayloadByte(Parts* p, size_t i, size_t at, uint8_t v) {
  p->sections[i][2 + at] = v;
  FixCrc(&p->sections[i]);
}
void SetPayloadU32(Parts* p, size_t i, size_t at, uint32_t v) {
  for (int k = 0; k < 4; ++k) p->sections[i][2 + at + size_t(k)] = uint8_t(v >> (8 * k));
  FixCrc(&p->sections[i]);
}
void SetPayloadF32(Parts* p, size_t i, size_t at, float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  SetPayloadU32(p, i, at, u);
}
void ReplacePayload(Parts* p, size_t i, const std::vector<uint8_t>& payload) {
  const auto& s = p->sections[i];
  p->sections[i] = Frame(s[0], s[1], payload);
}

// Range-coded bits on named fresh models: crafted payloads for the rules of A.4 and
// spec/connectivity.md section 6 that an encoder never writes.
struct BitScript {
  std::vector<uint8_t> bytes;
  RangeEncoder enc{&bytes};
  std::vector<std::pair<std::string, BitModel>> models;
  BitModel* Model(const std::string& name) {
    for (auto& m : models) {
      if (m.first == name) return &m.second;
    }
    models.push_back({name, BitModel()});
    return &models.back().second;
  }
  void Bit(const std::string& model, int bit) { enc.Encode(Model(model), bit); }
  // The bits of an integer whose escape prefix has 28 ones (A.4-5), on a fresh context.
  void OverlongInteger(const std::string& ctx) {
    Bit(ctx + ".zero", 1);
    Bit(ctx + ".sign", 0);
    for (int i = 0; i < 14; ++i) Bit(ctx + ".unary" + std::to_string(i), 1);
    for (int e = 0; e < 28; ++e) Bit(ctx + ".escape" + std::to_string(e), 1);
  }
  void Integer(const std::string& ctx, int32_t v) {
    // A fresh integer context per name; enough for the first integer of a context.
    if (v == 0) {
      Bit(ctx + ".zero", 0);
      return;
    }
    Bit(ctx + ".zero", 1);
    Bit(ctx + ".sign", v < 0 ? 1 : 0);
    const uint32_t mag = uint32_t(v < 0 ? -v : v) - 1;
    if (mag >= 14) Die("BitScript::Integer: small magnitudes only");
    for (uint32_t i = 0; i < mag; ++i) Bit(ctx + ".unary" + std::to_string(i), 1);
    Bit(ctx + ".unary" + std::to_string(mag), 0);
  }
  std::vector<uint8_t> Finish() {
    enc.Finish();
    return bytes;
  }
};

// MSB-first bit writer for crafted static-table payloads (A.16).
struct Bits {
  std::vector<uint8_t> bytes;
  size_t count = 0;
  void Put(uint32_t value, uint32_t n) {
    for (uint32_t i = n; i-- > 0;) {
      if (count % 8 == 0) bytes.push_back(0);
      if ((value >> i) & 1u) bytes.back() |= uint8_t(0x80u >> (count % 8));
      count++;
    }
  }
};
// A static-table payload (A.16.1) from its parts.
std::vector<uint8_t> StaticPayload(const std::vector<uint8_t>& tables, const std::vector<uint8_t>& rans,
                                   const std::vector<uint8_t>& raw) {
  ByteWriter w;
  w.U32(uint32_t(tables.size()));
  w.U32(uint32_t(rans.size()));
  w.Append(tables);
  w.Append(rans);
  w.Append(raw);
  return std::move(w.bytes);
}
std::vector<uint8_t> States(uint32_t x0, uint32_t x1 = 1u << 16, uint32_t x2 = 1u << 16, uint32_t x3 = 1u << 16) {
  ByteWriter w;
  for (uint32_t x : {x0, x1, x2, x3}) w.U32(x);
  return std::move(w.bytes);
}
// Tables for C contexts: context 0 holds only token `token` (frequency 4096: a rANS step
// that leaves the state as it is), every other context none (only zeros).
std::vector<uint8_t> OneTokenTables(uint32_t contexts, uint32_t token) {
  Bits b;
  b.Put(1, 1);
  b.Put(1u << token, 16);
  for (uint32_t c = 1; c < contexts; ++c) b.Put(0, 1);
  return b.bytes;
}

// The enumerator name of an mpk_result (morphpack.h).
const char* ResultName(int r) { return mpk_result_name(static_cast<mpk_result>(r)); }

struct Invalid {
  std::string name, rule, what, base;
  std::vector<uint8_t> bytes;
  int spec_result;  // the result code the spec gives for the rule
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_vectors OUT_DIR\n");
    return 2;
  }
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  std::filesystem::create_directories(out + "/invalid");
  std::vector<ValidVector> valid;

  // The first eight vectors: exactly as they were made for versions 1.0 .. 1.2.
  for (const Case& c : kCases) {
    DynamicMesh mesh = MakeSampleSequence(c.shape, c.resolution, c.frames);
    EncoderOptions o;
    o.rate_control = EncoderOptions::RateControl::kFixed;
    o.basis_count = c.basis;
    o.step = c.step;
    o.max_levels = c.levels;
    o.connectivity_in_stream = c.connectivity;
    o.static_tables = c.static_tables;
    // The committed vectors were made with the dead-zone quantizer; keep them reproducible.
    o.rdo_lambda = 0.0;
    EncodeResult r;
    Status st = Encode(mesh, o, &r);
    if (!st.ok()) Die(std::string(c.name) + ": " + st.message);
    WriteVector(out, c.name, c.what, PackContainer(mesh, r), c.connectivity);
    valid.push_back({c.name, c.what, "encoder"});
  }

  // Encoder vectors on meshes made here, each in the three bitstream versions.
  struct MeshCase {
    const char* name;
    const char* what;
    std::function<DynamicMesh()> mesh;
    uint32_t K;
    double step;
    int levels;
  };
  const MeshCase mesh_cases[] = {
      {"hub-disc", "a hub of 200 triangles (over 64 still in the coarse mesh), reached by the hub rule and "
                   "predicted from its parallelograms; one level",
       [] { return HubDisc(200, 6); }, 4, 0.002, 1},
      {"hub-pendant", "a hub of 70 triangles to pendant vertices: no gate triangle when reached (DELTA)",
       [] { return HubPendant(70, 6); }, 3, 0.002, 0},
      {"split-faces", "closed surface with split faces: degree-3 vertices removed; three levels",
       [] { return SplitFaces(6, 10, 4); }, 5, 0.002, 3},
      {"soup", "open sheet plus a degenerate triangle (the first root triangle), a duplicated and a reversed triangle, a separate triangle, "
               "two unused vertices; two levels",
       [] { return Soup(6, 8); }, 4, 0.003, 2},
      {"single-triangle", "one triangle, no levels", [] { return SingleTriangle(5); }, 2, 0.001, 0},
  };
  for (const MeshCase& mc : mesh_cases) {
    const DynamicMesh mesh = mc.mesh();
    for (const Variant& var : kVariants) {
      const std::string name = std::string(mc.name) + var.suffix;
      EncodeResult r = EncodeOrDie(name, mesh, mc.K, mc.step, mc.levels, var.connectivity, var.static_tables);
      const std::string what = std::string(var.what) + ": " + mc.what;
      WriteVector(out, name, what, PackContainer(mesh, r), true);
      valid.push_back({name, what, "encoder"});
    }
  }

  // Written vectors: paths the encoder does not choose on its own.
  struct PlanCase {
    const char* name;
    const char* what;
    std::function<StreamPlan()> plan;
  };
  auto from_encoder = [](const char* name, const DynamicMesh& mesh, uint32_t K, double step) {
    StreamPlan p;
    Extract(name, mesh, EncodeOrDie(name, mesh, K, step, 0, false, false), &p);
    return p;
  };
  const PlanCase plan_cases[] = {
      {"orders-alphas", "basis predictor orders 0, 1 and 2; six levels with alpha 1, 2, 3, 4, 0, 1 (LEVEL 1 .. 6); "
                        "every candidate removed",
       [&] {
         StreamPlan p = from_encoder("orders-alphas", MakeSampleSequence(SampleShape::kBlob, 10, 12), 6, 0.002);
         for (size_t i = 0; i < p.basis.orders.size(); ++i) p.basis.orders[i] = uint8_t(i % 3);
         p.max_levels = 6;
         p.alpha = {1, 2, 3, 4, 0, 1};
         return p;
       }},
      {"degree-3", "closed surface with split faces; level 1 removes only vertices of degree 3, levels 2 and 3 every "
                   "candidate",
       [&] {
         StreamPlan p = from_encoder("degree-3", SplitFaces(6, 8, 3), 4, 0.002);
         p.max_levels = 3;
         p.remove = [](uint32_t s, uint32_t, const RemovalPlan& r) { return s > 1 || r.cycle.size() == 3; };
         p.alpha = {1, 0, 2};
         return p;
       }},
      {"wheel-32", "a wheel of 32 triangles: level 1 removes only its centre, a removal of degree 32 "
                   "(kMaxRemovableDegree); level 2 every candidate",
       [&] {
         StreamPlan p = from_encoder("wheel-32", HubDisc(32, 6), 3, 0.002);
         p.max_levels = 2;
         // The centre is the one candidate with 32 triangles (in any vertex numbering).
         p.remove = [](uint32_t s, uint32_t, const RemovalPlan& r) { return s > 1 || r.cycle.size() == 32; };
         p.alpha = {2, 1};
         return p;
       }},
      {"k0", "K = 0: every vertex follows the mean; three components, two levels",
       [&] {
         const DynamicMesh mesh = MakeSampleSequence(SampleShape::kComponents, 6, 6);
         StreamPlan p;
         p.vertex_count = mesh.vertex_count;
         p.frame_count = mesh.frame_count;
         p.basis_count = 0;
         p.step = 0.001f;
         p.triangles = mesh.triangles;
         p.basis.frame_count = mesh.frame_count;
         p.basis.steps = {0.0005f};
         p.basis.orders = {2};
         p.basis.values.assign(size_t(3) * mesh.frame_count, 0);
         for (uint32_t f = 0; f < mesh.frame_count; ++f) {
           for (uint32_t a = 0; a < 3; ++a) {
             double sum = 0;
             for (uint32_t v = 0; v < mesh.vertex_count; ++v) sum += mesh.frame(f)[3 * size_t(v) + a];
             p.basis.values[size_t(a) * mesh.frame_count + f] = int32_t(std::lround(sum / mesh.vertex_count / 0.0005));
           }
         }
         p.max_levels = 2;
         p.alpha = {1, 3};
         return p;
       }},
      {"subnormal-steps", "a subnormal HEADER step (the basis scaled by a power of two to match) and two "
                          "basis vectors with subnormal steps; two levels",
       [&] {
         StreamPlan p = from_encoder("subnormal-steps", MakeSampleSequence(SampleShape::kSheet, 8, 8), 5, 0.003);
         // step * B_k unchanged: step / 2^e and each basis step * 2^e, e making step subnormal.
         const int e = 120;  // step ~ 2^-8: 2^-128, subnormal; the basis ~ 2^120, finite
         p.step = std::ldexp(p.step, -e);
         for (size_t i = 1; i < p.basis.steps.size(); ++i) p.basis.steps[i] = std::ldexp(p.basis.steps[i], e);
         const size_t K = p.basis.steps.size() - 1;
         p.basis.steps[K] = std::ldexp(1.5f, -140);
         p.basis.steps[K - 1] = std::ldexp(1.0f, -137);
         p.max_levels = 2;
         p.alpha = {0, 1};
         return p;
       }},
  };
  for (const PlanCase& pc : plan_cases) {
    const StreamPlan base = pc.plan();
    for (const Variant& var : kVariants) {
      StreamPlan plan = base;
      plan.connectivity = var.connectivity;
      plan.static_tables = var.static_tables;
      const std::string name = std::string(pc.name) + var.suffix;
      const std::string what = std::string(var.what) + ": " + pc.what;
      WriteVector(out, name, what, WriteOrDie(name, plan), true);
      valid.push_back({name, what, "writer"});
    }
  }

  // ---- Invalid vectors ---------------------------------------------------------------
  auto read = [&](const std::string& name) {
    std::ifstream f(out + "/" + name + ".mpk", std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  };
  // Bases: small valid vectors of each version, two levels each: A (1.0, container version
  // 1), C (1.1), S (1.2 with CONNECTIVITY).
  const std::string A = "soup", C = "soup-connectivity", S = "soup-static";
  std::vector<Invalid> inv;
  auto add = [&](const std::string& name, const std::string& rule, int spec_result, const std::string& base,
                 const std::string& what, const std::function<void(Parts*)>& edit) {
    Parts p = Split(read(base));
    edit(&p);
    inv.push_back({name, rule, what, base, Join(p), spec_result});
  };
  auto add_bytes = [&](const std::string& name, const std::string& rule, int spec_result, const std::string& base,
                       const std::string& what, const std::function<void(std::vector<uint8_t>*)>& edit) {
    std::vector<uint8_t> b = read(base);
    edit(&b);
    inv.push_back({name, rule, what, base, b, spec_result});
  };
  // Positions of sections in the bases: 0 HEADER, [1 CONNECTIVITY], BASIS, GROUPING, COARSE,
  // LEVEL n .. LEVEL 1.
  const size_t aB = 1, aG = 2, aC = 3, aL = 4;  // A: n = 2, LEVEL 2 at 4, LEVEL 1 at 5
  const size_t cX = 1, sB = 2;  // C and S: CONNECTIVITY at 1; S: BASIS at 2

  // A.2 stream structure and framing.
  add("A.2-1-basis-typed-grouping", "A.2-1", MPK_ERROR_ORDER, A, "the BASIS section's type byte set to 3 (GROUPING)",
      [&](Parts* p) { p->sections[aB][0] = kSectionGrouping; FixCrc(&p->sections[aB]); });
  add("A.2-1-second-header", "A.2-1", MPK_ERROR_ORDER, A, "a copy of the HEADER where BASIS belongs (BASIS and the rest follow)",
      [&](Parts* p) { p->sections.insert(p->sections.begin() + 1, p->sections[0]); });
  add("A.2-1-section-after-last", "A.2-1", MPK_ERROR_ORDER, A, "a copy of LEVEL 1 after LEVEL 1",
      [&](Parts* p) { p->sections.push_back(p->sections.back()); });
  add("A.2-2-level-index", "A.2-2", MPK_ERROR_ORDER, A, "the first LEVEL section's index set to 1 (2 expected)",
      [&](Parts* p) { p->sections[aL][1] = 1; FixCrc(&p->sections[aL]); });
  add("A.2-3-basis-index", "A.2-3", MPK_ERROR_CORRUPT, A, "the BASIS section's index byte set to 1",
      [&](Parts* p) { p->sections[aB][1] = 1; FixCrc(&p->sections[aB]); });
  add("A.2-3-header-index", "A.2-3", MPK_ERROR_CORRUPT, A, "the HEADER section's index byte set to 1",
      [&](Parts* p) { p->sections[0][1] = 1; FixCrc(&p->sections[0]); });
  add("A.2-3-connectivity-index", "A.2-3", MPK_ERROR_CORRUPT, C, "the CONNECTIVITY section's index byte set to 1",
      [&](Parts* p) { p->sections[cX][1] = 1; FixCrc(&p->sections[cX]); });
  add("A.2-4-missing-level", "A.2-4", MPK_ERROR_TRUNCATED, A,
      "LEVEL 1 left out (sectionCount 5 for 6); also A.10-9", [&](Parts* p) { p->sections.pop_back(); });
  add("A.2-5-short-section", "A.2-5", MPK_ERROR_TRUNCATED, A, "the BASIS section cut to its first 5 bytes",
      [&](Parts* p) { p->sections[aB].resize(5); });
  add("A.2-6-checksum", "A.2-6", MPK_ERROR_CHECKSUM, A, "one payload byte of the COARSE section changed, CRC kept",
      [&](Parts* p) { p->sections[aC][4] ^= 0x10; });
  add("A.2-7-type-7", "A.2-7", MPK_ERROR_CORRUPT, A, "the GROUPING section's type byte set to 7",
      [&](Parts* p) { p->sections[aG][0] = 7; FixCrc(&p->sections[aG]); });

  // A.3 HEADER (offsets into the payload).
  auto header_edit = [&](const std::string& name, const std::string& rule, int code, const std::string& what,
                         const std::function<void(std::vector<uint8_t>*)>& f, const std::string& base = "soup") {
    add(name, rule, code, base, what, [&](Parts* p) {
      std::vector<uint8_t> pl = Payload(p->sections[0]);
      f(&pl);
      ReplacePayload(p, 0, pl);
    });
  };
  auto put32 = [](std::vector<uint8_t>* pl, size_t at, uint32_t v) { PutU32(pl, at, v); };
  auto putf = [](std::vector<uint8_t>* pl, size_t at, float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    PutU32(pl, at, u);
  };
  header_edit("A.3-1-payload-3-bytes", "A.3-1", MPK_ERROR_TRUNCATED, "HEADER payload cut to 3 bytes",
              [](std::vector<uint8_t>* pl) { pl->resize(3); });
  header_edit("A.3-2-magic", "A.3-2", MPK_ERROR_MAGIC, "HEADER magic byte 3 set to 0x1B",
              [](std::vector<uint8_t>* pl) { (*pl)[3] = 0x1B; });
  header_edit("A.3-3-payload-27-bytes", "A.3-3", MPK_ERROR_TRUNCATED, "HEADER payload cut to 27 bytes",
              [](std::vector<uint8_t>* pl) { pl->resize(27); });
  header_edit("A.3-4-version-2", "A.3-4", MPK_ERROR_VERSION, "versionMajor 2",
              [](std::vector<uint8_t>* pl) { (*pl)[4] = 2; });
  header_edit("A.3-5-flag-bit-2", "A.3-5", MPK_ERROR_CORRUPT, "flags bit 2 set",
              [](std::vector<uint8_t>* pl) { (*pl)[6] |= 4; });
  header_edit("A.3-5-reserved", "A.3-5", MPK_ERROR_CORRUPT, "reserved byte 1",
              [](std::vector<uint8_t>* pl) { (*pl)[23] = 1; });
  header_edit("A.3-6-vertex-count-0", "A.3-6", MPK_ERROR_CORRUPT, "vertexCount 0",
              [&](std::vector<uint8_t>* pl) { put32(pl, 8, 0); });
  header_edit("A.3-7-vertex-count", "A.3-7", MPK_ERROR_LIMIT, "vertexCount 2^24 + 1",
              [&](std::vector<uint8_t>* pl) { put32(pl, 8, (1u << 24) + 1); });
  header_edit("A.3-7-triangle-count", "A.3-7", MPK_ERROR_LIMIT, "triangleCount 2^25 + 1",
              [&](std::vector<uint8_t>* pl) { put32(pl, 12, (1u << 25) + 1); });
  header_edit("A.3-14-frame-count-0", "A.3-14", MPK_ERROR_CORRUPT, "frameCount 0",
              [&](std::vector<uint8_t>* pl) { put32(pl, 16, 0); });
  header_edit("A.3-7-frame-count", "A.3-7", MPK_ERROR_LIMIT, "frameCount 2^16 + 1",
              [&](std::vector<uint8_t>* pl) { put32(pl, 16, (1u << 16) + 1); });
  header_edit("A.3-8-basis-1025", "A.3-8", MPK_ERROR_LIMIT, "basisCount 1025, frameCount 400",
              [&](std::vector<uint8_t>* pl) { put32(pl, 16, 400); (*pl)[20] = 1025 & 0xFF; (*pl)[21] = 1025 >> 8; });
  header_edit("A.3-8-basis-above-3f", "A.3-8", MPK_ERROR_LIMIT, "basisCount 3F + 1 (25 for F = 8)",
              [&](std::vector<uint8_t>* pl) { (*pl)[20] = 25; (*pl)[21] = 0; });
  header_edit("A.3-8-basis-values", "A.3-8", MPK_ERROR_LIMIT, "basisCount 1024, frameCount 5462: K * 3F > 2^24",
              [&](std::vector<uint8_t>* pl) { put32(pl, 16, 5462); (*pl)[20] = 0; (*pl)[21] = 4; });
  header_edit("A.3-8-coefficients", "A.3-8", MPK_ERROR_LIMIT, "vertexCount 2^24, basisCount 17: K * V > 2^28",
              [&](std::vector<uint8_t>* pl) { put32(pl, 8, 1u << 24); (*pl)[20] = 17; (*pl)[21] = 0; });
  header_edit("A.3-9-levels-33", "A.3-9", MPK_ERROR_LIMIT, "levelCount 33",
              [](std::vector<uint8_t>* pl) { (*pl)[22] = 33; });
  const std::pair<const char*, float> bad_steps[] = {
      {"nan", std::nanf("")}, {"infinity", INFINITY}, {"zero", 0.0f}, {"negative-zero", -0.0f}, {"negative", -0.001f}};
  for (const auto& bs : bad_steps) {
    const float v = bs.second;
    header_edit(std::string("A.3-10-step-") + bs.first, "A.3-10", MPK_ERROR_CORRUPT,
                std::string("HEADER step ") + bs.first, [&, v](std::vector<uint8_t>* pl) { putf(pl, 24, v); });
  }
  header_edit("A.3-11-payload-short", "A.3-11", MPK_ERROR_TRUNCATED, "HEADER payload without its last byte",
              [](std::vector<uint8_t>* pl) { pl->pop_back(); });
  header_edit("A.3-11-payload-long", "A.3-11", MPK_ERROR_TRAILING, "one byte appended to the HEADER payload",
              [](std::vector<uint8_t>* pl) { pl->push_back(0); });
  header_edit("A.3-12-level-count-zero", "A.3-12", MPK_ERROR_CORRUPT, "c_2 set to 0",
              [&](std::vector<uint8_t>* pl) { put32(pl, 32, 0); });
  header_edit("A.3-13-no-coarse-vertex", "A.3-13", MPK_ERROR_CORRUPT, "c_1 raised so that c_1 + c_2 = V",
              [&](std::vector<uint8_t>* pl) {
                const uint32_t V = U32At(*pl, 8), c2 = U32At(*pl, 32);
                put32(pl, 28, V - c2);
              });

  // A.4 range decoder (on the GROUPING payload of A).
  add("A.4-1-first-byte", "A.4-1", MPK_ERROR_CORRUPT, A, "the first byte of the GROUPING payload set to 1",
      [&](Parts* p) { SetPayloadByte(p, aG, 0, 1); });
  // Both flags of A.4.1: a non-zero first byte in a payload too short to initialise. The
  // read past the end decides the code (MPK_ERROR_TRUNCATED), the first failure the rule.
  add("A.4-1-first-byte-and-short", "A.4-1", MPK_ERROR_TRUNCATED, A,
      "the GROUPING payload replaced by the 3 bytes 01 00 00: A.4-1 and a read past the end (A.4-3) in init",
      [&](Parts* p) { ReplacePayload(p, aG, {1, 0, 0}); });
  add("A.4-2-initial-code", "A.4-2", MPK_ERROR_CORRUPT, A,
      "the GROUPING payload's bytes 1 .. 4 set to FF: code = 0xFFFFFFFF after initialisation",
      [&](Parts* p) { for (size_t i = 1; i <= 4; ++i) p->sections[aG][2 + i] = 0xFF; FixCrc(&p->sections[aG]); });
  add("A.4-3-grouping-cut", "A.4-3", MPK_ERROR_TRUNCATED, A, "the last byte of the GROUPING payload removed",
      [&](Parts* p) { auto pl = Payload(p->sections[aG]); pl.pop_back(); ReplacePayload(p, aG, pl); });
  add("A.4-4-grouping-trailing", "A.4-4", MPK_ERROR_TRAILING, A, "a zero byte appended to the GROUPING payload",
      [&](Parts* p) { auto pl = Payload(p->sections[aG]); pl.push_back(0); ReplacePayload(p, aG, pl); });
  add("A.4-4-coarse-trailing", "A.4-4", MPK_ERROR_TRAILING, A, "a zero byte appended to the COARSE payload",
      [&](Parts* p) { auto pl = Payload(p->sections[aC]); pl.push_back(0); ReplacePayload(p, aC, pl); });
  add("A.4-5-basis-escape", "A.4-5", MPK_ERROR_CORRUPT, A,
      "the BASIS values part replaced: its first integer has an escape prefix of 28 ones", [&](Parts* p) {
        auto pl = Payload(p->sections[aB]);
        const uint32_t K = 4;  // soup: K = 4
        pl.resize(5 * (K + 1));
        BitScript b;
        b.OverlongInteger("ctx0");
        auto v = b.Finish();
        pl.insert(pl.end(), v.begin(), v.end());
        ReplacePayload(p, aB, pl);
      });
  add("A.4-5-coarse-escape", "A.4-5", MPK_ERROR_CORRUPT, A,
      "the COARSE payload replaced: the first residual has an escape prefix of 28 ones", [&](Parts* p) {
        BitScript b;
        b.OverlongInteger("ctx");
        ReplacePayload(p, aC, b.Finish());
      });

  // A.5 BASIS (soup: K = 4, payload: 5 (K + 1) fixed bytes, then the values).
  add("A.5-1-fixed-part-short", "A.5-1", MPK_ERROR_TRUNCATED, A, "BASIS payload cut to 5 (K + 1) - 1 = 24 bytes",
      [&](Parts* p) { auto pl = Payload(p->sections[aB]); pl.resize(24); ReplacePayload(p, aB, pl); });
  add("A.5-2-step-zero", "A.5-2", MPK_ERROR_CORRUPT, A, "step of basis vector 1 (i = 2) set to 0",
      [&](Parts* p) { SetPayloadF32(p, aB, 10, 0.0f); });
  add("A.5-2-step-nan", "A.5-2", MPK_ERROR_CORRUPT, A, "step of the mean (i = 0) set to NaN",
      [&](Parts* p) { SetPayloadF32(p, aB, 0, std::nanf("")); });
  add("A.5-2-step-negative", "A.5-2", MPK_ERROR_CORRUPT, A, "step of basis vector 3 (i = 4) set to -1",
      [&](Parts* p) { SetPayloadF32(p, aB, 20, -1.0f); });
  add("A.5-2-step-infinity", "A.5-2", MPK_ERROR_CORRUPT, A, "step of basis vector 0 (i = 1) set to infinity",
      [&](Parts* p) { SetPayloadF32(p, aB, 5, INFINITY); });
  add("A.5-3-order-3", "A.5-3", MPK_ERROR_CORRUPT, A, "predictor order of basis vector 0 (i = 1) set to 3",
      [&](Parts* p) { SetPayloadByte(p, aB, 9, 3); });
  // A.5-5: the values part is unchanged (its contexts do not depend on the steps), so it
  // decodes as before; a value of magnitude >= 2 times the largest binary32 rounds to infinity.
  add("A.5-5-mean-infinite", "A.5-5", MPK_ERROR_CORRUPT, A,
      "step of the mean (i = 0) set to the largest finite binary32: its values of magnitude >= 2 dequantize to infinity",
      [&](Parts* p) { SetPayloadF32(p, aB, 0, FLT_MAX); });
  add("A.5-5-basis-infinite", "A.5-5", MPK_ERROR_CORRUPT, A,
      "step of basis vector 0 (i = 1) set to the largest finite binary32: its values of magnitude >= 2 dequantize to "
      "infinity",
      [&](Parts* p) { SetPayloadF32(p, aB, 5, FLT_MAX); });
  add("A.5-5-static-basis-infinite", "A.5-5", MPK_ERROR_CORRUPT, S,
      "static tables: step of basis vector 0 (i = 1) set to the largest finite binary32 (checked after A.16-6, A.16-7)",
      [&](Parts* p) { SetPayloadF32(p, sB, 5, FLT_MAX); });
  {
    // A.5-4 and A.8-1 are written with the stream writer: the soup plan with one value out of
    // range; everything else as in the valid vector written from the same plan.
    const DynamicMesh mesh = Soup(6, 8);
    StreamPlan plan;
    Extract("soup-plan", mesh, EncodeOrDie("soup-plan", mesh, 4, 0.003, 0, false, false), &plan);
    plan.max_levels = 2;
    const std::string W = "soup-written";
    WriteVector(out, W, "version 1.0: the soup of vector soup written by the stream writer (every candidate "
                        "removed, alpha 0); the base of invalid vectors", WriteOrDie(W, plan), true);
    valid.push_back({W, "base of invalid vectors", "writer"});
    {
      StreamPlan p = plan;
      for (auto& o : p.basis.orders) o = 0;
      WriteVector(out, "soup-written-order-0", "version 1.0: soup-written with every basis predictor order 0",
                  WriteOrDie("soup-written-order-0", p), true);
      valid.push_back({"soup-written-order-0", "base of invalid vectors", "writer"});
      p.basis.values[5] = (1 << 28) + 1;
      WrittenStream ws;
      Status st = WriteStream(p, &ws);
      if (!st.ok()) Die(st.message);
      inv.push_back({"A.5-4-basis-value", "A.5-4", "the mean's x value of frame 5 is 2^28 + 1 (order 0: the residual)",
                     "soup-written-order-0", ws.container, MPK_ERROR_CORRUPT});
    }
    WrittenStream ws;
    Status st = WriteStream(plan, &ws);
    if (!st.ok()) Die(st.message);
    // A coarse vertex (one not removed) and a vertex of level 1.
    std::vector<uint8_t> removed(plan.vertex_count, 0);
    {
      // The vertices removed by the written plan: from the replay of its grouping.
      DecimationMesh m(plan.vertex_count, ws.triangles.data(), ws.triangles.size() / 3);
      LevelRecord r1;
      r1.link_offsets.push_back(0);
      RunDecimationStep(&m, 1, [](uint32_t, const RemovalPlan&) { return 1; }, &r1);
      for (uint32_t v : r1.vertices) removed[v] = 1;
      StreamPlan pc = plan;
      uint32_t coarse_v = 0;
      // A vertex of LEVEL 1 (the last section) and the first coarse vertex left: the decoder meets
      // each bound violation at that vertex, after every other section decoded.
      pc.q[size_t(r1.vertices.front()) * 4 + 1] = (1 << 24) + 1;
      WrittenStream w1;
      if (!WriteStream(pc, &w1).ok()) Die("A.8-1 level");
      inv.push_back({"A.8-1-level-coefficient", "A.8-1",
                     "one coefficient of a vertex of LEVEL 1 written as 2^24 + 1 (prediction plus residual)", W,
                     w1.container, MPK_ERROR_CORRUPT});
      for (uint32_t v = 0; v < plan.vertex_count; ++v) {
        if (!removed[v]) {
          coarse_v = v;
          break;
        }
      }
      StreamPlan pc2 = plan;
      pc2.q[size_t(coarse_v) * 4] = -(1 << 24) - 1;
      WrittenStream w2;
      if (!WriteStream(pc2, &w2).ok()) Die("A.8-1 coarse");
      inv.push_back({"A.8-1-coarse-coefficient", "A.8-1",
                     "one coefficient of a coarse vertex written as -2^24 - 1 (prediction plus residual)", W,
                     w2.container, MPK_ERROR_CORRUPT});
    }
  }

  // A.6 GROUPING.
  header_edit("A.6-1-level-count", "A.6-1", MPK_ERROR_TOPOLOGY, "c_1 raised by one in the HEADER",
              [&](std::vector<uint8_t>* pl) { put32(pl, 28, U32At(*pl, 28) + 1); });

  // A.8 LEVEL.
  add("A.8-2-empty-level", "A.8-2", MPK_ERROR_TRUNCATED, A, "the LEVEL 2 payload emptied",
      [&](Parts* p) { ReplacePayload(p, aL, {}); });
  add("A.8-3-alpha-5", "A.8-3", MPK_ERROR_CORRUPT, A, "the LEVEL 2 correction byte set to 5",
      [&](Parts* p) { SetPayloadByte(p, aL, 0, 5); });

  // A.9 triangle list against the HEADER (container version 1 carries the list).
  add("A.9-2-vertex-count", "A.9-2", MPK_ERROR_TOPOLOGY, A, "vertexCount 3T + 4 in the HEADER and the container",
      [&](Parts* p) {
        auto pl = Payload(p->sections[0]);
        PutU32(&pl, 8, 3 * p->T + 4);
        ReplacePayload(p, 0, pl);
        p->V = 3 * p->T + 4;
      });
  add("A.9-3-index", "A.9-3", MPK_ERROR_TOPOLOGY, A, "the container's index 7 set to V",
      [&](Parts* p) { p->indices[7] = p->V; });

  // A.10 container.
  add_bytes("A.10-1-three-bytes", "A.10-1", MPK_ERROR_TRUNCATED, A, "the first 3 bytes", [](std::vector<uint8_t>* b) { b->resize(3); });
  add_bytes("A.10-2-magic", "A.10-2", MPK_ERROR_MAGIC, A, "magic \"MPKD\"", [](std::vector<uint8_t>* b) { (*b)[3] = 'D'; });
  add_bytes("A.10-3-cut-fields", "A.10-3", MPK_ERROR_TRUNCATED, A, "the first 12 bytes", [](std::vector<uint8_t>* b) { b->resize(12); });
  add_bytes("A.10-4-version-3", "A.10-4", MPK_ERROR_VERSION, A, "container version 3", [](std::vector<uint8_t>* b) { PutU32(b, 4, 3); });
  add("A.10-5-section-count-3", "A.10-5", MPK_ERROR_LIMIT, A, "sectionCount 3 (sections and sizes for 3)",
      [&](Parts* p) { p->sections.resize(3); });
  add("A.10-5-section-count-37", "A.10-5", MPK_ERROR_LIMIT, A, "sectionCount field 37 (the file as before)",
      [&](Parts* p) { p->count_override = 37; });
  add_bytes("A.10-5-triangle-count", "A.10-5", MPK_ERROR_LIMIT, A, "container triangleCount 2^25 + 1",
            [](std::vector<uint8_t>* b) { PutU32(b, 12, (1u << 25) + 1); });
  add_bytes("A.10-6-cut-sizes", "A.10-6", MPK_ERROR_TRUNCATED, A, "cut within sectionSizes (22 bytes)",
            [](std::vector<uint8_t>* b) { b->resize(22); });
  add_bytes("A.10-7-short", "A.10-7", MPK_ERROR_TRUNCATED, A, "the last byte of the file removed",
            [](std::vector<uint8_t>* b) { b->pop_back(); });
  add_bytes("A.10-7-long", "A.10-7", MPK_ERROR_TRAILING, A, "a zero byte appended to the file",
            [](std::vector<uint8_t>* b) { b->push_back(0); });
  add("A.10-7a-version-1-with-flag", "A.10-7a", MPK_ERROR_CORRUPT, C,
      "a version 1.1 stream in a version 1 container (with its triangle list)", [&](Parts* p) {
        p->version = 1;
        VectorExpectation e;
        ComputeExpectation(read(C), &e);
        p->indices = e.triangles;
      });
  add("A.10-7a-version-2-without-flag", "A.10-7a", MPK_ERROR_CORRUPT, A,
      "a version 1.0 stream in a version 2 container (no triangle list)", [&](Parts* p) {
        p->version = 2;
        p->indices.clear();
      });
  add("A.10-7a-triangle-count", "A.10-7a", MPK_ERROR_CORRUPT, C, "version 2: container triangleCount T + 1",
      [&](Parts* p) { p->T += 1; });
  add("A.10-8-vertex-count", "A.10-8", MPK_ERROR_CORRUPT, A, "container vertexCount V - 1",
      [&](Parts* p) { p->V -= 1; });
  add("A.10-9-incomplete", "A.10-9", MPK_ERROR_TRUNCATED, C, "both LEVEL sections left out",
      [&](Parts* p) { p->sections.resize(p->sections.size() - 2); });

  // A.15 CONNECTIVITY and the rules C-1 .. C-7 of spec/connectivity.md.
  add("A.15-1-C-1-new-vertex", "A.15-1 (C-1)", MPK_ERROR_CORRUPT, C,
      "vertexCount V - 3 in the HEADER and the container (two vertices are unused): the last new vertex of the triangle list has no index",
      [&](Parts* p) {
        auto pl = Payload(p->sections[0]);
        PutU32(&pl, 8, p->V - 3);
        ReplacePayload(p, 0, pl);
        p->V -= 3;
      });
  {
    // Crafted CONNECTIVITY payloads (fresh models; the decoder fails at the last symbol).
    BitScript c2;
    c2.Bit("seed_fresh0", 0);
    c2.Integer("seed_vertex", 0);
    const auto p2 = c2.Finish();
    add("A.15-1-C-2-seed-reference", "A.15-1 (C-2)", MPK_ERROR_CORRUPT, C,
        "CONNECTIVITY payload replaced: the first seed's first vertex refers back (d = 0) with no vertex yet",
        [&](Parts* p) { ReplacePayload(p, cX, p2); });
    auto explicit_after_seed = [&](int d) {
      // Seed (0, 1, 2); gate 0 -> 1: slot 0 (first right, vertex 2) usable, slot 1 the same
      // vertex: shape SAME = 4; triangle found; not slot 0, not new, then explicit d.
      BitScript b;
      for (int i = 0; i < 3; ++i) b.Bit("seed_fresh" + std::to_string(i), 1);
      b.Bit("exists", 1);
      b.Bit("slot0", 0);
      b.Bit("fresh", 0);
      b.Integer("explicit", d);
      return b.Finish();
    };
    const auto p3 = explicit_after_seed(5), p4 = explicit_after_seed(0);
    add("A.15-1-C-3-explicit-range", "A.15-1 (C-3)", MPK_ERROR_CORRUPT, C,
        "CONNECTIVITY payload replaced: after a seed triangle, an explicit vertex a + 5 >= next = 3",
        [&](Parts* p) { ReplacePayload(p, cX, p3); });
    add("A.15-1-C-4-explicit-gate", "A.15-1 (C-4)", MPK_ERROR_CORRUPT, C,
        "CONNECTIVITY payload replaced: after a seed triangle, an explicit vertex equal to the gate's start a",
        [&](Parts* p) { ReplacePayload(p, cX, p4); });
    BitScript c5;
    c5.Bit("seed_fresh0", 0);
    c5.OverlongInteger("seed_vertex");
    const auto p5 = c5.Finish();
    add("A.15-1-C-5-escape", "A.15-1 (C-5)", MPK_ERROR_CORRUPT, C,
        "CONNECTIVITY payload replaced: the first seed vertex reference has an escape prefix of 28 ones",
        [&](Parts* p) { ReplacePayload(p, cX, p5); });
  }
  add("A.15-1-C-6-cut", "A.15-1 (C-6)", MPK_ERROR_CORRUPT, C, "the CONNECTIVITY payload cut to its first 8 bytes",
      [&](Parts* p) { auto pl = Payload(p->sections[cX]); pl.resize(8); ReplacePayload(p, cX, pl); });
  add("A.15-1-C-7-trailing", "A.15-1 (C-7)", MPK_ERROR_CORRUPT, C, "a zero byte appended to the CONNECTIVITY payload",
      [&](Parts* p) { auto pl = Payload(p->sections[cX]); pl.push_back(0); ReplacePayload(p, cX, pl); });
  add("A.15-1-C-7-fewer-triangles", "A.15-1 (C-7)", MPK_ERROR_CORRUPT, C,
      "triangleCount T - 1 in the HEADER and the container: bytes are left after T - 1 triangles", [&](Parts* p) {
        auto pl = Payload(p->sections[0]);
        PutU32(&pl, 12, p->T - 1);
        ReplacePayload(p, 0, pl);
        p->T -= 1;
      });

  // A.16 static tables, in the BASIS values part of S (K = 4: 25 fixed bytes, C = 7).
  auto basis_static = [&](const std::string& name, const std::string& rule, int code, const std::string& what,
                          const std::function<std::vector<uint8_t>(const std::vector<uint8_t>&)>& values) {
    add(name, rule, code, S, what, [&](Parts* p) {
      auto pl = Payload(p->sections[sB]);
      std::vector<uint8_t> fixed(pl.begin(), pl.begin() + 25), rest(pl.begin() + 25, pl.end());
      auto v = values(rest);
      fixed.insert(fixed.end(), v.begin(), v.end());
      ReplacePayload(p, sB, fixed);
    });
  };
  basis_static("A.16-1-short", "A.16-1", MPK_ERROR_TRUNCATED, "BASIS static payload cut to 7 bytes",
               [](const std::vector<uint8_t>& r) { return std::vector<uint8_t>(r.begin(), r.begin() + 7); });
  basis_static("A.16-1-sizes", "A.16-1", MPK_ERROR_TRUNCATED, "BASIS static payload: tsize raised by the payload's size",
               [](std::vector<uint8_t> r) { PutU32(&r, 0, U32At(r, 0) + uint32_t(r.size())); return r; });
  {
    Bits empty_mask;
    empty_mask.Put(1, 1);
    empty_mask.Put(0, 16);
    Bits zero_freq;
    zero_freq.Put(1, 1);
    zero_freq.Put(3, 16);
    zero_freq.Put(0, 12);
    Bits over;
    over.Put(1, 1);
    over.Put(7, 16);
    over.Put(2048, 12);
    over.Put(2048, 12);  // the sum reaches 4096 before the last token
    Bits cut;
    cut.Put(1, 1);
    const auto st = States(1u << 16);
    basis_static("A.16-2-empty-mask", "A.16-2", MPK_ERROR_CORRUPT, "BASIS tables: context 0 present with mask 0",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(empty_mask.bytes, st, {}); });
    basis_static("A.16-2-zero-frequency", "A.16-2", MPK_ERROR_CORRUPT,
                 "BASIS tables: context 0 with tokens 0 and 1, frequency of token 0 read as 0",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(zero_freq.bytes, st, {}); });
    basis_static("A.16-2-sum-4096", "A.16-2", MPK_ERROR_CORRUPT,
                 "BASIS tables: context 0 with tokens 0, 1, 2, frequencies 2048 and 2048 read: the sum reaches 4096",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(over.bytes, st, {}); });
    basis_static("A.16-3-tables-cut", "A.16-3", MPK_ERROR_TRUNCATED,
                 "BASIS tables part of 1 byte: context 0 present, its mask missing",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(cut.bytes, st, {}); });
    // tsize one byte too large / a padding bit set: the valid tables of S, re-read.
    basis_static("A.16-3-tsize", "A.16-3", MPK_ERROR_CORRUPT, "BASIS tables part with a zero byte appended (tsize + 1)",
                 [](const std::vector<uint8_t>& r) {
                   const uint32_t ts = U32At(r, 0), rs = U32At(r, 4);
                   std::vector<uint8_t> t(r.begin() + 8, r.begin() + 8 + ts), rans(r.begin() + 8 + ts, r.begin() + 8 + ts + rs),
                       raw(r.begin() + 8 + ts + rs, r.end());
                   t.push_back(0);
                   return StaticPayload(t, rans, raw);
                 });
    // All contexts without a table: 7 zero bits and one padding bit.
    Bits pad;
    pad.Put(0, 7);
    pad.Put(1, 1);
    basis_static("A.16-3-padding", "A.16-3", MPK_ERROR_CORRUPT,
                 "BASIS tables: seven contexts without a table (all values 0), the padding bit set",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(pad.bytes, st, {}); });
    Bits none;
    none.Put(0, 7);
    basis_static("A.16-4-escape", "A.16-4", MPK_ERROR_CORRUPT,
                 "BASIS: context 0 codes only token 15; the first value's escape length e = 29",
                 [&](const std::vector<uint8_t>&) {
                   Bits raw;
                   raw.Put(29, 5);
                   return StaticPayload(OneTokenTables(7, 15), st, raw.bytes);
                 });
    basis_static("A.16-5-raw", "A.16-5", MPK_ERROR_TRUNCATED,
                 "BASIS: context 0 codes only token 1 (a sign bit each), the raw part empty",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(OneTokenTables(7, 1), st, {}); });
    basis_static("A.16-5-word", "A.16-5", MPK_ERROR_TRUNCATED,
                 "BASIS: context 0 with tokens 0 and 1 at 2048 each: the first value needs a word, the rANS part has none",
                 [&](const std::vector<uint8_t>&) {
                   Bits t;
                   t.Put(1, 1);
                   t.Put(3, 16);
                   t.Put(2048, 12);
                   for (int c = 1; c < 7; ++c) t.Put(0, 1);
                   return StaticPayload(t.bytes, st, {});
                 });
    basis_static("A.16-6-initial-state", "A.16-6", MPK_ERROR_CORRUPT, "BASIS: all values 0, state x[0] = 2^16 - 1",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(none.bytes, States((1u << 16) - 1), {}); });
    basis_static("A.16-6-rsize-odd", "A.16-6", MPK_ERROR_CORRUPT, "BASIS: all values 0, a rANS part of 17 bytes",
                 [&](const std::vector<uint8_t>&) {
                   auto s17 = st;
                   s17.push_back(0);
                   return StaticPayload(none.bytes, s17, {});
                 });
    basis_static("A.16-6-rsize-14", "A.16-6", MPK_ERROR_CORRUPT, "BASIS: all values 0, a rANS part of 14 bytes",
                 [&](const std::vector<uint8_t>&) {
                   auto s14 = st;
                   s14.resize(14);
                   return StaticPayload(none.bytes, s14, {});
                 });
    basis_static("A.16-6-final-state", "A.16-6", MPK_ERROR_CORRUPT,
                 "BASIS: all values 0 (no state changes), state x[0] = 2^16 + 1 at the end",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(none.bytes, States((1u << 16) + 1), {}); });
    basis_static("A.16-7-words-left", "A.16-7", MPK_ERROR_TRAILING, "BASIS: all values 0, one word after the states",
                 [&](const std::vector<uint8_t>&) {
                   auto s18 = st;
                   s18.push_back(0);
                   s18.push_back(0);
                   return StaticPayload(none.bytes, s18, {});
                 });
    basis_static("A.16-7-raw-byte", "A.16-7", MPK_ERROR_TRAILING, "BASIS: all values 0, a raw part of one zero byte",
                 [&](const std::vector<uint8_t>&) { return StaticPayload(none.bytes, st, {0}); });
    basis_static("A.16-7-raw-padding", "A.16-7", MPK_ERROR_TRAILING,
                 "BASIS values all 0 but the first (residual 1: one sign bit in the raw part), coded by the "
                 "library's static coder; a padding bit of the last raw byte set",
                 [&](const std::vector<uint8_t>&) {
                   std::vector<StaticSymbol> symbols;
                   const uint32_t F = 8, classes[5] = {0, 1, 1, 2, 2};  // soup: F = 8, K = 4
                   for (uint32_t i = 0; i < 5; ++i) {
                     for (uint32_t j = 0; j < 3 * F; ++j) symbols.push_back({classes[i], i == 0 && j == 0 ? 1 : 0});
                   }
                   std::vector<uint8_t> pl = EncodeStatic(symbols, 7);
                   if (pl.size() != 8 + U32At(pl, 0) + U32At(pl, 4) + 1) Die("A.16-7-raw-padding: expected one raw byte");
                   pl.back() |= 1;
                   return pl;
                 });
  }

  // The same rules in COARSE and LEVEL payloads of S (C = 64; LEVEL after its correction byte).
  const size_t sC = 4, sL = 5;  // S: COARSE at 4, LEVEL 2 at 5
  add("A.16-1-level-short", "A.16-1", MPK_ERROR_TRUNCATED, S,
      "LEVEL 2: the correction byte and the first 7 bytes of its static-table payload", [&](Parts* p) {
        auto pl = Payload(p->sections[sL]);
        pl.resize(8);
        ReplacePayload(p, sL, pl);
      });
  add("A.16-6-coarse-initial-state", "A.16-6", MPK_ERROR_CORRUPT, S,
      "COARSE: the first rANS state x[0] set to 2^16 - 1", [&](Parts* p) {
        auto pl = Payload(p->sections[sC]);
        PutU32(&pl, 8 + U32At(pl, 0), (1u << 16) - 1);
        ReplacePayload(p, sC, pl);
      });
  add("A.16-7-level-words-left", "A.16-7", MPK_ERROR_TRAILING, S,
      "LEVEL 2: a zero word inserted at the end of the rANS part (rsize + 2)", [&](Parts* p) {
        auto pl = Payload(p->sections[sL]);
        const uint32_t ts = U32At(pl, 1), rs = U32At(pl, 5);
        pl.insert(pl.begin() + std::ptrdiff_t(1 + 8 + ts + rs), {0, 0});
        PutU32(&pl, 5, rs + 2);
        ReplacePayload(p, sL, pl);
      });

  // The valid twins of the crafted static-table payloads are valid streams (their decoding
  // is checked here, not written): all values 0; token 1 only with 24 sign bits.
  {
    Parts p = Split(read(S));
    auto pl = Payload(p.sections[sB]);
    pl.resize(25);
    Bits none;
    none.Put(0, 7);
    auto v = StaticPayload(none.bytes, States(1u << 16), {});
    pl.insert(pl.end(), v.begin(), v.end());
    ReplacePayload(&p, sB, pl);
    mpk_decoder* d = nullptr;
    const auto bytes = Join(p);
    if (mpk_decode_container(bytes.data(), bytes.size(), &d) != MPK_OK) Die("the all-zero static BASIS twin is not valid");
    mpk_decoder_destroy(d);
  }

  // Each invalid vector: where the decoder stops, checked against the rule's code.
  Json ij;
  ij["format"] = "morphpack invalid decoder vectors 1";
  Json cases = Json::array();
  int mismatches = 0;
  for (const Invalid& v : inv) {
    const ReplayOutcome o = ReplayContainer(v.bytes);
    if (o.result != o.container_result) Die(v.name + ": the replay and mpk_decode_container disagree");
    if (o.result == MPK_OK) Die(v.name + ": decodes");
    if (!WriteFile(out + "/invalid/" + v.name + ".mpk", v.bytes.data(), v.bytes.size())) Die("cannot write " + v.name);
    Json e;
    e["file"] = "invalid/" + v.name + ".mpk";
    // "A.15-1 (C-n)": the rule of this appendix and the one of spec/connectivity.md section 6.
    const size_t cpos = v.rule.find(" (C-");
    e["rule"] = v.rule.substr(0, cpos);
    if (cpos != std::string::npos) e["connectivityRule"] = v.rule.substr(cpos + 2, v.rule.size() - cpos - 3);
    // Rules whose text names the same rejection (a decoder may report either id).
    static const std::pair<const char*, const char*> kSame[] = {
        {"A.2-4", "A.10-9"}, {"A.10-9", "A.2-4"}, {"A.4-1", "A.4-4"}, {"A.4-2", "A.4-4"}, {"A.4-3", "A.4-4"}};
    Json other = Json::array();
    for (const auto& sr : kSame) {
      if (v.rule == sr.first) other.push_back(sr.second);
    }
    if (!other.empty()) e["otherRules"] = other;
    e["base"] = v.base + ".mpk";
    e["change"] = v.what;
    e["result"] = o.result;
    e["code"] = ResultName(o.result);
    e["resultName"] = mpk_result_string(mpk_result(o.result));
    if (o.result != v.spec_result) {
      e["specResult"] = v.spec_result;
      e["specCode"] = ResultName(v.spec_result);
      mismatches++;
      std::printf("invalid/%s: result %d, the spec's code for %s is %d\n", v.name.c_str(), o.result, v.rule.c_str(),
                  v.spec_result);
    }
    e["stage"] = o.stage;
    if (o.section >= 0) e["section"] = o.section;
    if (!o.message.empty()) e["message"] = o.message;
    cases.push_back(e);
  }
  ij["vectors"] = cases;
  Json unreached = Json::array();
  unreached.push_back({{"rule", "A.9-1"},
                       {"why", "the container always carries exactly 3T indices (A.10-7 fixes the byte count), so the "
                               "index count cannot differ from 3T; only a carrier such as glTF can break it "
                               "(mpk_decoder_create with index_count != 3T)"}});
  unreached.push_back({{"rule", "A.4-2 (code >= range after a decoded bit)"},
                       {"why", "decode_bit keeps code < range once it holds; decode_direct does whenever range is "
                               "even at the direct bit (with range = 2r + 1 and code = 2r the bit gives code = range), "
                               "and no stream with an odd range at a direct bit is known: a decoder written from A.4 met "
                               "none in 4267 direct bits of 1500 random streams (bytes FF with probability 0.9), and no "
                               "constructed stream reached the condition (spec/review-2.md P13); the reachable case is "
                               "code = 0xFFFFFFFF after initialisation (vector A.4-2-initial-code)"}});
  ij["unreachable"] = unreached;
  // The manifests live in a subfolder: a reader of the flat NAME.json files of the valid
  // vectors (conformance/vectors/*.json) meets no other JSON.
  std::filesystem::create_directories(out + "/manifests");
  if (!WriteText(out + "/manifests/invalid.json", ij.dump(2) + "\n")) Die("cannot write manifests/invalid.json");

  // The manifest of the valid vectors: coverage measured from the bytes, triangle hashes.
  Json manifest;
  manifest["format"] = "morphpack decoder vectors 1";
  manifest["vectors"] = Json::array();
  for (const ValidVector& v : valid) {
    const std::vector<uint8_t> bytes = read(v.name);
    Json covers;
    Status st = AnalyzeCoverage(bytes, &covers);
    if (!st.ok()) Die(v.name + ": coverage: " + st.message);
    VectorExtras x;
    st = ComputeExtras(bytes, &x);
    if (!st.ok()) Die(v.name + ": " + st.message);
    Json e;
    e["name"] = v.name;
    e["madeBy"] = v.made_by;
    e["covers"] = covers;
    Json mh = Json::array(), mc = Json::array();
    for (size_t i = 0; i < x.mesh_hashes.size(); ++i) {
      mh.push_back(Hex64(x.mesh_hashes[i]));
      mc.push_back(x.mesh_triangle_counts[i]);
    }
    e["meshTriangleCounts"] = mc;
    e["meshTrianglesHashFnv1a64"] = mh;
    e["indicesHashFnv1a64"] = Hex64(x.indices_hash);
    e["basisHashFnv1a64"] = Hex64(x.basis_hash);
    manifest["vectors"].push_back(e);
  }
  if (!WriteText(out + "/manifests/valid.json", manifest.dump(2) + "\n")) Die("cannot write manifests/valid.json");
  std::printf("%zu valid vectors, %zu invalid (%d with a code other than the spec's)\n", valid.size(), inv.size(),
              mismatches);
  return 0;
}
