// fuzz_connectivity: the triangle-list coder of the CONNECTIVITY section (spec/connectivity.md,
// lib/src/coding/connectivity_{encoder,decoder}.{h,cpp}) on its own.
//
// Input: byte 0 selects the mode.
// - bit 0 clear: decode. Bytes 1-2 (little endian) give V = value % 4097, bytes 3-4 T = value
//   % 8193; the rest is the payload handed to DecodeConnectivity. On success there must be
//   exactly 3T indices, each < V; on failure a message and an empty list.
// - bit 0 set: round trip. A small triangle list is built from the rest (bit 1 clear: byte 1
//   gives V = 1 + byte, then one triangle per 3 bytes, each index % V: any soup, with
//   degenerate, duplicate, non-manifold and reflected triangles; bit 1 set: a grid of
//   (2 + byte1 % 12) x (2 + byte2 % 12) vertices whose cells are kept, split either way or
//   flipped by 2 bits each from the following bytes, then extra soup triangles from what is
//   left). EncodeConnectivity must accept it, new_from_old must be a permutation of [0, V),
//   the encoder's `triangles` must be the input's oriented triangles (up to rotation) under
//   the permutation, and DecodeConnectivity on the encoder's bytes must give exactly
//   `triangles`.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coding/connectivity_decoder.h"
#include "coding/connectivity_encoder.h"
#include "fuzz_query.h"

namespace {

using morphpack_fuzz::Check;

void FuzzDecode(const uint8_t* data, size_t size) {
  if (size < 5) return;
  const uint32_t V = uint32_t(data[1] | (data[2] << 8)) % 4097;
  const uint32_t T = uint32_t(data[3] | (data[4] << 8)) % 8193;
  std::vector<uint32_t> tris{1, 2, 3};  // must be replaced
  std::string msg;
  // Copy the payload to its own exactly sized buffer so that ASan sees any over-read.
  std::vector<uint8_t> payload(data + 5, data + size);
  const bool ok = morphpack::DecodeConnectivity(payload.empty() ? nullptr : payload.data(), payload.size(), V, T,
                                                &tris, &msg);
  if (!ok) {
    Check(!msg.empty());
    Check(tris.empty());
    return;
  }
  Check(tris.size() == size_t(T) * 3);
  for (uint32_t i : tris) Check(i < V);
  // Deterministic.
  std::vector<uint32_t> again;
  Check(morphpack::DecodeConnectivity(payload.empty() ? nullptr : payload.data(), payload.size(), V, T, &again,
                                      &msg));
  Check(again == tris);
}

// A triangle rotated so that its smallest index comes first (orientation kept).
std::array<uint32_t, 3> Canonical(uint32_t x, uint32_t y, uint32_t z) {
  if (y < x && y <= z) return {y, z, x};
  if (z < x && z < y) return {z, x, y};
  return {x, y, z};
}

void FuzzRoundTrip(const uint8_t* data, size_t size) {
  if (size < 3) return;
  const bool grid = (data[0] & 2) != 0;
  uint32_t V = 0;
  std::vector<uint32_t> in;
  size_t pos;
  if (!grid) {
    V = 1u + data[1];
    pos = 2;
  } else {
    const uint32_t w = 2 + data[1] % 12, h = 2 + data[2] % 12;
    V = w * h;
    pos = 3;
    uint32_t bits = 0;
    int have = 0;
    for (uint32_t y = 0; y + 1 < h; ++y) {
      for (uint32_t x = 0; x + 1 < w; ++x) {
        if (have < 2) {
          bits = pos < size ? data[pos++] : 0x55;
          have = 8;
        }
        const uint32_t mode = bits & 3;
        bits >>= 2;
        have -= 2;
        const uint32_t a = y * w + x, b = a + 1, c = a + w, d = c + 1;
        switch (mode) {
          case 0: in.insert(in.end(), {a, b, d, a, d, c}); break;
          case 1: in.insert(in.end(), {a, b, c, b, d, c}); break;
          case 2: in.insert(in.end(), {a, b, d}); break;               // half a cell: a hole
          default: in.insert(in.end(), {a, d, b, a, d, c}); break;     // one triangle reflected
        }
      }
    }
  }
  for (; pos + 3 <= size && in.size() < 3 * 1024; pos += 3) {
    for (int k = 0; k < 3; ++k) in.push_back(data[pos + size_t(k)] % V);
  }
  const uint32_t T = uint32_t(in.size() / 3);

  morphpack::ConnectivityEncoding ce;
  morphpack::Status st = morphpack::EncodeConnectivity(V, in, &ce);
  Check(st.ok());

  // new_from_old is a permutation of [0, V).
  Check(ce.new_from_old.size() == V);
  std::vector<uint8_t> seen(V, 0);
  for (uint32_t n : ce.new_from_old) {
    Check(n < V);
    Check(!seen[n]);
    seen[n] = 1;
  }
  // The encoder's triangles are the input's, renumbered, reordered, rotated, never reflected.
  Check(ce.triangles.size() == in.size());
  std::vector<std::array<uint32_t, 3>> want, got;
  for (uint32_t t = 0; t < T; ++t) {
    const uint32_t* v = &in[size_t(t) * 3];
    want.push_back(Canonical(ce.new_from_old[v[0]], ce.new_from_old[v[1]], ce.new_from_old[v[2]]));
    const uint32_t* u = &ce.triangles[size_t(t) * 3];
    got.push_back(Canonical(u[0], u[1], u[2]));
  }
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  Check(want == got);

  // The decoder reproduces exactly the encoder's triangles.
  std::vector<uint32_t> dec;
  std::string msg;
  const bool ok = morphpack::DecodeConnectivity(ce.bytes.empty() ? nullptr : ce.bytes.data(), ce.bytes.size(), V,
                                                T, &dec, &msg);
  Check(ok);
  Check(dec == ce.triangles);
  // Encoding is deterministic.
  morphpack::ConnectivityEncoding ce2;
  Check(morphpack::EncodeConnectivity(V, in, &ce2).ok());
  Check(ce2.bytes == ce.bytes && ce2.new_from_old == ce.new_from_old && ce2.triangles == ce.triangles);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  if (data[0] & 1) {
    FuzzRoundTrip(data, size);
  } else {
    FuzzDecode(data, size);
  }
  return 0;
}
