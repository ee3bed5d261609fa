// The valid streams the fuzz targets start from, made from the project's own generated
// samples (MakeSampleSequence + Encode): shared by the seed generator (make_seeds.cpp) and by
// fuzz_sections, which mutates one section of them at a time.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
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
inline SeedStream MakeSeedStream(int i) {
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
  morphpack::Status st = morphpack::Encode(s.mesh, o, &s.encoded);
  if (!st.ok()) {
    std::fprintf(stderr, "seed stream %d: %s\n", i, st.message.c_str());
    std::abort();
  }
  return s;
}

}  // namespace morphpack_fuzz
