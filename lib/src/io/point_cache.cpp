// Point caches: PC2 (Blender, 3ds Max) and MDD (LightWave, Blender, Houdini), the per-vertex
// position caches DCC tools export beside a rest mesh. The layouts (public formats):
//
//   PC2, little-endian:  char[12] "POINTCACHE2\0" | int32 version (1) | int32 points |
//                        float32 start frame | float32 sample rate | int32 samples |
//                        samples x points x float32[3]
//   MDD, big-endian:     int32 frames | int32 points | float32 time[frames] (seconds) |
//                        frames x points x float32[3]
//
// Both are read with the size of the file known first: a header whose counts do not add up to
// the file's size exactly is refused before anything is allocated, so a lying header cannot
// make the reader allocate more than the file holds.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "morphpack/io.hpp"

namespace morphpack {
namespace {

namespace fs = std::filesystem;

std::string Lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

enum class CacheKind { kNone, kPc2, kMdd };

CacheKind KindOf(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".pc2") return CacheKind::kPc2;
  if (ext == ".mdd") return CacheKind::kMdd;
  return CacheKind::kNone;
}

uint32_t Le32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint32_t Be32(const unsigned char* p) {
  return uint32_t(p[3]) | uint32_t(p[2]) << 8 | uint32_t(p[1]) << 16 | uint32_t(p[0]) << 24;
}
float Bits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t Bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
void PutLe32(std::string* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(char(v >> (8 * i)));
}
void PutBe32(std::string* out, uint32_t v) {
  for (int i = 3; i >= 0; --i) out->push_back(char(v >> (8 * i)));
}

Status Parse(const std::string& path, StatusCode code, const std::string& what) {
  return Status::Error(code, path + ": " + what);
}

// Reads exactly `size` bytes (the file's size, already checked against the header).
Status ReadBytes(const std::string& path, uint64_t offset, uint64_t size, std::vector<unsigned char>* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Parse(path, StatusCode::kIoError, "cannot open");
  f.seekg(std::streamoff(offset));
  out->resize(size_t(size));
  if (size && !f.read(reinterpret_cast<char*>(out->data()), std::streamsize(size)))
    return Parse(path, StatusCode::kIoError, "read error");
  return Status::Ok();
}

// Header fields and the layout of the point data, from the first bytes and the file size.
struct Layout {
  uint32_t points = 0, frames = 0;
  uint64_t data_offset = 0;
  bool big_endian = false;
  double fps = 0;
  double start = 0;
};

Status ReadLayout(const std::string& path, CacheKind kind, uint64_t file_size, Layout* l) {
  std::vector<unsigned char> head;
  if (kind == CacheKind::kPc2) {
    if (file_size < 32) return Parse(path, StatusCode::kParseError, "PC2 header: the file has " + std::to_string(file_size) + " bytes, the header needs 32");
    Status s = ReadBytes(path, 0, 32, &head);
    if (!s.ok()) return s;
    if (std::memcmp(head.data(), "POINTCACHE2\0", 12) != 0)
      return Parse(path, StatusCode::kParseError, "PC2 header: signature is not \"POINTCACHE2\"");
    const uint32_t version = Le32(&head[12]);
    if (version != 1) return Parse(path, StatusCode::kUnsupported, "PC2 header: fileVersion " + std::to_string(int32_t(version)) + " (only 1 is defined)");
    l->points = Le32(&head[16]);
    l->start = Bits(Le32(&head[20]));
    const float rate = Bits(Le32(&head[24]));
    l->frames = Le32(&head[28]);
    if (int32_t(l->points) <= 0) return Parse(path, StatusCode::kParseError, "PC2 header: numPoints " + std::to_string(int32_t(l->points)) + " (must be >= 1)");
    if (int32_t(l->frames) <= 0) return Parse(path, StatusCode::kParseError, "PC2 header: numSamples " + std::to_string(int32_t(l->frames)) + " (must be >= 1)");
    if (!std::isfinite(rate) || !(rate > 0)) return Parse(path, StatusCode::kParseError, "PC2 header: sampleRate is not a positive number");
    if (!std::isfinite(l->start)) return Parse(path, StatusCode::kParseError, "PC2 header: startFrame is not finite");
    l->data_offset = 32;
  } else {
    if (file_size < 8) return Parse(path, StatusCode::kParseError, "MDD header: the file has " + std::to_string(file_size) + " bytes, the header needs 8");
    Status s = ReadBytes(path, 0, 8, &head);
    if (!s.ok()) return s;
    l->big_endian = true;
    l->frames = Be32(&head[0]);
    l->points = Be32(&head[4]);
    if (int32_t(l->frames) <= 0) return Parse(path, StatusCode::kParseError, "MDD header: frame count " + std::to_string(int32_t(l->frames)) + " (must be >= 1)");
    if (int32_t(l->points) <= 0) return Parse(path, StatusCode::kParseError, "MDD header: point count " + std::to_string(int32_t(l->points)) + " (must be >= 1)");
    l->data_offset = 8 + uint64_t(l->frames) * 4;
  }
  // Both counts are below 2^31, so the product fits in 64 bits.
  const uint64_t expected = l->data_offset + uint64_t(l->frames) * l->points * 12;
  if (expected != file_size) {
    const std::string fmt = kind == CacheKind::kPc2 ? "PC2" : "MDD";
    return Parse(path, StatusCode::kParseError,
                 fmt + " header: " + std::to_string(l->frames) + " frames of " + std::to_string(l->points) +
                     " points need " + std::to_string(expected) + " bytes, the file has " + std::to_string(file_size) +
                     (expected > file_size ? " (truncated, or the header's counts are wrong)" : " (trailing bytes)"));
  }
  return Status::Ok();
}

}  // namespace

bool IsPointCachePath(const std::string& path) { return KindOf(path) != CacheKind::kNone; }

Status ReadPointCache(const std::string& path, PointCache* out) {
  const CacheKind kind = KindOf(path);
  if (kind == CacheKind::kNone)
    return Parse(path, StatusCode::kInvalidArgument, "unknown point cache extension (expected .pc2 or .mdd)");
  std::error_code ec;
  if (!fs::exists(path, ec)) return Parse(path, StatusCode::kIoError, "no such file");
  if (!fs::is_regular_file(path, ec)) return Parse(path, StatusCode::kIoError, "not a regular file");
  const uint64_t file_size = fs::file_size(path, ec);
  if (ec) return Parse(path, StatusCode::kIoError, "cannot read its size");
  Layout l;
  Status s = ReadLayout(path, kind, file_size, &l);
  if (!s.ok()) return s;
  std::vector<unsigned char> bytes;
  s = ReadBytes(path, 0, file_size, &bytes);
  if (!s.ok()) return s;
  if (kind == CacheKind::kMdd) {
    // Frame times in seconds: the rate is taken from the first interval when it is positive.
    const float t0 = Bits(Be32(&bytes[8]));
    l.start = t0;
    if (l.frames >= 2) {
      const float t1 = Bits(Be32(&bytes[12]));
      if (std::isfinite(t0) && std::isfinite(t1) && t1 > t0) l.fps = 1.0 / (double(t1) - double(t0));
    }
  }
  out->point_count = l.points;
  out->frame_count = l.frames;
  out->fps = l.fps;
  out->start = l.start;
  out->positions.resize(size_t(l.frames) * l.points * 3);
  const unsigned char* p = bytes.data() + l.data_offset;
  for (size_t i = 0; i < out->positions.size(); ++i, p += 4) {
    const float v = Bits(l.big_endian ? Be32(p) : Le32(p));
    if (!std::isfinite(v)) {
      const size_t point = i / 3;
      return Parse(path, StatusCode::kParseError,
                   "frame " + std::to_string(point / l.points) + ", point " + std::to_string(point % l.points) +
                       ": coordinate " + "xyz"[i % 3] + " is not finite");
    }
    out->positions[i] = v;
  }
  return Status::Ok();
}

Status ReadPointCacheSequence(const std::string& mesh_path, const std::string& cache_path, DynamicMesh* mesh,
                              uint32_t begin, uint32_t end, double* fps) {
  std::vector<float> rest;
  std::vector<uint32_t> triangles;
  Status s = ReadMeshFile(mesh_path, &rest, &triangles);
  if (!s.ok()) return s;
  PointCache cache;
  s = ReadPointCache(cache_path, &cache);
  if (!s.ok()) return s;
  const uint32_t v = uint32_t(rest.size() / 3);
  if (cache.point_count != v)
    return Parse(cache_path, StatusCode::kInvalidArgument,
                 "has " + std::to_string(cache.point_count) + " points, the mesh " + mesh_path + " has " +
                     std::to_string(v) + " vertices");
  if (end == 0 || end > cache.frame_count) end = cache.frame_count;
  if (begin >= end)
    return Parse(cache_path, StatusCode::kInvalidArgument,
                 "frames " + std::to_string(begin) + ":" + std::to_string(end) + " select nothing of its " +
                     std::to_string(cache.frame_count) + " frames");
  mesh->vertex_count = v;
  mesh->frame_count = end - begin;
  mesh->triangles = std::move(triangles);
  mesh->positions.assign(cache.positions.begin() + size_t(begin) * v * 3, cache.positions.begin() + size_t(end) * v * 3);
  if (fps) *fps = cache.fps;
  return Status::Ok();
}

Status WritePointCache(const std::string& path, const DynamicMesh& mesh, double fps) {
  const CacheKind kind = KindOf(path);
  if (kind == CacheKind::kNone)
    return Parse(path, StatusCode::kInvalidArgument, "unknown point cache extension (expected .pc2 or .mdd)");
  if (mesh.vertex_count == 0 || mesh.frame_count == 0 || mesh.vertex_count > 0x7fffffffu ||
      mesh.frame_count > 0x7fffffffu || mesh.positions.size() != size_t(mesh.vertex_count) * mesh.frame_count * 3)
    return Parse(path, StatusCode::kInvalidArgument, "no frames to write, or positions of the wrong size");
  if (!(fps > 0) || !std::isfinite(fps)) fps = 30;
  std::string out;
  const size_t data = mesh.positions.size() * 4;
  if (kind == CacheKind::kPc2) {
    out.reserve(32 + data);
    out.append("POINTCACHE2\0", 12);
    PutLe32(&out, 1);
    PutLe32(&out, mesh.vertex_count);
    PutLe32(&out, Bits(0.0f));  // start frame
    PutLe32(&out, Bits(1.0f));  // one frame per sample
    PutLe32(&out, mesh.frame_count);
    for (float v : mesh.positions) PutLe32(&out, Bits(v));
  } else {
    out.reserve(8 + 4 * size_t(mesh.frame_count) + data);
    PutBe32(&out, mesh.frame_count);
    PutBe32(&out, mesh.vertex_count);
    for (uint32_t g = 0; g < mesh.frame_count; ++g) PutBe32(&out, Bits(float(g / fps)));
    for (float v : mesh.positions) PutBe32(&out, Bits(v));
  }
  return WriteFileAtomically(path, out);
}

}  // namespace morphpack
