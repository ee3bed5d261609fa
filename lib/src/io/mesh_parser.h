// OBJ and OFF parsing for the frame-sequence reader (frame_sequence.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "morphpack/types.hpp"

namespace morphpack {
namespace io_detail {

struct ParsedMesh {
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  std::vector<uint32_t> triangle_lines;  // source line of each triangle, for error messages
};

// "PATH:LINE: what" as a kParseError.
Status ParseError(const std::string& path, size_t line, const std::string& what);
std::string ToLower(std::string s);
// ".obj" for "a/B.OBJ".
std::string LowerExtension(const std::string& path);
bool IsMeshExtension(const std::string& ext);
// Reads one .obj or .off file into *m (buffer: the file's text, kept for reuse).
Status ReadParsed(const std::string& path, ParsedMesh* m, std::string* buffer);

}  // namespace io_detail
}  // namespace morphpack
