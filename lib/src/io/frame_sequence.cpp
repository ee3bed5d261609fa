// Frame-sequence input and output: OBJ / OFF readers and writers, natural sort, generated
// sample sequences (see morphpack/io.hpp for the contract).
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

namespace morphpack {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// Small helpers

Status ParseError(const std::string& path, size_t line, const std::string& what) {
  return Status::Error(StatusCode::kParseError, path + ":" + std::to_string(line) + ": " + what);
}

std::string ToLower(std::string s) {
  for (char& c : s) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return s;
}

std::string LowerExtension(const std::string& path) {
  return ToLower(fs::path(path).extension().string());
}

bool IsMeshExtension(const std::string& ext) { return ext == ".obj" || ext == ".off"; }

Status ReadWholeFile(const std::string& path, std::string* out) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    return Status::Error(StatusCode::kIoError, path + ": is a folder, not a mesh file");
  }
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    return Status::Error(StatusCode::kIoError,
                         path + ": cannot open for reading: " + std::strerror(errno));
  }
  out->clear();
  const uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > 0) out->reserve(size_t(size));
  char buf[1 << 16];
  for (;;) {
    size_t n = std::fread(buf, 1, sizeof(buf), f);
    out->append(buf, n);
    if (n < sizeof(buf)) break;
  }
  bool failed = std::ferror(f) != 0;
  int err = errno;
  std::fclose(f);
  if (failed) {
    return Status::Error(StatusCode::kIoError, path + ": read error: " + std::strerror(err));
  }
  return Status::Ok();
}

inline bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline const char* SkipBlank(const char* p, const char* e) {
  while (p < e && IsBlank(*p)) ++p;
  return p;
}

inline const char* TokenEnd(const char* p, const char* e) {
  while (p < e && !IsBlank(*p)) ++p;
  return p;
}

std::string Quote(const char* b, const char* e) {
  std::string s(b, size_t(std::min<ptrdiff_t>(e - b, 40)));
  return "'" + s + (e - b > 40 ? "...'" : "'");
}

// Iterates the lines of a buffer, giving 1-based line numbers; strips a `#` comment and the
// trailing '\r'.
class LineReader {
 public:
  LineReader(const char* b, const char* e) : p_(b), e_(e) {}
  // Returns false at end of input.
  bool Next(const char** lb, const char** le) {
    if (p_ >= e_) return false;
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', size_t(e_ - p_)));
    const char* end = nl ? nl : e_;
    *lb = p_;
    const char* hash = static_cast<const char*>(std::memchr(p_, '#', size_t(end - p_)));
    *le = hash ? hash : end;
    p_ = nl ? nl + 1 : e_;
    ++line_;
    return true;
  }
  size_t line() const { return line_; }

 private:
  const char* p_;
  const char* e_;
  size_t line_ = 0;
};

enum class NumResult { kOk, kNone, kMalformed };

// Parses a floating point number token at *p (after blanks). The token must end at a blank
// or the end of the line. NaN and infinities are returned as such (the caller reports them).
NumResult ParseDouble(const char** p, const char* e, double* v) {
  const char* q = SkipBlank(*p, e);
  if (q >= e) return NumResult::kNone;
  const char* tok = q;
  if (*q == '+') ++q;
  auto r = std::from_chars(q, e, *v);
  if (r.ec == std::errc::invalid_argument) {
    *p = TokenEnd(tok, e);
    return NumResult::kMalformed;
  }
  if (r.ec == std::errc::result_out_of_range) {
    // Overflow or underflow of double: let strtod decide which (inf or 0).
    std::string s(tok, TokenEnd(tok, e));
    *v = std::strtod(s.c_str(), nullptr);
  }
  if (r.ptr < e && !IsBlank(*r.ptr)) {
    *p = TokenEnd(tok, e);
    return NumResult::kMalformed;
  }
  *p = r.ptr;
  return NumResult::kOk;
}

// Parses an integer at *p (after blanks). If `allow_slash`, the integer may be followed by
// "/..." (OBJ texture / normal references), which is skipped.
NumResult ParseInt(const char** p, const char* e, long long* v, bool allow_slash) {
  const char* q = SkipBlank(*p, e);
  if (q >= e) return NumResult::kNone;
  const char* tok = q;
  if (*q == '+') ++q;
  auto r = std::from_chars(q, e, *v);
  const char* tend = TokenEnd(tok, e);
  if (r.ec != std::errc() || (r.ptr < e && !IsBlank(*r.ptr) && !(allow_slash && *r.ptr == '/'))) {
    *p = tend;
    return NumResult::kMalformed;
  }
  *p = allow_slash ? tend : r.ptr;
  return NumResult::kOk;
}

// Checks a coordinate and stores it as float. Returns an empty string or the problem.
const char* CheckCoordinate(double d) {
  if (std::isnan(d)) return "coordinate is NaN";
  if (std::isinf(d)) return "coordinate is infinite";
  if (std::fabs(d) > double(std::numeric_limits<float>::max())) {
    return "coordinate is out of the float range";
  }
  return nullptr;
}

struct ParsedMesh {
  std::vector<float> positions;
  std::vector<uint32_t> triangles;
  std::vector<uint32_t> triangle_lines;  // source line of each triangle, for error messages
};

Status ParseVertexCoords(const std::string& path, size_t line, const char** p, const char* e,
                         std::vector<float>* out) {
  for (int axis = 0; axis < 3; ++axis) {
    double d = 0;
    const char* tok = SkipBlank(*p, e);
    NumResult r = ParseDouble(p, e, &d);
    if (r == NumResult::kNone) {
      return ParseError(path, line,
                        "vertex has " + std::to_string(axis) + " coordinates (3 needed)");
    }
    if (r == NumResult::kMalformed) {
      return ParseError(path, line, "malformed coordinate " + Quote(tok, TokenEnd(tok, e)));
    }
    if (const char* what = CheckCoordinate(d)) return ParseError(path, line, what);
    out->push_back(static_cast<float>(d));
  }
  return Status::Ok();
}

void AddFan(const std::vector<uint32_t>& poly, uint32_t line, ParsedMesh* m) {
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    m->triangles.push_back(poly[0]);
    m->triangles.push_back(poly[i]);
    m->triangles.push_back(poly[i + 1]);
    m->triangle_lines.push_back(line);
  }
}

bool IsIgnoredObjStatement(std::string_view k) {
  static const char* const kIgnored[] = {"vt",      "vn",         "vp",        "g",
                                         "o",       "s",          "usemtl",    "mtllib",
                                         "l",       "p",          "maplib",    "usemap",
                                         "lod",     "bevel",      "c_interp",  "d_interp",
                                         "shadow_obj", "trace_obj", "mg"};
  for (const char* s : kIgnored) {
    if (k == s) return true;
  }
  return false;
}

Status ParseObj(const std::string& path, const std::string& text, ParsedMesh* m) {
  LineReader lines(text.data(), text.data() + text.size());
  const char* lb;
  const char* le;
  std::vector<uint32_t> poly;
  // Indices that referred to vertices not read yet when their face was parsed.
  struct Forward {
    size_t line;
    long long index;
  };
  std::vector<Forward> forward;
  m->positions.reserve(text.size() / 12);
  m->triangles.reserve(text.size() / 12);
  while (lines.Next(&lb, &le)) {
    const size_t line = lines.line();
    const char* p = SkipBlank(lb, le);
    if (p == le) continue;
    const char* ke = TokenEnd(p, le);
    std::string_view key(p, size_t(ke - p));
    p = ke;
    if (key == "v") {
      Status s = ParseVertexCoords(path, line, &p, le, &m->positions);
      if (!s.ok()) return s;
      if (m->positions.size() / 3 > std::numeric_limits<uint32_t>::max()) {
        return ParseError(path, line, "too many vertices");
      }
    } else if (key == "f") {
      poly.clear();
      const long long vcount = static_cast<long long>(m->positions.size() / 3);
      for (;;) {
        long long idx = 0;
        const char* tok = SkipBlank(p, le);
        NumResult r = ParseInt(&p, le, &idx, /*allow_slash=*/true);
        if (r == NumResult::kNone) break;
        if (r == NumResult::kMalformed) {
          return ParseError(path, line, "malformed face vertex " + Quote(tok, TokenEnd(tok, le)));
        }
        if (idx == 0) {
          return ParseError(path, line, "face index 0 is invalid (OBJ indices start at 1)");
        }
        long long resolved;
        if (idx < 0) {
          resolved = vcount + idx;
          if (resolved < 0) {
            return ParseError(path, line,
                              "relative face index " + std::to_string(idx) +
                                  " refers before the first vertex (" + std::to_string(vcount) +
                                  " vertices so far)");
          }
        } else {
          resolved = idx - 1;
          if (resolved >= vcount) {
            if (resolved > std::numeric_limits<uint32_t>::max()) {
              return ParseError(path, line, "face index " + std::to_string(idx) + " out of range");
            }
            forward.push_back({line, idx});
          }
        }
        poly.push_back(static_cast<uint32_t>(resolved));
      }
      if (poly.size() < 3) {
        return ParseError(path, line,
                          "face has " + std::to_string(poly.size()) +
                              (poly.size() == 1 ? " vertex" : " vertices") + " (at least 3 needed)");
      }
      AddFan(poly, static_cast<uint32_t>(line), m);
    } else if (!IsIgnoredObjStatement(key)) {
      return ParseError(path, line, "unknown OBJ statement " + Quote(key.data(), ke));
    }
  }
  const long long vcount = static_cast<long long>(m->positions.size() / 3);
  for (const Forward& f : forward) {
    if (f.index > vcount) {
      return ParseError(path, f.line,
                        "face index " + std::to_string(f.index) + " out of range (" +
                            std::to_string(vcount) + " vertices)");
    }
  }
  return Status::Ok();
}

// Recognises an OFF header keyword. Returns 1 if supported, 0 if not an OFF keyword, -1 if an
// OFF variant that is not supported (what is set).
int ClassifyOffKeyword(std::string_view k, std::string* what) {
  std::string_view s = k;
  if (s.substr(0, 2) == "ST") s.remove_prefix(2);
  if (s.substr(0, 1) == "C") s.remove_prefix(1);
  if (s.substr(0, 1) == "N") s.remove_prefix(1);
  bool homogeneous = false, ndim = false;
  if (s.substr(0, 1) == "4") {
    homogeneous = true;
    s.remove_prefix(1);
  }
  if (s.substr(0, 1) == "n") {
    ndim = true;
    s.remove_prefix(1);
  }
  if (s != "OFF") return 0;
  if (homogeneous || ndim) {
    *what = "OFF variant '" + std::string(k) + "' (4D or n-dimensional) is not supported";
    return -1;
  }
  return 1;
}

Status ParseOff(const std::string& path, const std::string& text, ParsedMesh* m) {
  LineReader lines(text.data(), text.data() + text.size());
  const char* lb;
  const char* le;
  enum { kHeader, kCounts, kVertices, kFaces, kDone } state = kHeader;
  long long nv = 0, nf = 0;
  long long vread = 0, fread_count = 0;
  std::vector<uint32_t> poly;

  auto parse_counts = [&](const char* p, const char* e, size_t line) -> Status {
    long long ne = 0;
    if (ParseInt(&p, e, &nv, false) != NumResult::kOk ||
        ParseInt(&p, e, &nf, false) != NumResult::kOk) {
      return ParseError(path, line, "expected 'V F E' counts");
    }
    NumResult r = ParseInt(&p, e, &ne, false);  // E is optional (and unused)
    if (r == NumResult::kMalformed || SkipBlank(p, e) != e) {
      return ParseError(path, line, "expected 'V F E' counts");
    }
    if (nv < 0 || nf < 0 || nv > std::numeric_limits<uint32_t>::max() ||
        nf > std::numeric_limits<uint32_t>::max()) {
      return ParseError(path, line, "expected 'V F E' counts (negative or too large)");
    }
    // The counts are untrusted: reserve no more than the file's bytes can hold (every vertex
    // or face line takes at least 2 bytes), so a header claiming billions is a parse error
    // when the lines run out, not an allocation failure.
    const size_t cap = text.size() / 2 + 1;
    m->positions.reserve(std::min<size_t>(size_t(nv), cap) * 3);
    m->triangles.reserve(std::min<size_t>(size_t(nf), cap) * 3);
    m->triangle_lines.reserve(std::min<size_t>(size_t(nf), cap));
    state = nv > 0 ? kVertices : (nf > 0 ? kFaces : kDone);
    return Status::Ok();
  };

  while (lines.Next(&lb, &le)) {
    const size_t line = lines.line();
    const char* p = SkipBlank(lb, le);
    if (p == le) continue;
    switch (state) {
      case kHeader: {
        const char* ke = TokenEnd(p, le);
        std::string what;
        int c = ClassifyOffKeyword(std::string_view(p, size_t(ke - p)), &what);
        if (c < 0) return Status::Error(StatusCode::kUnsupported, path + ":" +
                                                                   std::to_string(line) + ": " +
                                                                   what);
        if (c == 0) {
          // No header: tolerated if this is the counts line.
          if ((*p >= '0' && *p <= '9')) {
            Status s = parse_counts(p, le, line);
            if (!s.ok()) return s;
            break;
          }
          return ParseError(path, line, "expected 'OFF' header, found " + Quote(p, ke));
        }
        const char* rest = SkipBlank(ke, le);
        if (rest == le) {
          state = kCounts;
        } else if (std::string_view(rest, size_t(TokenEnd(rest, le) - rest)) == "BINARY") {
          return Status::Error(StatusCode::kUnsupported,
                               path + ":" + std::to_string(line) + ": binary OFF is not supported");
        } else {
          Status s = parse_counts(rest, le, line);  // "OFF V F E" on one line
          if (!s.ok()) return s;
        }
        break;
      }
      case kCounts: {
        Status s = parse_counts(p, le, line);
        if (!s.ok()) return s;
        break;
      }
      case kVertices: {
        Status s = ParseVertexCoords(path, line, &p, le, &m->positions);
        if (!s.ok()) return s;
        if (++vread == nv) state = nf > 0 ? kFaces : kDone;
        break;
      }
      case kFaces: {
        long long n = 0;
        const char* tok = p;
        NumResult r = ParseInt(&p, le, &n, false);
        if (r != NumResult::kOk) {
          return ParseError(path, line, "malformed face vertex count " + Quote(tok, TokenEnd(tok, le)));
        }
        if (n < 3) {
          return ParseError(path, line,
                            "face has " + std::to_string(n) + (n == 1 ? " vertex" : " vertices") +
                                " (at least 3 needed)");
        }
        poly.clear();
        for (long long i = 0; i < n; ++i) {
          long long idx = 0;
          tok = SkipBlank(p, le);
          r = ParseInt(&p, le, &idx, false);
          if (r == NumResult::kNone) {
            return ParseError(path, line,
                              "face declares " + std::to_string(n) + " vertices but lists " +
                                  std::to_string(i));
          }
          if (r == NumResult::kMalformed) {
            return ParseError(path, line, "malformed face index " + Quote(tok, TokenEnd(tok, le)));
          }
          if (idx < 0 || idx >= nv) {
            return ParseError(path, line,
                              "face index " + std::to_string(idx) + " out of range (" +
                                  std::to_string(nv) + " vertices)");
          }
          poly.push_back(static_cast<uint32_t>(idx));
        }
        // Anything after the indices (a colour) is ignored.
        AddFan(poly, static_cast<uint32_t>(line), m);
        if (++fread_count == nf) state = kDone;
        break;
      }
      case kDone:
        return ParseError(path, line,
                          "unexpected content after the " + std::to_string(nf) +
                              " faces declared in the header");
    }
  }
  const size_t last = lines.line();
  switch (state) {
    case kHeader:
      return Status::Error(StatusCode::kParseError, path + ": empty file (no 'OFF' header)");
    case kCounts:
      return ParseError(path, last, "file ends before the 'V F E' counts");
    case kVertices:
      return ParseError(path, last,
                        "file ends after " + std::to_string(vread) + " of " +
                            std::to_string(nv) + " vertices");
    case kFaces:
      return ParseError(path, last,
                        "file ends after " + std::to_string(fread_count) + " of " +
                            std::to_string(nf) + " faces");
    case kDone:
      break;
  }
  return Status::Ok();
}

Status ReadParsed(const std::string& path, ParsedMesh* m, std::string* buffer) {
  const std::string ext = LowerExtension(path);
  if (!IsMeshExtension(ext)) {
    return Status::Error(StatusCode::kInvalidArgument,
                         path + ": unknown mesh file extension (expected .obj or .off)");
  }
  Status s = ReadWholeFile(path, buffer);
  if (!s.ok()) return s;
  m->positions.clear();
  m->triangles.clear();
  m->triangle_lines.clear();
  s = ext == ".obj" ? ParseObj(path, *buffer, m) : ParseOff(path, *buffer, m);
  if (!s.ok()) return s;
  if (m->positions.empty()) {
    return Status::Error(StatusCode::kParseError, path + ": file has no vertices");
  }
  return Status::Ok();
}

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

// ---------------------------------------------------------------------------------------------
// Sample sequences

struct V3 {
  double x = 0, y = 0, z = 0;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
double Dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 Cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 Normalized(V3 a) { return (1.0 / std::sqrt(Dot(a, a))) * a; }

// Rotation of p about unit axis k by angle a (Rodrigues).
V3 Rotate(V3 p, V3 k, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return c * p + s * Cross(k, p) + ((1 - c) * Dot(k, p)) * k;
}

// Rotation that takes unit vector `from` to unit vector `to`, applied to p.
V3 RotateFromTo(V3 p, V3 from, V3 to) {
  V3 axis = Cross(from, to);
  const double s = std::sqrt(Dot(axis, axis));
  const double c = Dot(from, to);
  if (s < 1e-12) {
    if (c > 0) return p;
    // Opposite: rotate by pi about any axis perpendicular to `from`.
    V3 perp = std::fabs(from.x) < 0.9 ? Cross(from, {1, 0, 0}) : Cross(from, {0, 1, 0});
    return Rotate(p, Normalized(perp), kPi);
  }
  return Rotate(p, (1.0 / s) * axis, std::atan2(s, c));
}

struct Surface {
  std::vector<V3> p;
  std::vector<uint32_t> tri;
};

void Append(Surface* dst, const Surface& src) {
  const uint32_t base = static_cast<uint32_t>(dst->p.size());
  dst->p.insert(dst->p.end(), src.p.begin(), src.p.end());
  for (uint32_t i : src.tri) dst->tri.push_back(base + i);
}

// A geodesic sphere of radius 1: each icosahedron face split into n^2 triangles, points
// projected on the sphere, shared edge points welded (exact integer keys). CCW seen from
// outside. 10 n^2 + 2 vertices, 20 n^2 triangles.
Surface GeodesicSphere(uint32_t n) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  const V3 ico[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const uint32_t faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Surface s;
  // Key: up to three (icosahedron vertex, weight) pairs with weight > 0, sorted by vertex.
  std::map<std::array<uint32_t, 6>, uint32_t> index_of;
  std::vector<uint32_t> grid;
  for (const auto& f : faces) {
    grid.assign(size_t(n + 1) * (n + 1), 0);
    for (uint32_t i = 0; i <= n; ++i) {
      for (uint32_t j = 0; i + j <= n; ++j) {
        std::array<std::pair<uint32_t, uint32_t>, 3> w = {
            {{f[0], n - i - j}, {f[1], i}, {f[2], j}}};
        std::sort(w.begin(), w.end());
        std::array<uint32_t, 6> key{};
        size_t k = 0;
        for (const auto& pr : w) {
          if (pr.second == 0) continue;
          key[k++] = pr.first + 1;
          key[k++] = pr.second;
        }
        auto ins = index_of.emplace(key, static_cast<uint32_t>(s.p.size()));
        if (ins.second) {
          V3 q = double(n - i - j) * ico[f[0]] + double(i) * ico[f[1]] + double(j) * ico[f[2]];
          s.p.push_back(Normalized(q));
        }
        grid[size_t(i) * (n + 1) + j] = ins.first->second;
      }
    }
    auto g = [&](uint32_t i, uint32_t j) { return grid[size_t(i) * (n + 1) + j]; };
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = 0; i + j < n; ++j) {
        s.tri.insert(s.tri.end(), {g(i, j), g(i + 1, j), g(i, j + 1)});
        if (i + j + 1 < n) s.tri.insert(s.tri.end(), {g(i + 1, j), g(i + 1, j + 1), g(i, j + 1)});
      }
    }
  }
  return s;
}

// A torus around the z axis (major radius R, minor r), nu x nv quads, CCW seen from outside.
Surface Torus(uint32_t nu, uint32_t nv, double R, double r) {
  Surface s;
  for (uint32_t i = 0; i < nu; ++i) {
    const double u = 2 * kPi * i / nu;
    for (uint32_t j = 0; j < nv; ++j) {
      const double v = 2 * kPi * j / nv;
      s.p.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                     r * std::sin(v)});
    }
  }
  auto id = [&](uint32_t i, uint32_t j) { return (i % nu) * nv + (j % nv); };
  for (uint32_t i = 0; i < nu; ++i) {
    for (uint32_t j = 0; j < nv; ++j) {
      s.tri.insert(s.tri.end(), {id(i, j), id(i + 1, j), id(i, j + 1)});
      s.tri.insert(s.tri.end(), {id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

// A flat (n+1) x (n+1) grid over [-1, 1]^2 in the xz plane, CCW seen from +y.
Surface Sheet(uint32_t n) {
  Surface s;
  for (uint32_t i = 0; i <= n; ++i) {
    for (uint32_t j = 0; j <= n; ++j) {
      s.p.push_back({-1.0 + 2.0 * i / n, 0.0, -1.0 + 2.0 * j / n});
    }
  }
  auto id = [&](uint32_t i, uint32_t j) { return i * (n + 1) + j; };
  for (uint32_t i = 0; i < n; ++i) {
    for (uint32_t j = 0; j < n; ++j) {
      s.tri.insert(s.tri.end(), {id(i, j), id(i, j + 1), id(i + 1, j)});
      s.tri.insert(s.tri.end(), {id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
    }
  }
  return s;
}

// Frame time: 48 frames per 2 pi, so the slowest modes (0.3 t) cycle in 160 frames; it does
// not depend on the number of frames requested (so the first frames of a short sequence equal those of a long one).
double FrameTime(uint32_t f) { return 2.0 * kPi * f / 48.0; }

V3 DeformBlob(V3 p0, double t) {
  V3 p = {p0.x, 1.3 * p0.y, p0.z};
  // Radial modes: a travelling wave (two spatial modes in time), a pulsing ellipsoid mode and
  // a small high-frequency detail.
  const double r = 1.0 + 0.12 * std::sin(3.0 * p0.x + 2.0 * p0.y - t) +
                   0.08 * std::sin(0.7 * t) * (p0.x * p0.x - p0.z * p0.z) +
                   0.004 * std::sin(11.0 * p0.x + 7.0 * p0.y + 5.0 * p0.z - 2.1 * t);
  p = r * p;
  // A bend: rotation about z by an angle proportional to the height.
  const double bend = 0.35 * std::sin(0.5 * t) * p.y;
  p = {p.x * std::cos(bend) - p.y * std::sin(bend), p.x * std::sin(bend) + p.y * std::cos(bend),
       p.z};
  // A translation.
  return p + V3{0.4 * std::sin(0.3 * t), 0.1 * std::sin(0.6 * t), 0.2 * std::cos(0.3 * t)};
}

V3 DeformSheet(V3 p0, double t) {
  const double x = p0.x, z = p0.z;
  const double reach = 0.5 + 0.5 * x;  // 0 at the x = -1 edge, 1 at the x = +1 edge
  const double droop = 1.0 - std::cos(0.5 * t);
  const double y = 0.18 * std::sin(2.2 * x - t) * (0.6 + 0.4 * z) +
                   0.07 * std::cos(3.1 * z - 1.3 * t) * reach +
                   0.01 * std::sin(9.0 * x + 7.0 * z - 2.5 * t) - 0.25 * droop * reach * reach;
  return {x - 0.06 * droop * reach * reach, y, z + 0.03 * std::sin(0.8 * t) * reach};
}

DynamicMesh Animate(const Surface& s, uint32_t frames,
                    const std::vector<uint8_t>& group,
                    V3 (*deform)(V3 p0, uint8_t group, double t)) {
  DynamicMesh m;
  m.vertex_count = static_cast<uint32_t>(s.p.size());
  m.frame_count = frames;
  m.triangles = s.tri;
  m.positions.resize(size_t(m.vertex_count) * frames * 3);
  for (uint32_t f = 0; f < frames; ++f) {
    const double t = FrameTime(f);
    float* out = m.frame(f);
    for (uint32_t v = 0; v < m.vertex_count; ++v) {
      V3 q = deform(s.p[v], group.empty() ? 0 : group[v], t);
      out[3 * v] = static_cast<float>(q.x);
      out[3 * v + 1] = static_cast<float>(q.y);
      out[3 * v + 2] = static_cast<float>(q.z);
    }
  }
  return m;
}

// Components: group 0 = sphere at (-1.3, 0, 0) squashing and bobbing, group 1 = torus at the
// origin tumbling, group 2 = small sphere orbiting at (1.3, 0, 0).
V3 DeformComponents(V3 p0, uint8_t g, double t) {
  switch (g) {
    case 0: {
      const double sq = 1.0 + 0.15 * std::sin(t);
      V3 p = {0.5 * p0.x / std::sqrt(sq), 0.5 * p0.y * sq, 0.5 * p0.z / std::sqrt(sq)};
      p = p + V3{0.0, 0.003 * std::sin(9.0 * p0.x + 7.0 * p0.z - 2.0 * t), 0.0};
      return p + V3{-1.3, 0.3 * std::sin(0.8 * t), 0.0};
    }
    case 1: {
      V3 p = Rotate(p0, {1, 0, 0}, 0.6 * std::sin(0.4 * t));
      p = Rotate(p, {0, 1, 0}, 0.25 * t);
      return p + V3{0.0, 0.0, 0.1 * std::sin(0.5 * t)};
    }
    default: {
      V3 p = (0.3 * (1.0 + 0.05 * std::sin(1.7 * t + 3.0 * p0.y))) * p0;
      const double a = 0.5 * t;
      return p + V3{1.3 + 0.25 * std::cos(a), 0.25 * std::sin(a), 0.2 * std::sin(0.5 * a)};
    }
  }
}

// Non-manifold: group 0 = sphere 1 (centre (-0.5, 0, 0)), group 1 = sphere 2 (centre (0.5,
// 0, 0)); they share the vertex at the origin, which stays fixed (hinge). Group 2 = the tip
// of the fin triangle on an edge of sphere 1.
V3 DeformNonManifold(V3 p0, uint8_t g, double t) {
  const double hinge = 0.4 * std::sin(0.5 * t);
  // Pulsation that vanishes at the shared vertex (the origin): scale about the sphere centre
  // by a factor that is 1 at the origin.
  auto pulse = [&](V3 p, V3 c, double phase) {
    const double d2 = Dot(p, p);  // |p - shared|^2, at most 1
    const double s = 1.0 + 0.12 * std::sin(t + phase) * d2;
    return c + s * (p - c);
  };
  switch (g) {
    case 0:
      return Rotate(pulse(p0, {-0.5, 0, 0}, 0.0), {0, 0, 1}, -hinge);
    case 1:
      return Rotate(pulse(p0, {0.5, 0, 0}, 1.3), {0, 0, 1}, hinge);
    default: {
      V3 p = p0 + V3{0.0, 0.1 * std::sin(1.1 * t), 0.1 * std::cos(1.1 * t)};
      return Rotate(pulse(p, {-0.5, 0, 0}, 0.0), {0, 0, 1}, -hinge);
    }
  }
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

// -----------------------------------------------------------------------------------------------
// Samples

DynamicMesh MakeSampleSequence(SampleShape shape, uint32_t resolution, uint32_t frames) {
  const uint32_t res = std::max<uint32_t>(resolution, 2);
  switch (shape) {
    case SampleShape::kBlob: {
      // A geodesic sphere (closed, genus 0): resolution 16 gives 642 vertices.
      Surface s = GeodesicSphere(std::max<uint32_t>(1, res / 2));
      return Animate(s, frames, {}, [](V3 p, uint8_t, double t) { return DeformBlob(p, t); });
    }
    case SampleShape::kSheet: {
      // (res + 1)^2 vertices, open boundary of 4 res edges.
      Surface s = Sheet(res);
      return Animate(s, frames, {}, [](V3 p, uint8_t, double t) { return DeformSheet(p, t); });
    }
    case SampleShape::kComponents: {
      // Three closed components: two geodesic spheres and a torus (genus 1).
      Surface all;
      std::vector<uint8_t> group;
      Surface a = GeodesicSphere(std::max<uint32_t>(1, res / 4));
      Surface torus = Torus(std::max<uint32_t>(6, res), std::max<uint32_t>(3, res / 2), 0.5, 0.18);
      Surface b = GeodesicSphere(std::max<uint32_t>(1, res / 5));
      Append(&all, a);
      group.resize(all.p.size(), 0);
      Append(&all, torus);
      group.resize(all.p.size(), 1);
      Append(&all, b);
      group.resize(all.p.size(), 2);
      return Animate(all, frames, group, DeformComponents);
    }
    case SampleShape::kNonManifold:
    default: {
      // Two closed geodesic spheres of radius 0.5 touching at one shared vertex (the origin):
      // a non-manifold vertex whose neighbourhood is two disks. Plus a "fin": one extra
      // triangle on an edge of sphere 1 far from the contact, so that edge has three
      // triangles (a non-manifold edge).
      const Surface unit = GeodesicSphere(std::max<uint32_t>(1, res / 4));
      const V3 d0 = unit.p[0];
      Surface all;
      for (const V3& q : unit.p) all.p.push_back(V3{-0.5, 0, 0} + 0.5 * RotateFromTo(q, d0, {1, 0, 0}));
      all.tri = unit.tri;
      std::vector<uint8_t> group(all.p.size(), 0);
      const uint32_t shared = 0;  // sphere 1's vertex 0 is at the origin
      const uint32_t n1 = static_cast<uint32_t>(all.p.size());
      // Sphere 2 without its vertex 0 (the one at the origin), which is replaced by `shared`.
      for (size_t v = 1; v < unit.p.size(); ++v) {
        all.p.push_back(V3{0.5, 0, 0} + 0.5 * RotateFromTo(unit.p[v], d0, {-1, 0, 0}));
        group.push_back(1);
      }
      for (uint32_t i : unit.tri) all.tri.push_back(i == 0 ? shared : n1 + i - 1);
      // The fin: on the first edge of a triangle around sphere 1's far pole (its vertex
      // opposite the contact, at x = -1), pointing away from the sphere.
      uint32_t pole = 0;
      for (uint32_t v = 0; v < n1; ++v) {
        if (all.p[v].x < all.p[pole].x) pole = v;
      }
      for (size_t t = 0; t < unit.tri.size(); t += 3) {
        const uint32_t* tr = &unit.tri[t];
        int k = tr[0] == pole ? 0 : tr[1] == pole ? 1 : tr[2] == pole ? 2 : -1;
        if (k < 0) continue;
        const uint32_t a = tr[k], b = tr[(k + 1) % 3];
        const V3 mid = 0.5 * (all.p[a] + all.p[b]);
        const uint32_t tip = static_cast<uint32_t>(all.p.size());
        all.p.push_back(mid + V3{-0.35, 0.0, 0.1});
        group.push_back(2);
        all.tri.insert(all.tri.end(), {b, a, tip});
        break;
      }
      return Animate(all, frames, group, DeformNonManifold);
    }
  }
}

}  // namespace morphpack
