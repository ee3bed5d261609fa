// Frame-sequence input and output: OBJ / OFF readers and writers, natural sort (see
// morphpack/io.hpp for the contract). The generated sample sequences are lib/src/samples/.
//
// Readers are hand-written: the whole file is read into memory and parsed line by line with
// std::from_chars, so a 400-frame sequence of a few thousand vertices loads in a fraction of a
// second. Every parse error is a kParseError "PATH:LINE: what" (or "PATH: what" when the
// problem is the file as a whole); an unreadable file is a kIoError naming the path.
//
// OBJ: `v x y z [w | r g b]` (values after x y z ignored), `f` with `a`, `a/b`, `a/b/c`, `a//c`
//   vertex references, 1-based or negative (relative to the vertices read so far); polygons
//   are split into a fan (v0 vi vi+1). Forward references (an index to a vertex defined later
//   in the file) are accepted and checked once the file is read. Ignored statements: vt vn vp
//   g o s usemtl mtllib l p and a few other material / display statements; `#` starts a
//   comment anywhere on a line. Any other statement is an error ("unknown OBJ statement").
// OFF: header `[ST][C][N]OFF` (texture coordinates, colours and normals after x y z are
//   ignored), optionally followed on the same line by the counts; a missing header is tolerated
//   when the first line is the counts line. 4OFF, nOFF and binary OFF are kUnsupported.
//   Counts `V F [E]`, then one vertex per line, then one face per line "n i0 ... in-1" with
//   0-based indices (anything after the n indices, e.g. a colour, is ignored). `#` starts a
//   comment. Content after the declared faces is an error (it means the counts are wrong).
#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "morphpack/io.hpp"
#include "io/atomic_file.h"
#include "io/mesh_parser.h"

namespace morphpack {
namespace {

namespace fs = std::filesystem;
using io_detail::IsMeshExtension;
using io_detail::LowerExtension;
using io_detail::ParsedMesh;
using io_detail::ParseError;
using io_detail::ReadParsed;
using io_detail::ToLower;

// Lists the mesh files of a folder (regular files with .obj/.off, case-insensitive).
Status ListMeshFiles(const std::string& folder, std::vector<std::string>* out) {
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) {
    return Status::Error(StatusCode::kIoError, folder + ": cannot list folder: " + ec.message());
  }
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) {
      return Status::Error(StatusCode::kIoError, folder + ": cannot list folder: " + ec.message());
    }
    std::error_code ec2;
    if (!it->is_regular_file(ec2)) continue;
    if (IsMeshExtension(LowerExtension(it->path().filename().string()))) {
      out->push_back(it->path().string());
    }
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// Writing

Status CheckMeshShape(const DynamicMesh& mesh) {
  if (mesh.positions.size() != size_t(mesh.vertex_count) * mesh.frame_count * 3) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "mesh has " + std::to_string(mesh.positions.size()) +
                             " position values, expected vertex_count * frame_count * 3 = " +
                             std::to_string(size_t(mesh.vertex_count) * mesh.frame_count * 3));
  }
  if (mesh.triangles.size() % 3 != 0) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "triangle list length " + std::to_string(mesh.triangles.size()) +
                             " is not a multiple of 3");
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.triangles[i] >= mesh.vertex_count) {
      return Status::Error(StatusCode::kInvalidArgument,
                           "triangle " + std::to_string(i / 3) + " uses vertex " +
                               std::to_string(mesh.triangles[i]) + " of " +
                               std::to_string(mesh.vertex_count));
    }
  }
  return Status::Ok();
}

void AppendFloat(std::string* out, float v) {
  char buf[32];
  // Shortest representation that reads back to the same float (round trip is exact).
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

void AppendUint(std::string* out, uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out->append(buf, r.ptr);
}

Status WriteFrame(const std::string& path, const DynamicMesh& mesh, uint32_t frame) {
  const std::string ext = LowerExtension(path);
  if (!IsMeshExtension(ext)) {
    return Status::Error(StatusCode::kInvalidArgument,
                         path + ": unknown mesh file extension (expected .obj or .off)");
  }
  if (frame >= mesh.frame_count) {
    return Status::Error(StatusCode::kInvalidArgument,
                         path + ": frame " + std::to_string(frame) + " out of range (" +
                             std::to_string(mesh.frame_count) + " frames)");
  }
  const bool off = ext == ".off";
  const uint32_t nv = mesh.vertex_count;
  const uint32_t nt = mesh.triangle_count();
  std::string out;
  out.reserve(size_t(nv) * 40 + size_t(nt) * 24 + 64);
  if (off) {
    out += "OFF\n";
    AppendUint(&out, nv);
    out += ' ';
    AppendUint(&out, nt);
    out += " 0\n";
  } else {
    out += "# morphpack frame ";
    AppendUint(&out, frame);
    out += ": ";
    AppendUint(&out, nv);
    out += " vertices, ";
    AppendUint(&out, nt);
    out += " triangles\n";
  }
  const float* p = mesh.frame(frame);
  for (uint32_t v = 0; v < nv; ++v) {
    if (!off) out += "v ";
    AppendFloat(&out, p[3 * v]);
    out += ' ';
    AppendFloat(&out, p[3 * v + 1]);
    out += ' ';
    AppendFloat(&out, p[3 * v + 2]);
    out += '\n';
  }
  const uint32_t base = off ? 0 : 1;
  for (uint32_t t = 0; t < nt; ++t) {
    out += off ? "3 " : "f ";
    AppendUint(&out, uint64_t(mesh.triangles[3 * t]) + base);
    out += ' ';
    AppendUint(&out, uint64_t(mesh.triangles[3 * t + 1]) + base);
    out += ' ';
    AppendUint(&out, uint64_t(mesh.triangles[3 * t + 2]) + base);
    out += '\n';
  }
  return WriteFileAtomically(path, out);
}

}  // namespace

// -----------------------------------------------------------------------------------------------
// Natural order

bool NaturalLess(const std::string& a, const std::string& b) {
  // Primary key: the strings as sequences of characters and numbers (digit runs compared by
  // value). Secondary: the length of the first digit run that differs in length ("1" < "01").
  // Last: plain byte order. This is a strict weak (in fact total) order.
  const size_t na = a.size(), nb = b.size();
  size_t i = 0, j = 0;
  int run_length_tie = 0;
  auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  while (i < na && j < nb) {
    if (is_digit(a[i]) && is_digit(b[j])) {
      size_t ie = i, je = j;
      while (ie < na && is_digit(a[ie])) ++ie;
      while (je < nb && is_digit(b[je])) ++je;
      size_t is = i, js = j;  // skip leading zeros
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      const size_t la = ie - is, lb = je - js;
      if (la != lb) return la < lb;
      int c = a.compare(is, la, b, js, lb);
      if (c != 0) return c < 0;
      if (run_length_tie == 0 && ie - i != je - j) run_length_tie = (ie - i) < (je - j) ? -1 : 1;
      i = ie;
      j = je;
    } else {
      const unsigned char ca = static_cast<unsigned char>(a[i]);
      const unsigned char cb = static_cast<unsigned char>(b[j]);
      if (ca != cb) return ca < cb;
      ++i;
      ++j;
    }
  }
  if ((na - i) != (nb - j)) return (na - i) < (nb - j);  // a prefix sorts first
  if (run_length_tie != 0) return run_length_tie < 0;
  return a < b;
}

void NaturalSort(std::vector<std::string>* paths) {
  std::sort(paths->begin(), paths->end(), NaturalLess);
}

// -----------------------------------------------------------------------------------------------
// Reading

Status ReadMeshFile(const std::string& path, std::vector<float>* positions,
                    std::vector<uint32_t>* triangles) {
  ParsedMesh m;
  std::string buffer;
  Status s = ReadParsed(path, &m, &buffer);
  if (!s.ok()) return s;
  *positions = std::move(m.positions);
  *triangles = std::move(m.triangles);
  return Status::Ok();
}

Status ReadFrameSequence(const std::vector<std::string>& inputs, DynamicMesh* mesh,
                         uint32_t begin, uint32_t end, bool sort) {
  if (!mesh) return Status::Error(StatusCode::kInvalidArgument, "ReadFrameSequence: mesh is null");
  if (inputs.empty()) {
    return Status::Error(StatusCode::kInvalidArgument, "no input: give a folder or a list of files");
  }
  std::vector<std::string> files;
  std::error_code ec;
  if (inputs.size() == 1 && fs::is_directory(inputs[0], ec)) {
    Status s = ListMeshFiles(inputs[0], &files);
    if (!s.ok()) return s;
    if (files.empty()) {
      return Status::Error(StatusCode::kInvalidArgument,
                           inputs[0] + ": no .obj or .off files in this folder");
    }
    NaturalSort(&files);
  } else {
    for (const std::string& in : inputs) {
      if (!fs::exists(in, ec)) {
        return Status::Error(StatusCode::kIoError, in + ": no such file or folder");
      }
      if (fs::is_directory(in, ec)) {
        return Status::Error(StatusCode::kInvalidArgument,
                             in + ": is a folder; give either one folder or a list of files");
      }
    }
    files = inputs;
    if (sort) NaturalSort(&files);
  }
  const uint32_t total = static_cast<uint32_t>(files.size());
  const uint32_t last = end == 0 ? total : end;
  if (begin >= last || last > total) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "frame range [" + std::to_string(begin) + ", " + std::to_string(end) +
                             ") selects no frames or lies outside the " + std::to_string(total) +
                             " frames of " + (inputs.size() == 1 ? inputs[0] : "the input list"));
  }

  DynamicMesh out;
  ParsedMesh first, cur;
  std::string buffer;
  const std::string& first_path = files[begin];
  Status s = ReadParsed(first_path, &first, &buffer);
  if (!s.ok()) return s;
  if (first.positions.size() / 3 > std::numeric_limits<uint32_t>::max()) {
    return Status::Error(StatusCode::kUnsupported, first_path + ": too many vertices");
  }
  out.vertex_count = static_cast<uint32_t>(first.positions.size() / 3);
  out.frame_count = last - begin;
  out.positions.reserve(first.positions.size() * out.frame_count);
  out.positions.insert(out.positions.end(), first.positions.begin(), first.positions.end());
  for (uint32_t f = begin + 1; f < last; ++f) {
    const std::string& path = files[f];
    s = ReadParsed(path, &cur, &buffer);
    if (!s.ok()) return s;
    if (cur.positions.size() != first.positions.size()) {
      return Status::Error(StatusCode::kParseError,
                           path + ": " + std::to_string(cur.positions.size() / 3) +
                               " vertices, but the first frame " + first_path + " has " +
                               std::to_string(out.vertex_count) +
                               " (every frame must have the same vertices)");
    }
    if (cur.triangles.size() != first.triangles.size()) {
      return Status::Error(StatusCode::kParseError,
                           path + ": " + std::to_string(cur.triangles.size() / 3) +
                               " triangles, but the first frame " + first_path + " has " +
                               std::to_string(first.triangles.size() / 3) +
                               " (every frame must have the same faces)");
    }
    if (cur.triangles != first.triangles) {
      size_t k = 0;
      while (cur.triangles[k] == first.triangles[k]) ++k;
      const size_t t = k / 3;
      auto tri = [&](const std::vector<uint32_t>& v) {
        return std::to_string(v[3 * t]) + " " + std::to_string(v[3 * t + 1]) + " " +
               std::to_string(v[3 * t + 2]);
      };
      return ParseError(path, cur.triangle_lines[t],
                        "face differs from the first frame (" + first_path + ":" +
                            std::to_string(first.triangle_lines[t]) + "): triangle " +
                            std::to_string(t) + " is " + tri(cur.triangles) + " here, " +
                            tri(first.triangles) +
                            " there (0-based vertex indices); every frame must have the same "
                            "faces");
    }
    out.positions.insert(out.positions.end(), cur.positions.begin(), cur.positions.end());
  }
  out.triangles = std::move(first.triangles);
  *mesh = std::move(out);
  return Status::Ok();
}

// -----------------------------------------------------------------------------------------------
// Writing

Status WriteMeshFile(const std::string& path, const DynamicMesh& mesh, uint32_t frame) {
  Status s = CheckMeshShape(mesh);
  if (!s.ok()) return s.Wrap(path);
  return WriteFrame(path, mesh, frame);
}

Status WriteFrameSequence(const std::string& folder, const DynamicMesh& mesh,
                          const std::string& prefix, const std::string& ext) {
  Status s = CheckMeshShape(mesh);
  if (!s.ok()) return s.Wrap(folder);
  const std::string dot_ext = (!ext.empty() && ext[0] != '.') ? "." + ext : ext;
  if (!IsMeshExtension(ToLower(dot_ext))) {
    return Status::Error(StatusCode::kInvalidArgument,
                         "unknown mesh file extension '" + ext + "' (expected .obj or .off)");
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder, ec)) {
    return Status::Error(StatusCode::kIoError,
                         folder + ": cannot create folder" + (ec ? ": " + ec.message() : ""));
  }
  const size_t width =
      std::max<size_t>(4, std::to_string(mesh.frame_count > 0 ? mesh.frame_count - 1 : 0).size());
  for (uint32_t f = 0; f < mesh.frame_count; ++f) {
    std::string num = std::to_string(f);
    if (num.size() < width) num.insert(0, width - num.size(), '0');
    s = WriteFrame((fs::path(folder) / (prefix + num + dot_ext)).string(), mesh, f);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace morphpack
