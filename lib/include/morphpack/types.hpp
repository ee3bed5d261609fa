// Shared C++ types of the morphpack library: a dynamic mesh and a status that keeps its cause.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace morphpack {

// A dynamic mesh: one connectivity, F frames of V positions.
struct DynamicMesh {
  uint32_t vertex_count = 0;
  uint32_t frame_count = 0;
  std::vector<uint32_t> triangles;  // 3 indices per triangle, counter-clockwise
  std::vector<float> positions;     // frame-major: positions[(f * V + v) * 3 + axis]

  uint32_t triangle_count() const { return static_cast<uint32_t>(triangles.size() / 3); }
  const float* frame(uint32_t f) const { return positions.data() + size_t(f) * vertex_count * 3; }
  float* frame(uint32_t f) { return positions.data() + size_t(f) * vertex_count * 3; }
};

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // the caller's options or data are not usable
  kIoError,          // a file could not be read or written
  kParseError,       // a file's content is malformed (message names file and line)
  kUnsupported,      // valid input the codec cannot handle (message says what)
  kCorrupt,          // a stream that fails a decoder check
  kInternal,
};

// A result with a message that names where the problem is ("frames/12.obj:88: face has 5
// vertices"). Errors keep their cause: wrap with context rather than replace.
struct Status {
  StatusCode code = StatusCode::kOk;
  std::string message;

  static Status Ok() { return {}; }
  static Status Error(StatusCode c, std::string m) { return {c, std::move(m)}; }
  bool ok() const { return code == StatusCode::kOk; }
  // "context: message", keeping the code.
  Status Wrap(const std::string& context) const {
    return ok() ? *this : Status{code, context + ": " + message};
  }
};

}  // namespace morphpack
