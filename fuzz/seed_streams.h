// The valid streams the fuzz targets start from, made from the project's own generated
// samples (MakeSampleSequence + Encode): shared by the seed generator (make_seeds.cpp) and by
// fuzz_sections, which mutates one section of them at a time.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <vector>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/types.hpp"

namespace morphpack_fuzz {

struct SeedStream {
  morphpack::DynamicMesh mesh;
  morphpack::EncodeResult encoded;
};

constexpr int kSeedStreamCount = 4;

// Small meshes (tens of vertices, a handful of frames) so that one decode costs well under
// a millisecond; fixed-rate encoding with a few levels, so that every section kind exists.
// With `connectivity`, the triangle list is in the stream (EncoderOptions::
// connectivity_in_stream: HEADER flag bit 0, a CONNECTIVITY section after the HEADER, spec
// A.15); mesh is then renumbered to the stream's vertex order and its triangles are the
// decoder's, and mpk_decoder_create takes no triangle list.
// With `static_tables`, the stream uses static-table coding (bitstream 1.2, spec A.16).
inline SeedStream MakeSeedStream(int i, bool connectivity = false, bool static_tables = false) {
  using morphpack::SampleShape;
  static const SampleShape kShapes[kSeedStreamCount] = {SampleShape::kBlob, SampleShape::kSheet,
                                                        SampleShape::kComponents, SampleShape::kNonManifold};
  SeedStream s;
  s.mesh = morphpack::MakeSampleSequence(kShapes[i % kSeedStreamCount], 4, 6);
  morphpack::EncoderOptions o;
  o.rate_control = morphpack::EncoderOptions::RateControl::kFixed;
  o.basis_count = 3;
  o.step = 0.0;
  o.max_levels = 3;
  o.connectivity_in_stream = connectivity;
  o.static_tables = static_tables;
  morphpack::Status st = morphpack::Encode(s.mesh, o, &s.encoded);
  if (!st.ok()) {
    std::fprintf(stderr, "seed stream %d%s: %s\n", i, connectivity ? " (connectivity)" : "", st.message.c_str());
    std::abort();
  }
  if (connectivity) {
    // The mesh as the stream numbers it (positions reordered like the encoder did).
    morphpack::DynamicMesh r = s.mesh;
    const std::vector<uint32_t>& order = s.encoded.vertex_order;
    for (uint32_t f = 0; f < s.mesh.frame_count; ++f) {
      for (uint32_t v = 0; v < s.mesh.vertex_count; ++v) {
        for (int a = 0; a < 3; ++a) r.frame(f)[3 * size_t(order[v]) + size_t(a)] = s.mesh.frame(f)[3 * size_t(v) + size_t(a)];
      }
    }
    r.triangles = s.encoded.triangles;
    s.mesh = std::move(r);
  }
  return s;
}

}  // namespace morphpack_fuzz
