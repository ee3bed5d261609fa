// The standalone container (.mpk, spec A.10), encoder half: what container_decoder.h reads.
#include <string>

#include "bitstream/container_decoder.h"
#include "bitstream/section_encoder.h"
#include "morphpack/encoder.hpp"

namespace morphpack {

std::vector<uint8_t> PackContainer(const DynamicMesh& mesh, const EncodeResult& result) {
  const bool in_stream = result.sections.size() > 1 && result.sections[1].kind == SectionKind::kConnectivity;
  ByteWriter w;
  for (uint8_t c : kContainerMagic) w.U8(c);
  w.U32(in_stream ? 2 : 1);
  w.U32(mesh.vertex_count);
  w.U32(mesh.triangle_count());
  w.U32(uint32_t(result.sections.size()));
  for (const auto& s : result.sections) w.U32(uint32_t(s.bytes.size()));
  if (!in_stream) {
    for (uint32_t i : result.triangles.empty() ? mesh.triangles : result.triangles) w.U32(i);
  }
  for (const auto& s : result.sections) w.Append(s.bytes);
  return std::move(w.bytes);
}

}  // namespace morphpack
