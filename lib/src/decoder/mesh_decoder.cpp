// DecodeContainer and DecodeSections (morphpack/decoder.hpp): the C API's decoder driven over
// a whole container or section list into a DynamicMesh.
#include <algorithm>
#include <memory>
#include <string>

#include "bitstream/container_decoder.h"
#include "morphpack/decoder.hpp"
#include "morphpack/morphpack.h"

namespace morphpack {

namespace {
Status FromDecoder(mpk_decoder* d, uint32_t V, uint32_t F, DynamicMesh* out) {
  out->vertex_count = V;
  out->frame_count = F;
  size_t count = 0;
  mpk_decoder_get_triangles(d, nullptr, 0, &count);
  out->triangles.resize(count * 3);
  mpk_result r = mpk_decoder_get_triangles(d, out->triangles.data(), count, &count);
  if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  out->positions.resize(size_t(V) * F * 3);
  for (uint32_t f = 0; f < F; ++f) {
    r = mpk_decoder_get_positions(d, f, out->frame(f), 3);
    if (r != MPK_OK) return Status::Error(StatusCode::kCorrupt, mpk_result_string(r));
  }
  return Status::Ok();
}

Status DecoderError(mpk_result r, const mpk_decoder* d, const std::string& where) {
  std::string detail = d ? mpk_decoder_last_message(d) : "";
  return Status::Error(StatusCode::kCorrupt, where + ": " + mpk_result_string(r) + (detail.empty() ? "" : " (" + detail + ")"));
}
}  // namespace

Status DecodeSections(const std::vector<EncodedSection>& sections, const std::vector<uint32_t>& triangles,
                      uint32_t vertex_count, DynamicMesh* out, int levels) {
  if (sections.empty()) return Status::Error(StatusCode::kInvalidArgument, "no sections");
  mpk_info info;
  mpk_result r = mpk_read_header(sections[0].bytes.data(), sections[0].bytes.size(), &info);
  if (r != MPK_OK) return DecoderError(r, nullptr, "header");
  if (info.vertex_count != vertex_count) {
    return Status::Error(StatusCode::kCorrupt, "header vertex count " + std::to_string(info.vertex_count) +
                                                   " differs from the mesh's " + std::to_string(vertex_count));
  }
  mpk_decoder* d = nullptr;
  const bool in_stream = sections.size() > 1 && sections[1].kind == SectionKind::kConnectivity;
  r = mpk_decoder_create(sections[0].bytes.data(), sections[0].bytes.size(), in_stream ? nullptr : triangles.data(),
                         in_stream ? 0 : triangles.size(), &d);
  if (r != MPK_OK) return DecoderError(r, nullptr, "header");
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  size_t wanted = levels < 0 ? sections.size() : std::min(sections.size(), size_t(4 + (in_stream ? 1 : 0) + levels));
  for (size_t i = 1; i < wanted; ++i) {
    r = mpk_decoder_add_section(d, sections[i].bytes.data(), sections[i].bytes.size());
    if (r != MPK_OK) return DecoderError(r, d, "section " + std::to_string(i));
  }
  return FromDecoder(d, info.vertex_count, info.frame_count, out);
}

Status DecodeContainer(const std::vector<uint8_t>& bytes, DynamicMesh* out, int levels) {
  // Validate the whole container with the C decoder first (the untrusted-input path), then
  // decode the requested prefix of its sections.
  mpk_decoder* d = nullptr;
  char message[512];
  mpk_result r = mpk_decode_container_message(bytes.data(), bytes.size(), &d, message, sizeof message);
  if (r != MPK_OK) {
    return Status::Error(StatusCode::kCorrupt, std::string("container: ") + mpk_result_string(r) +
                                                   (message[0] ? std::string(" (") + message + ")" : std::string()));
  }
  mpk_decoder_destroy(d);
  ContainerView c;
  std::string why;
  ParseContainer<false>(bytes.data(), bytes.size(), &c, &why);  // succeeded above
  std::vector<uint32_t> triangles(c.index_count());
  for (size_t i = 0; i < triangles.size(); ++i) triangles[i] = ContainerIndex(c, i);
  std::vector<EncodedSection> sections(c.section_sizes.size());
  const uint8_t* p = c.sections;
  for (size_t i = 0; i < sections.size(); ++i) {
    sections[i].kind = SectionKind(p[0]);
    sections[i].bytes.assign(p, p + c.section_sizes[i]);
    p += c.section_sizes[i];
  }
  return DecodeSections(sections, triangles, c.vertex_count, out, levels);
}

}  // namespace morphpack
