#include "bitstream/container_decoder.h"

#include <cstring>

#include "bitstream/format.h"
#include "bitstream/section_decoder.h"
#include "morphpack/morphpack.h"

namespace morphpack {

int ParseContainer(const uint8_t* data, size_t size, ContainerView* out, std::string* message) {
  ByteReader in(data, size);
  uint8_t magic[4];
  for (auto& b : magic) {
    if (!in.U8(&b)) {
      *message = "container: shorter than its magic";
      return MPK_ERROR_TRUNCATED;
    }
  }
  if (std::memcmp(magic, kContainerMagic, 4) != 0) {
    *message = "container: magic is not 'MPKC'";
    return MPK_ERROR_MAGIC;
  }
  uint32_t version, vertex_count, triangle_count, section_count;
  if (!in.U32(&version) || !in.U32(&vertex_count) || !in.U32(&triangle_count) || !in.U32(&section_count)) {
    *message = "container: truncated in its fixed fields";
    return MPK_ERROR_TRUNCATED;
  }
  // Version 1 stores the triangle list; version 2 (spec A.10) leaves it to the stream's
  // CONNECTIVITY section.
  if (version != 1 && version != 2) {
    *message = "container: version " + std::to_string(version) + " (1 or 2 expected)";
    return MPK_ERROR_VERSION;
  }
  const uint32_t extra = version == 2 ? 1 : 0;
  if (section_count < 4 + extra || section_count > 4 + extra + kMaxLevels || triangle_count > kMaxTriangles) {
    *message = "container: " + std::to_string(section_count) + " sections or " + std::to_string(triangle_count) +
               " triangles, beyond the limits of spec A.9";
    return MPK_ERROR_LIMIT;
  }
  const uint64_t index_bytes = version == 1 ? uint64_t(triangle_count) * 12 : 0;
  std::vector<uint32_t> sizes(section_count);
  uint64_t total = 0;
  for (auto& s : sizes) {
    if (!in.U32(&s)) {
      *message = "container: truncated in its section sizes";
      return MPK_ERROR_TRUNCATED;
    }
    total += s;
  }
  // Declared sizes against the bytes present, before any allocation.
  if (index_bytes + total > in.Remaining()) {
    *message = "container: declares " + std::to_string(index_bytes + total) + " bytes of triangles and sections, " +
               std::to_string(in.Remaining()) + " present";
    return MPK_ERROR_TRUNCATED;
  }
  if (index_bytes + total < in.Remaining()) {
    *message = "container: " + std::to_string(in.Remaining() - index_bytes - total) + " bytes after the last section";
    return MPK_ERROR_TRAILING;
  }
  out->version = version;
  out->vertex_count = vertex_count;
  out->triangle_count = triangle_count;
  out->section_sizes = std::move(sizes);
  out->indices = in.Current();
  out->sections = in.Current() + index_bytes;
  return MPK_OK;
}

}  // namespace morphpack
