// fuzz_roundtrip: a small dynamic mesh built from the fuzzer's bytes (3..27 vertices, 2..6
// frames, finite coordinates; either a grid's connectivity or arbitrary triangles, so that
// degenerate, duplicate and non-manifold triangles occur), encoded at a fixed rate and by a
// target KG error. Any violation of these aborts:
//   - Encode is deterministic: the same mesh and options give the same bytes;
//   - a stream the encoder wrote decodes (DecodeSections and the container path alike, with
//     the same positions), with finite positions;
//   - kTargetKG: the decoded result's KG error (morphpack::KGError) is within the target.
//
// Input layout: [0] vertex count / mode, [1] frame count, [2] triangle count or grid shape,
// [3] options (basis count, step, level count, KG target), then triangle indices (arbitrary
// mode), then coordinates, one signed byte each; missing bytes come from a fixed generator
// so that short inputs still make a moving mesh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "morphpack/encoder.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"
#include "morphpack/types.hpp"

namespace {

struct Input {
  const uint8_t* p;
  size_t n;
  size_t pos = 0;
  uint32_t lcg = 12345;
  uint8_t Next() {
    if (pos < n) return p[pos++];
    lcg = lcg * 1103515245u + 12345u;
    return uint8_t(lcg >> 16);
  }
};

[[noreturn]] void Fail(const char* what, double a = 0, double b = 0) {
  std::fprintf(stderr, "fuzz_roundtrip: %s (%g, %g)\n", what, a, b);
  std::abort();
}

bool EncodeTwice(const morphpack::DynamicMesh& m, const morphpack::EncoderOptions& o,
            morphpack::EncodeResult* out) {
  morphpack::Status st = morphpack::Encode(m, o, out);
  morphpack::EncodeResult again;
  morphpack::Status st2 = morphpack::Encode(m, o, &again);
  if (st.ok() != st2.ok() || st.message != st2.message) Fail("Encode status differs between two runs");
  if (!st.ok()) {
    if (st.message.empty()) Fail("Encode error without a message");
    return false;
  }
  if (out->sections.size() != again.sections.size()) Fail("Encode section count differs between two runs");
  for (size_t i = 0; i < out->sections.size(); ++i) {
    if (out->sections[i].bytes != again.sections[i].bytes) Fail("Encode is not deterministic: section", double(i));
  }
  return true;
}

morphpack::DynamicMesh Decode(const morphpack::DynamicMesh& m, const morphpack::EncodeResult& r) {
  morphpack::DynamicMesh dec;
  morphpack::Status st = morphpack::DecodeSections(r.sections, m.triangles, m.vertex_count, &dec);
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    Fail("DecodeSections rejects the encoder's own stream");
  }
  if (dec.vertex_count != m.vertex_count || dec.frame_count != m.frame_count ||
      dec.positions.size() != m.positions.size()) {
    Fail("decoded mesh has another shape");
  }
  for (float v : dec.positions) {
    if (!std::isfinite(v)) Fail("decoded position is not finite");
  }
  // The container path (the untrusted-input API) must agree bit for bit.
  std::vector<uint8_t> container = morphpack::PackContainer(m, r);
  morphpack::DynamicMesh dec2;
  st = morphpack::DecodeContainer(container, &dec2);
  if (!st.ok()) {
    std::fprintf(stderr, "%s\n", st.message.c_str());
    Fail("DecodeContainer rejects the encoder's own container");
  }
  if (dec2.positions != dec.positions || dec2.triangles != dec.triangles) Fail("container decode differs");
  return dec;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  Input in{data, size};
  const uint8_t b0 = in.Next(), b1 = in.Next(), b2 = in.Next(), b3 = in.Next();
  morphpack::DynamicMesh m;
  m.frame_count = 2 + b1 % 5;
  if (b0 & 0x80) {
    // Grid connectivity: w x h vertices, two triangles per cell.
    const uint32_t w = 2 + (b2 & 3), h = 2 + ((b2 >> 2) & 3);
    m.vertex_count = w * h;
    for (uint32_t y = 0; y + 1 < h; ++y) {
      for (uint32_t x = 0; x + 1 < w; ++x) {
        const uint32_t a = y * w + x, b = a + 1, c = a + w, d = c + 1;
        m.triangles.insert(m.triangles.end(), {a, b, d, a, d, c});
      }
    }
  } else {
    m.vertex_count = 3 + b0 % 14;
    uint32_t t = 1 + b2 % 24;
    const uint32_t min_t = (m.vertex_count + 2) / 3;  // V <= 3T + 3 (spec A.9)
    if (t < min_t) t = min_t;
    for (uint32_t i = 0; i < 3 * t; ++i) m.triangles.push_back(in.Next() % m.vertex_count);
  }
  // Coordinates: a rest shape and a per-frame displacement, so that the frames correlate
  // the way animation does; each a signed byte scaled to a unit-sized box.
  const uint32_t V = m.vertex_count, F = m.frame_count;
  std::vector<float> rest(size_t(V) * 3);
  for (float& r : rest) r = float(int8_t(in.Next())) / 64.0f;
  m.positions.resize(size_t(V) * F * 3);
  for (uint32_t f = 0; f < F; ++f) {
    for (size_t i = 0; i < size_t(V) * 3; ++i) {
      m.frame(f)[i] = rest[i] + float(f) * float(int8_t(in.Next())) / 512.0f;
    }
  }

  // Options from b3: basis count 1..3 (<= 3F), step 2^-(2..9), levels -1..2, KG target.
  const uint32_t K = 1 + (b3 & 3) % 3;
  const double step = std::ldexp(1.0, -int(2 + ((b3 >> 2) & 7)));
  const int levels = int((b3 >> 5) & 3) - 1;
  static const double kTargets[4] = {0.5, 2.0, 10.0, 40.0};
  const double target = kTargets[(b3 >> 4) & 3];

  // Static-table coding (bitstream 1.2, spec A.16) for both encodings when b1 bit 7 is set.
  const bool static_tables = (b1 & 0x80) != 0;
  morphpack::EncoderOptions fixed;
  fixed.static_tables = static_tables;
  fixed.rate_control = morphpack::EncoderOptions::RateControl::kFixed;
  fixed.basis_count = K;
  fixed.step = step;
  fixed.max_levels = levels;
  morphpack::EncodeResult r;
  if (EncodeTwice(m, fixed, &r)) Decode(m, r);

  morphpack::EncoderOptions kg;
  kg.static_tables = static_tables;
  kg.rate_control = morphpack::EncoderOptions::RateControl::kTargetKG;
  kg.target_kg = target;
  kg.max_levels = levels;
  if (EncodeTwice(m, kg, &r)) {
    morphpack::DynamicMesh dec = Decode(m, r);
    const double e = morphpack::KGError(m, dec);
    // KG is undefined for a mesh that does not move about its centroid (0/0).
    if (std::isfinite(e) && e > target) Fail("decoded KG error above the target", e, target);
  }
  return 0;
}
