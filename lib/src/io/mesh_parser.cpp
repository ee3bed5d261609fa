// OBJ and OFF parsing (the formats and their error messages are described at the top of
// frame_sequence.cpp): one file's positions and triangles, every error "PATH:LINE: what".
#include "io/mesh_parser.h"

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

namespace morphpack {
namespace io_detail {

namespace fs = std::filesystem;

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

namespace {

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

}  // namespace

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

}  // namespace io_detail
}  // namespace morphpack
