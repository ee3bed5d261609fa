#include "conformance/vectors.hpp"

#include <cmath>
#include <memory>

#include "morphpack/morphpack.h"

namespace morphpack {

uint64_t Fnv1a64(const std::vector<int32_t>& values) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (int32_t v : values) {
    uint32_t u = uint32_t(v);
    for (int i = 0; i < 4; ++i) {
      h ^= (u >> (8 * i)) & 0xFFu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}

namespace {
uint32_t ReadU32(const std::vector<uint8_t>& b, size_t at) {
  return uint32_t(b[at]) | (uint32_t(b[at + 1]) << 8) | (uint32_t(b[at + 2]) << 16) | (uint32_t(b[at + 3]) << 24);
}
}  // namespace

uint64_t Fnv1a64(const std::vector<uint32_t>& values) {
  std::vector<int32_t> same(values.size());
  for (size_t i = 0; i < values.size(); ++i) same[i] = int32_t(values[i]);  // same bytes
  return Fnv1a64(same);
}

Status ComputeExpectation(const std::vector<uint8_t>& container, VectorExpectation* out) {
  // Validate the whole container first; then replay it section by section.
  mpk_decoder* whole = nullptr;
  mpk_result r = mpk_decode_container(container.data(), container.size(), &whole);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, std::string("container: ") + mpk_result_string(r));
  mpk_info info;
  mpk_decoder_get_info(whole, &info);
  mpk_decoder_destroy(whole);
  // Version 2 containers (spec A.10) hold no triangle list: the stream's CONNECTIVITY
  // section carries it, and the hashes start after COARSE all the same.
  const uint32_t version = ReadU32(container, 4);
  const uint32_t T = ReadU32(container, 12), count = ReadU32(container, 16);
  const uint32_t coarse_at = version == 2 ? 4 : 3;
  size_t at = 20;
  std::vector<uint32_t> sizes(count);
  for (auto& s : sizes) {
    s = ReadU32(container, at);
    at += 4;
  }
  std::vector<uint32_t> indices(version == 2 ? 0 : size_t(T) * 3);
  for (auto& i : indices) {
    i = ReadU32(container, at);
    at += 4;
  }
  const uint8_t* p = container.data() + at;
  mpk_decoder* d = nullptr;
  r = mpk_decoder_create(p, sizes[0], indices.empty() ? nullptr : indices.data(), indices.size(), &d);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  p += sizes[0];
  out->vertex_count = info.vertex_count;
  out->frame_count = info.frame_count;
  out->basis_count = info.basis_count;
  out->level_count = info.level_count;
  out->prefix_hashes.clear();
  std::vector<int32_t> q(size_t(info.vertex_count) * info.basis_count);
  for (uint32_t i = 1; i < count; ++i) {
    r = mpk_decoder_add_section(d, p, sizes[i]);
    if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_decoder_last_message(d));
    p += sizes[i];
    if (i >= coarse_at) {  // after COARSE and after every LEVEL
      mpk_decoder_get_quantized(d, q.data(), q.size());
      out->prefix_hashes.push_back(Fnv1a64(q));
    }
  }
  out->quantized = q;
  size_t tri_count = 0;
  mpk_decoder_get_indices(d, nullptr, 0, &tri_count);
  out->triangles.resize(3 * tri_count);
  mpk_decoder_get_indices(d, out->triangles.data(), tri_count, &tri_count);
  out->positions.resize(size_t(info.vertex_count) * 6);
  mpk_decoder_get_positions(d, 0, out->positions.data(), 3);
  mpk_decoder_get_positions(d, info.frame_count - 1, out->positions.data() + size_t(info.vertex_count) * 3, 3);
  // Positions are float sums of K products: allow for a different summation order.
  double peak = 0;
  for (float v : out->positions) peak = std::max(peak, double(std::fabs(v)));
  out->position_tolerance = 1e-5 * std::max(peak, 1.0);
  return Status::Ok();
}

}  // namespace morphpack
