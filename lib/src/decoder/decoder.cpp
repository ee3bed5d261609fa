// The decoder behind the C API of morphpack.h: the decoder's state, the order of sections
// (spec A.2), each section handed to its codec (coding/), the queries, and the container
// (A.10).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "bitstream/container_decoder.h"
#include "bitstream/format.h"
#include "bitstream/section_decoder.h"
#include "coding/basis_decoder.h"
#include "coding/coarse_decoder.h"
#include "coding/coefficient_model.h"
#include "coding/connectivity_decoder.h"
#include "coding/grouping_decoder.h"
#include "coding/level_decoder.h"
#include "decimation/coarse_traversal.h"
#include "decimation/decimation_mesh.h"
#include "decoder/evaluate.h"
#include "prediction/level_prediction.h"
#include "morphpack/morphpack.h"

using namespace morphpack;

// Out-of-memory handling. With C++ exceptions, an allocation failure is caught and returned
// as MPK_ERROR_MEMORY. Without them (the WebAssembly build: the wasm32 libc++abi has no
// __cxa_throw) a failed allocation stops the program (lib/wasm/allocation.cpp makes it trap),
// so a loader there bounds the memory a stream needs from its header before decoding
// (js/morphpack_decoder.js does).
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#define MPK_TRY try
#define MPK_CATCH_BAD_ALLOC catch (const std::bad_alloc&)
#else
#define MPK_TRY if (true)
#define MPK_CATCH_BAD_ALLOC else
#endif

struct mpk_decoder {
  StreamHeader header;
  std::vector<uint32_t> indices;
  uint32_t sections_done = 1;
  std::string message;

  QuantizedBasis qbasis;
  std::vector<float> mean, basis;

  std::unique_ptr<DecimationMesh> mesh;
  std::vector<LevelRecord> levels;  // levels[s - 1]: step s
  CoarseOrder coarse_order;

  // V x K quantized coefficients, current best. The rows of the levels 1 .. unrefined_from
  // are stale until Materialize() predicts them (spec A.8.5): a loader that adds every
  // section before reading pays that prediction once, not after each LEVEL section. No
  // LEVEL section reads those rows (its links lie in M_s, A.8.3).
  mutable std::vector<int32_t> q;
  mutable uint32_t unrefined_from = 0;
  std::vector<int32_t> residual;  // V x K decoded residuals (zero where not yet refined)
  uint32_t refined = 0;
  // The residual context model carries over from COARSE through the LEVEL sections.
  std::unique_ptr<CoefficientModel> model;
  // Dequantized coefficients, coefficient-major (K x V), built on the first position query
  // after a section: the layout lets the per-frame blend run over contiguous vertices.
  mutable std::vector<float> blend_cache;
  mutable bool blend_valid = false;

  uint32_t K() const { return header.basis_count; }
  uint32_t V() const { return header.vertex_count; }
  // Sections expected: HEADER, [CONNECTIVITY when the HEADER says so], BASIS, GROUPING,
  // COARSE, then level_count LEVEL sections. Logical() counts them without CONNECTIVITY.
  uint32_t Extra() const { return header.has_connectivity() ? 1 : 0; }
  uint32_t Logical() const { return sections_done > Extra() ? sections_done - Extra() : 1; }
  bool BasisDone() const { return Logical() >= 2; }
  bool CoarseDone() const { return Logical() >= 4; }
};

namespace {

mpk_result Fail(mpk_decoder* d, int code, const std::string& message) {
  d->message = message;
  return mpk_result(code);
}

// Re-predicts every level not yet refined from its links with zero residual (spec A.8.5):
// the positions a loader shows before the rest of the file arrives.
void PredictUnrefined(uint32_t first_unrefined_step, const std::vector<LevelRecord>& levels, uint32_t K,
                      std::vector<int32_t>* q) {
  std::vector<int64_t> pred(K);
  for (uint32_t s = first_unrefined_step; s >= 1; --s) {
    const LevelRecord& rec = levels[s - 1];
    for (size_t i = 0; i < rec.vertices.size(); ++i) {
      const uint32_t* link = rec.links.data() + rec.link_offsets[i];
      uint32_t n = rec.link_offsets[i + 1] - rec.link_offsets[i];
      PredictAverage(link, n, q->data(), K, pred.data());
      int32_t* out = q->data() + size_t(rec.vertices[i]) * K;
      for (uint32_t k = 0; k < K; ++k) {
        // Averages of bounded values stay bounded: no clamp is needed here.
        out[k] = int32_t(pred[k]);
      }
    }
  }
}

// Brings q to the state A.8.5 defines after the sections decoded so far.
mpk_result Materialize(const mpk_decoder* d) {
  if (d->unrefined_from == 0) return MPK_OK;
  MPK_TRY {
    PredictUnrefined(d->unrefined_from, d->levels, d->K(), &d->q);
  } MPK_CATCH_BAD_ALLOC {
    return MPK_ERROR_MEMORY;  // q is unchanged but for rows that are re-predicted anyway
  }
  d->unrefined_from = 0;
  return MPK_OK;
}

mpk_result AddConnectivity(mpk_decoder* d, const SectionView& s) {
  std::vector<uint32_t> triangles;
  std::string msg;
  if (!DecodeConnectivity(s.payload, s.payload_size, d->V(), d->header.triangle_count, &triangles, &msg)) {
    return Fail(d, MPK_ERROR_CORRUPT, "CONNECTIVITY: " + msg);
  }
  d->indices = std::move(triangles);
  return MPK_OK;
}

mpk_result AddBasis(mpk_decoder* d, const SectionView& s) {
  QuantizedBasis b;
  b.frame_count = d->header.frame_count;
  b.basis_count = d->K();
  std::string msg;
  int r = DecodeBasisPayload(s.payload, s.payload_size, &b, &msg, d->header.has_static_tables());
  if (r != MPK_OK) return Fail(d, r, msg);
  std::vector<float> mean, basis;
  DequantizeBasis(b, &mean, &basis);
  // q * step can exceed the float range for a hostile step: such a basis is invalid (A.5.3).
  for (float v : mean) {
    if (!std::isfinite(v)) return Fail(d, MPK_ERROR_CORRUPT, "BASIS: a mean value is not finite");
  }
  for (float v : basis) {
    if (!std::isfinite(v)) return Fail(d, MPK_ERROR_CORRUPT, "BASIS: a basis value is not finite");
  }
  d->qbasis = std::move(b);
  d->mean = std::move(mean);
  d->basis = std::move(basis);
  return MPK_OK;
}

mpk_result AddGrouping(mpk_decoder* d, const SectionView& s) {
  auto mesh = std::make_unique<DecimationMesh>(d->V(), d->indices.data(), d->indices.size() / 3);
  std::vector<LevelRecord> levels;
  std::string msg;
  const int r = DecodeGrouping(s.payload, s.payload_size, d->header.level_vertex_counts, mesh.get(), &levels, &msg);
  if (r != MPK_OK) return Fail(d, r, msg);
  d->coarse_order = TraverseCoarse(*mesh);
  d->mesh = std::move(mesh);
  d->levels = std::move(levels);
  return MPK_OK;
}

mpk_result AddCoarse(mpk_decoder* d, const SectionView& s) {
  const uint32_t K = d->K();
  std::vector<int32_t> q(size_t(d->V()) * K, 0), res(size_t(d->V()) * K, 0);
  auto model = std::make_unique<CoefficientModel>(CoefficientClasses(d->qbasis.steps));
  std::string msg;
  const int r = DecodeCoarse(s.payload, s.payload_size, d->header.has_static_tables(), d->coarse_order, K, model.get(),
                             q.data(), res.data(), &msg);
  if (r != MPK_OK) return Fail(d, r, msg);
  d->model = std::move(model);
  d->q = std::move(q);
  d->unrefined_from = d->header.level_count;
  d->residual = std::move(res);
  d->refined = 0;
  return MPK_OK;
}

mpk_result AddLevel(mpk_decoder* d, const SectionView& s) {
  const uint32_t step = d->header.level_count - d->refined;
  if (s.index != step) {
    return Fail(d, MPK_ERROR_ORDER,
                "LEVEL: section refines level " + std::to_string(s.index) + ", expected level " + std::to_string(step));
  }
  // The model carries over from the previous section; a failed section must not change it.
  auto model = std::make_unique<CoefficientModel>(*d->model);
  std::string msg;
  const int r = DecodeLevel(s.payload, s.payload_size, d->header.has_static_tables(), step, d->levels[step - 1], *d->mesh,
                            d->V(), d->K(), model.get(), d->q.data(), d->residual.data(), &msg);
  if (r != MPK_OK) return Fail(d, r, msg);
  d->model = std::move(model);
  d->unrefined_from = step - 1;
  d->refined++;
  return MPK_OK;
}

// mpk_decoder_create with the cause of a failure in *message (the C function has no place
// for it; the container path reports it).
template <bool kSay>
mpk_result CreateDecoder(const void* header, size_t header_size, const uint32_t* triangles, size_t index_count,
                         mpk_decoder** out, std::string* message) {
  if (out == nullptr) return MPK_ERROR_ARGUMENT;
  *out = nullptr;
  if (header == nullptr || (triangles == nullptr && index_count != 0)) return MPK_ERROR_ARGUMENT;
  MPK_TRY {
    auto d = std::make_unique<mpk_decoder>();
    std::string why;
    int r = ReadHeaderSection(static_cast<const uint8_t*>(header), header_size, &d->header, &why);
    if (r != MPK_OK) Say<kSay>(message, [&] { return why; });
    if (r != MPK_OK) return mpk_result(r);
    // Every vertex could belong to a triangle (spec A.9): ties V to the bytes given.
    if (uint64_t(d->header.vertex_count) > 3ull * d->header.triangle_count + 3) {
      Say<kSay>(message, [&] { return std::string("HEADER: " + std::to_string(d->header.vertex_count) + " vertices, more than " +
                 std::to_string(d->header.triangle_count) + " triangles can reference (spec A.9)"); });
      return MPK_ERROR_TOPOLOGY;
    }
    if (d->header.has_connectivity()) {
      // The triangles come from the CONNECTIVITY section (spec A.15); a carrier's list
      // would be a second, possibly different, truth.
      if (index_count != 0) {
        Say<kSay>(message, [&] { return std::string("HEADER: the stream carries its triangles (CONNECTIVITY), yet a triangle list was given"); });
        return MPK_ERROR_ARGUMENT;
      }
      *out = d.release();
      return MPK_OK;
    }
    if (index_count % 3 != 0 || index_count / 3 != d->header.triangle_count) {
      Say<kSay>(message, [&] { return std::string("triangles: " + std::to_string(index_count) + " indices for the HEADER's " +
                 std::to_string(d->header.triangle_count) + " triangles"); });
      return MPK_ERROR_TOPOLOGY;
    }
    for (size_t i = 0; i < index_count; ++i) {
      if (triangles[i] >= d->header.vertex_count) {
        Say<kSay>(message, [&] { return std::string("triangles: index " + std::to_string(i) + " is " + std::to_string(triangles[i]) + ", not below the " +
                   std::to_string(d->header.vertex_count) + " vertices"); });
        return MPK_ERROR_TOPOLOGY;
      }
    }
    d->indices.assign(triangles, triangles + index_count);
    *out = d.release();
    return MPK_OK;
  } MPK_CATCH_BAD_ALLOC {
    Say<kSay>(message, [&] { return std::string("out of memory"); });
    return MPK_ERROR_MEMORY;
  }
}

// The section a stream has at position i (0: HEADER), for messages: "LEVEL 2".
std::string SectionName(const StreamHeader& h, uint32_t i) {
  if (i == 0) return "HEADER";
  if (h.has_connectivity()) {
    if (i == 1) return "CONNECTIVITY";
    --i;
  }
  static const char* const kNames[] = {"HEADER", "BASIS", "GROUPING", "COARSE"};
  if (i < 4) return kNames[i];
  return "LEVEL " + std::to_string(h.level_count - (i - 4));
}

// mpk_decode_container, with the failing section and its cause in *message.
template <bool kSay>
mpk_result DecodeContainerBytes(const uint8_t* data, size_t size, mpk_decoder** out, std::string* message) {
  if (out == nullptr) return MPK_ERROR_ARGUMENT;
  *out = nullptr;
  if (data == nullptr) {
    Say<kSay>(message, [&] { return std::string("container: no data"); });
    return MPK_ERROR_ARGUMENT;
  }
  ContainerView c;
  if (const int e = ParseContainer<kSay>(data, size, &c, message)) return mpk_result(e);
  MPK_TRY {
    std::vector<uint32_t> indices(c.index_count());
    for (size_t i = 0; i < indices.size(); ++i) indices[i] = ContainerIndex(c, i);
    const std::vector<uint32_t>& sizes = c.section_sizes;
    const uint8_t* p = c.sections;
    {
      // A.10-8: the container version and the HEADER's connectivity flag agree.
      StreamHeader h;
      std::string msg;
      int hr = ReadHeaderSection(p, sizes[0], &h, &msg);
      if (hr != MPK_OK) {
        Say<kSay>(message, [&] { return std::string("section 0 (HEADER): " + msg); });
        return mpk_result(hr);
      }
      if (h.has_connectivity() != (c.version == 2)) {
        Say<kSay>(message, [&] { return std::string("container: version " + std::to_string(c.version) + (h.has_connectivity() ? " with" : " without") +
                   " a CONNECTIVITY flag in the HEADER (spec A.10)"); });
        return MPK_ERROR_CORRUPT;
      }
      if (c.version == 2 && h.triangle_count != c.triangle_count) {
        Say<kSay>(message, [&] { return std::string("container: " + std::to_string(c.triangle_count) + " triangles, the HEADER declares " +
                   std::to_string(h.triangle_count)); });
        return MPK_ERROR_CORRUPT;
      }
    }
    mpk_decoder* d = nullptr;
    std::string msg;
    mpk_result r = CreateDecoder<kSay>(p, sizes[0], indices.data(), indices.size(), &d, &msg);
    if (r != MPK_OK) {
      Say<kSay>(message, [&] { return std::string("section 0 (HEADER): " + msg); });
      return r;
    }
    std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
    if (d->header.vertex_count != c.vertex_count) {
      Say<kSay>(message, [&] { return std::string("container: " + std::to_string(c.vertex_count) + " vertices, the HEADER declares " +
                 std::to_string(d->header.vertex_count)); });
      return MPK_ERROR_CORRUPT;
    }
    p += sizes[0];
    for (uint32_t i = 1; i < sizes.size(); ++i) {
      r = mpk_decoder_add_section(d, p, sizes[i]);
      if (r != MPK_OK) {
        // The section's own message starts with its name when its codec failed; the prefix
        // says where it is in the file either way.
        Say<kSay>(message, [&] {
          const std::string name = SectionName(d->header, i);
          std::string detail = d->message;
          if (detail.compare(0, name.size() + 2, name + ": ") == 0) detail.erase(0, name.size() + 2);
          return "section " + std::to_string(i) + " (" + name + "): " + (detail.empty() ? mpk_result_string(r) : detail);
        });
        return r;
      }
      p += sizes[i];
    }
    if (d->sections_done != d->header.section_count()) {
      Say<kSay>(message, [&] { return std::string("container: " + std::to_string(sizes.size()) + " sections, the HEADER declares " +
                 std::to_string(d->header.section_count())); });
      return MPK_ERROR_TRUNCATED;
    }
    *out = guard.release();
    return MPK_OK;
  } MPK_CATCH_BAD_ALLOC {
    Say<kSay>(message, [&] { return std::string("out of memory"); });
    return MPK_ERROR_MEMORY;
  }
}

}  // namespace

extern "C" {

const char* mpk_result_string(mpk_result r) {
  switch (r) {
    case MPK_OK: return "ok";
    case MPK_ERROR_ARGUMENT: return "invalid argument";
    case MPK_ERROR_TRUNCATED: return "stream truncated";
    case MPK_ERROR_MAGIC: return "not a morphpack stream";
    case MPK_ERROR_VERSION: return "unsupported bitstream version";
    case MPK_ERROR_CHECKSUM: return "section checksum mismatch";
    case MPK_ERROR_CORRUPT: return "corrupt stream";
    case MPK_ERROR_TOPOLOGY: return "triangles or level grouping inconsistent with the stream";
    case MPK_ERROR_LIMIT: return "declared size above the decoder limits";
    case MPK_ERROR_TRAILING: return "trailing bytes after a section's data";
    case MPK_ERROR_ORDER: return "section out of order";
    case MPK_ERROR_MEMORY: return "out of memory";
  }
  return "unknown result code";
}

const char* mpk_result_name(mpk_result r) {
  switch (r) {
    case MPK_OK: return "MPK_OK";
    case MPK_ERROR_ARGUMENT: return "MPK_ERROR_ARGUMENT";
    case MPK_ERROR_TRUNCATED: return "MPK_ERROR_TRUNCATED";
    case MPK_ERROR_MAGIC: return "MPK_ERROR_MAGIC";
    case MPK_ERROR_VERSION: return "MPK_ERROR_VERSION";
    case MPK_ERROR_CHECKSUM: return "MPK_ERROR_CHECKSUM";
    case MPK_ERROR_CORRUPT: return "MPK_ERROR_CORRUPT";
    case MPK_ERROR_TOPOLOGY: return "MPK_ERROR_TOPOLOGY";
    case MPK_ERROR_LIMIT: return "MPK_ERROR_LIMIT";
    case MPK_ERROR_TRAILING: return "MPK_ERROR_TRAILING";
    case MPK_ERROR_ORDER: return "MPK_ERROR_ORDER";
    case MPK_ERROR_MEMORY: return "MPK_ERROR_MEMORY";
  }
  return "MPK_ERROR_UNKNOWN";
}

mpk_result mpk_read_header(const void* header, size_t size, mpk_info* info) {
  if (header == nullptr || info == nullptr) return MPK_ERROR_ARGUMENT;
  StreamHeader h;
  std::string msg;
  int r = ReadHeaderSection(static_cast<const uint8_t*>(header), size, &h, &msg);
  if (r != MPK_OK) return mpk_result(r);
  info->version_major = h.version_major;
  info->version_minor = h.version_minor;
  info->vertex_count = h.vertex_count;
  info->triangle_count = h.triangle_count;
  info->frame_count = h.frame_count;
  info->basis_count = h.basis_count;
  info->level_count = h.level_count;
  info->coefficient_step = h.step;
  info->has_connectivity = h.has_connectivity() ? 1u : 0u;
  info->has_static_tables = h.has_static_tables() ? 1u : 0u;
  return MPK_OK;
}

mpk_result mpk_decoder_create(const void* header, size_t header_size, const uint32_t* triangles,
                              size_t index_count, mpk_decoder** out) {
  std::string msg;
  return CreateDecoder<false>(header, header_size, triangles, index_count, out, &msg);
}

mpk_result mpk_decoder_add_section(mpk_decoder* d, const void* data, size_t size) {
  if (d == nullptr || (data == nullptr && size != 0)) return MPK_ERROR_ARGUMENT;
  d->message.clear();
  MPK_TRY {
    SectionView s;
    std::string msg;
    int r = ParseSection(static_cast<const uint8_t*>(data), size, &s, &msg);
    if (r != MPK_OK) return Fail(d, r, msg);
    const uint32_t total = d->header.section_count();
    if (d->sections_done >= total) return Fail(d, MPK_ERROR_ORDER, "all sections were already added");
    static const uint8_t kExpected[] = {kSectionHeader, kSectionBasis, kSectionGrouping, kSectionCoarse};
    const bool connectivity_next = d->header.has_connectivity() && d->sections_done == 1;
    const uint32_t logical = d->Logical();
    uint8_t expected = connectivity_next ? uint8_t(kSectionConnectivity)
                                         : (logical < 4 ? kExpected[logical] : uint8_t(kSectionLevel));
    if (s.type != expected) {
      return Fail(d, MPK_ERROR_ORDER,
                  "section of type " + std::to_string(s.type) + " where type " + std::to_string(expected) + " was expected");
    }
    if (s.type != kSectionLevel && s.index != 0) return Fail(d, MPK_ERROR_CORRUPT, "non-zero index on a non-LEVEL section");
    mpk_result res = MPK_OK;
    switch (s.type) {
      case kSectionConnectivity: res = AddConnectivity(d, s); break;
      case kSectionBasis: res = AddBasis(d, s); break;
      case kSectionGrouping: res = AddGrouping(d, s); break;
      case kSectionCoarse: res = AddCoarse(d, s); break;
      default: res = AddLevel(d, s); break;
    }
    if (res == MPK_OK) {
      d->sections_done++;
      d->blend_valid = false;
    }
    return res;
  } MPK_CATCH_BAD_ALLOC {
    return Fail(d, MPK_ERROR_MEMORY, "out of memory");
  }
}

mpk_result mpk_decoder_get_info(const mpk_decoder* d, mpk_info* info) {
  if (d == nullptr || info == nullptr) return MPK_ERROR_ARGUMENT;
  const StreamHeader& h = d->header;
  *info = mpk_info{h.version_major, h.version_minor, h.vertex_count, h.triangle_count,
                   h.frame_count,   h.basis_count,   h.level_count,  h.step, h.has_connectivity() ? 1u : 0u,
                   h.has_static_tables() ? 1u : 0u};
  return MPK_OK;
}

const char* mpk_decoder_last_message(const mpk_decoder* d) { return d ? d->message.c_str() : ""; }
uint32_t mpk_decoder_sections_done(const mpk_decoder* d) { return d ? d->sections_done : 0; }
uint32_t mpk_decoder_levels_refined(const mpk_decoder* d) { return d ? d->refined : 0; }

mpk_result mpk_decoder_get_basis(const mpk_decoder* d, float* mean, float* basis) {
  if (d == nullptr) return MPK_ERROR_ARGUMENT;
  if (!d->BasisDone()) return MPK_ERROR_ORDER;
  if (mean) std::memcpy(mean, d->mean.data(), d->mean.size() * sizeof(float));
  if (basis) std::memcpy(basis, d->basis.data(), d->basis.size() * sizeof(float));
  return MPK_OK;
}

mpk_result mpk_decoder_get_coefficients(const mpk_decoder* d, float* dst, size_t stride) {
  if (d == nullptr) return MPK_ERROR_ARGUMENT;
  if (!d->CoarseDone()) return MPK_ERROR_ORDER;
  if (mpk_result m = Materialize(d)) return m;
  const uint32_t K = d->K();
  if (dst == nullptr || stride < K) return MPK_ERROR_ARGUMENT;
  const float step = d->header.step;
  for (uint32_t v = 0; v < d->V(); ++v) {
    const int32_t* q = d->q.data() + size_t(v) * K;
    for (uint32_t k = 0; k < K; ++k) dst[size_t(v) * stride + k] = float(q[k]) * step;
  }
  return MPK_OK;
}

mpk_result mpk_decoder_get_quantized(const mpk_decoder* d, int32_t* dst, size_t count) {
  if (d == nullptr) return MPK_ERROR_ARGUMENT;
  if (!d->CoarseDone()) return MPK_ERROR_ORDER;
  if (mpk_result m = Materialize(d)) return m;
  if (dst == nullptr || count < d->q.size()) return MPK_ERROR_ARGUMENT;
  std::memcpy(dst, d->q.data(), d->q.size() * sizeof(int32_t));
  return MPK_OK;
}

mpk_result mpk_decoder_get_positions(const mpk_decoder* d, uint32_t frame, float* dst, size_t stride) {
  if (d == nullptr) return MPK_ERROR_ARGUMENT;
  if (!d->CoarseDone()) return MPK_ERROR_ORDER;
  if (mpk_result m = Materialize(d)) return m;
  if (dst == nullptr || stride < 3 || frame >= d->header.frame_count) return MPK_ERROR_ARGUMENT;
  const uint32_t K = d->K(), F = d->header.frame_count;
  const uint32_t V = d->V();
  MPK_TRY {
    if (!d->blend_valid) {
      d->blend_cache.resize(size_t(K) * V);
      for (uint32_t v = 0; v < V; ++v) {
        const int32_t* q = d->q.data() + size_t(v) * K;
        for (uint32_t k = 0; k < K; ++k) d->blend_cache[size_t(k) * V + v] = float(q[k]);
      }
      d->blend_valid = true;
    }
    std::vector<float> xyz(size_t(V) * 3);
    float* x = xyz.data();
    float* y = x + V;
    float* z = y + V;
    EvaluateFrame(d->mean.data(), d->basis.data(), d->header.step, d->blend_cache.data(), K, V, F, frame, x, y, z);
    for (uint32_t v = 0; v < V; ++v) {
      float* o = dst + size_t(v) * stride;
      o[0] = x[v];
      o[1] = y[v];
      o[2] = z[v];
    }
  } MPK_CATCH_BAD_ALLOC {
    return MPK_ERROR_MEMORY;
  }
  return MPK_OK;
}

mpk_result mpk_decoder_get_triangles(const mpk_decoder* d, uint32_t* dst, size_t capacity, size_t* count) {
  if (d == nullptr) return MPK_ERROR_ARGUMENT;
  if (!d->CoarseDone()) return MPK_ERROR_ORDER;
  if (count == nullptr) return MPK_ERROR_ARGUMENT;
  MPK_TRY {
    std::vector<Triangle> tris = d->mesh->TrianglesAtStep(d->header.level_count - d->refined);
    *count = tris.size();
    if (dst == nullptr) return MPK_OK;
    if (capacity < tris.size()) return MPK_ERROR_ARGUMENT;
    for (size_t t = 0; t < tris.size(); ++t) {
      for (int i = 0; i < 3; ++i) dst[3 * t + size_t(i)] = tris[t][size_t(i)];
    }
    return MPK_OK;
  } MPK_CATCH_BAD_ALLOC {
    return MPK_ERROR_MEMORY;
  }
}

mpk_result mpk_decoder_get_indices(const mpk_decoder* d, uint32_t* dst, size_t capacity, size_t* count) {
  if (d == nullptr || count == nullptr) return MPK_ERROR_ARGUMENT;
  if (d->header.has_connectivity() && d->sections_done < 2) return MPK_ERROR_ORDER;
  *count = d->indices.size() / 3;
  if (dst == nullptr) return MPK_OK;
  if (capacity < *count) return MPK_ERROR_ARGUMENT;
  std::memcpy(dst, d->indices.data(), d->indices.size() * sizeof(uint32_t));
  return MPK_OK;
}

void mpk_decoder_destroy(mpk_decoder* d) { delete d; }

mpk_result mpk_decode_container(const void* data, size_t size, mpk_decoder** out) {
  std::string message;
  return DecodeContainerBytes<false>(static_cast<const uint8_t*>(data), size, out, &message);
}

mpk_result mpk_decode_container_message(const void* data, size_t size, mpk_decoder** out, char* message,
                                        size_t message_size) {
  std::string text;
  mpk_result r = MPK_ERROR_MEMORY;
  MPK_TRY {
    r = DecodeContainerBytes<true>(static_cast<const uint8_t*>(data), size, out, &text);
  } MPK_CATCH_BAD_ALLOC {
    text.clear();
  }
  if (message != nullptr && message_size > 0) {
    const size_t n = std::min(text.size(), message_size - 1);
    std::memcpy(message, text.data(), n);
    message[n] = '\0';
  }
  return r;
}

}  // extern "C"
