// The C API of the WebAssembly build of the encoder (scripts/build-wasm-encoder.sh); not part of
// the native library. A flat interface over morphpack::Encode (lib/include/morphpack/encoder.hpp)
// for js/gltf-transform/encoder.js: plain numbers and pointers into the module's memory, no C++
// types across the boundary.
//
//   mpk_encoder_result* r = mpk_encode(positions, V, F, triangles, T, options, weights);
//   if (mpk_encode_status(r) != 0) { message = mpk_encode_message(r); }
//   sections: mpk_encode_section_count/kind/level/data/size
//   statistics: mpk_encode_stats (doubles, see kStat*)
//   mpk_encode_vertex_order / mpk_encode_triangles (with their counts)
//   mpk_encode_free(r);
//
// positions are frame-major (positions[(f * V + v) * 3 + axis], morphpack::DynamicMesh). The
// options are an array of doubles so that adding one does not change the signature; the order
// is kOpt* below and js/gltf-transform/encoder.js writes the same order.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "morphpack/encoder.hpp"

namespace {

enum Option {
  kOptRateControl = 0,  // 0 target KG, 1 max error, 2 fixed (EncoderOptions::RateControl)
  kOptTargetKG,
  kOptMaxError,
  kOptBasisCount,
  kOptStep,
  kOptMaxLevels,        // -1 automatic, 0 none, N at most N
  kOptStaticTables,     // 0 / 1 (--fast-decode)
  kOptConnectivity,     // 0 / 1: the triangles in the stream (spec A.15)
  kOptContainerBytesPerBasis,
  kOptionCount
};

enum Stat {
  kStatBasisCount = 0,
  kStatLevelCount,
  kStatStep,
  kStatKG,
  kStatMaxError,
  kStatBBoxDiagonal,
  kStatEncodeSeconds,
  kStatTotalBytes,
  kStatCount
};

}  // namespace

struct mpk_encoder_result {
  int status = 0;  // morphpack::StatusCode
  std::string message;
  morphpack::EncodeResult result;
  double stats[kStatCount] = {};
};

extern "C" {

__attribute__((export_name("mpk_encode_option_count"))) int mpk_encode_option_count() { return kOptionCount; }

// Never returns null (an allocation failure traps, lib/wasm/allocation.cpp): failures are in
// the result's status and message.
__attribute__((export_name("mpk_encode")))
mpk_encoder_result* mpk_encode(const float* positions, uint32_t vertex_count, uint32_t frame_count,
                               const uint32_t* triangles, uint32_t index_count, const double* options,
                               const double* vertex_weights) {
  auto* r = new mpk_encoder_result();
  if (positions == nullptr || options == nullptr || (index_count > 0 && triangles == nullptr)) {
    r->status = int(morphpack::StatusCode::kInvalidArgument);
    r->message = "mpk_encode: null positions, triangles or options";
    return r;
  }
  morphpack::DynamicMesh mesh;
  mesh.vertex_count = vertex_count;
  mesh.frame_count = frame_count;
  mesh.positions.assign(positions, positions + size_t(vertex_count) * frame_count * 3);
  mesh.triangles.assign(triangles, triangles + index_count);

  morphpack::EncoderOptions o;
  const int rc = int(options[kOptRateControl]);
  o.rate_control = rc == 1   ? morphpack::EncoderOptions::RateControl::kMaxError
                   : rc == 2 ? morphpack::EncoderOptions::RateControl::kFixed
                             : morphpack::EncoderOptions::RateControl::kTargetKG;
  o.target_kg = options[kOptTargetKG];
  o.max_error = options[kOptMaxError];
  o.basis_count = uint32_t(options[kOptBasisCount]);
  o.step = options[kOptStep];
  o.max_levels = int(options[kOptMaxLevels]);
  o.static_tables = options[kOptStaticTables] != 0;
  o.connectivity_in_stream = options[kOptConnectivity] != 0;
  o.container_bytes_per_basis = options[kOptContainerBytesPerBasis];
  if (vertex_weights != nullptr) o.vertex_weights.assign(vertex_weights, vertex_weights + vertex_count);

  const morphpack::Status s = morphpack::Encode(mesh, o, &r->result);
  r->status = int(s.code);
  r->message = s.message;
  const morphpack::EncodeStats& st = r->result.stats;
  r->stats[kStatBasisCount] = st.basis_count;
  r->stats[kStatLevelCount] = st.level_count;
  r->stats[kStatStep] = st.step;
  r->stats[kStatKG] = st.kg_error;
  r->stats[kStatMaxError] = st.max_error;
  r->stats[kStatBBoxDiagonal] = st.bbox_diagonal;
  r->stats[kStatEncodeSeconds] = st.encode_seconds;
  r->stats[kStatTotalBytes] = double(st.total_bytes());
  return r;
}

__attribute__((export_name("mpk_encode_status"))) int mpk_encode_status(const mpk_encoder_result* r) { return r->status; }
__attribute__((export_name("mpk_encode_message"))) const char* mpk_encode_message(const mpk_encoder_result* r) {
  return r->message.c_str();
}
__attribute__((export_name("mpk_encode_section_count"))) uint32_t mpk_encode_section_count(const mpk_encoder_result* r) {
  return uint32_t(r->result.sections.size());
}
// SectionKind: 1 HEADER, 2 BASIS, 3 GROUPING, 4 COARSE, 5 LEVEL, 6 CONNECTIVITY; 0 out of range.
__attribute__((export_name("mpk_encode_section_kind"))) int mpk_encode_section_kind(const mpk_encoder_result* r, uint32_t i) {
  return i < r->result.sections.size() ? int(r->result.sections[i].kind) : 0;
}
__attribute__((export_name("mpk_encode_section_level"))) uint32_t mpk_encode_section_level(const mpk_encoder_result* r, uint32_t i) {
  return i < r->result.sections.size() ? r->result.sections[i].level : 0;
}
__attribute__((export_name("mpk_encode_section_data"))) const uint8_t* mpk_encode_section_data(const mpk_encoder_result* r, uint32_t i) {
  return i < r->result.sections.size() ? r->result.sections[i].bytes.data() : nullptr;
}
__attribute__((export_name("mpk_encode_section_size"))) uint32_t mpk_encode_section_size(const mpk_encoder_result* r, uint32_t i) {
  return i < r->result.sections.size() ? uint32_t(r->result.sections[i].bytes.size()) : 0;
}
__attribute__((export_name("mpk_encode_stats"))) const double* mpk_encode_stats(const mpk_encoder_result* r) { return r->stats; }
__attribute__((export_name("mpk_encode_stat_count"))) int mpk_encode_stat_count() { return kStatCount; }
// With the triangles in the stream: vertex_order[v] is the stream index of input vertex v
// (empty otherwise, the identity).
__attribute__((export_name("mpk_encode_vertex_order"))) const uint32_t* mpk_encode_vertex_order(const mpk_encoder_result* r) {
  return r->result.vertex_order.data();
}
__attribute__((export_name("mpk_encode_vertex_order_size"))) uint32_t mpk_encode_vertex_order_size(const mpk_encoder_result* r) {
  return uint32_t(r->result.vertex_order.size());
}
// The triangle list the decoder produces (the stream's numbering with the triangles in the
// stream; the input's otherwise).
__attribute__((export_name("mpk_encode_triangles"))) const uint32_t* mpk_encode_triangles(const mpk_encoder_result* r) {
  return r->result.triangles.data();
}
__attribute__((export_name("mpk_encode_triangles_size"))) uint32_t mpk_encode_triangles_size(const mpk_encoder_result* r) {
  return uint32_t(r->result.triangles.size());
}
__attribute__((export_name("mpk_encode_free"))) void mpk_encode_free(mpk_encoder_result* r) { delete r; }

}  // extern "C"
