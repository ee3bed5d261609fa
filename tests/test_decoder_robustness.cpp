// The decoder on hostile bytes (lib/src/decoder): every truncation, every altered byte,
// altered bytes behind a recomputed CRC (to reach the inner decoders), sections out of order,
// trailing bytes, a future version, absurd declared sizes. Run under ASan/UBSan in CI.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include "bitstream/crc32.h"
#include "bitstream/section_encoder.h"
#include "coding/grouping_shared.h"
#include "entropy/range_encoder.h"
#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

struct Fixture {
  DynamicMesh mesh;
  EncodeResult encoded;
};

const Fixture& Stream() {
  static Fixture f = [] {
    Fixture x;
    x.mesh = MakeSampleSequence(SampleShape::kBlob, 10, 8);
    EncoderOptions o;
    o.rate_control = EncoderOptions::RateControl::kFixed;
    o.basis_count = 5;
    o.step = 0.003;
    o.max_levels = 3;
    Status st = Encode(x.mesh, o, &x.encoded);
    EXPECT_TRUE(st.ok()) << st.message;
    return x;
  }();
  return f;
}

void RefreshCrc(std::vector<uint8_t>* s) {
  uint32_t c = Crc32(s->data(), s->size() - 4);
  for (int i = 0; i < 4; ++i) (*s)[s->size() - 4 + size_t(i)] = uint8_t(c >> (8 * i));
}

// Decodes with section `which` replaced; returns the first failing result (or MPK_OK).
mpk_result DecodeWith(size_t which, const std::vector<uint8_t>& replacement) {
  const Fixture& f = Stream();
  const auto& secs = f.encoded.sections;
  const std::vector<uint8_t>& header = which == 0 ? replacement : secs[0].bytes;
  mpk_decoder* d = nullptr;
  mpk_result r = mpk_decoder_create(header.data(), header.size(), f.mesh.triangles.data(), f.mesh.triangles.size(), &d);
  if (r != MPK_OK) {
    EXPECT_EQ(d, nullptr);
    return r;
  }
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  for (size_t i = 1; i < secs.size(); ++i) {
    const auto& bytes = i == which ? replacement : secs[i].bytes;
    r = mpk_decoder_add_section(d, bytes.data(), bytes.size());
    if (r != MPK_OK) {
      // A failed section leaves the decoder usable: the real one is still accepted (when
      // everything before it was genuine; a corrupted earlier section may have decoded).
      if (i == which) {
        EXPECT_EQ(mpk_decoder_add_section(d, secs[i].bytes.data(), secs[i].bytes.size()), MPK_OK)
            << "section " << i << " after failure " << r << ": " << mpk_decoder_last_message(d);
      }
      return r;
    }
  }
  std::vector<float> pos(size_t(f.mesh.vertex_count) * 3);
  EXPECT_EQ(mpk_decoder_get_positions(d, 0, pos.data(), 3), MPK_OK);
  return MPK_OK;
}

}  // namespace

TEST(DecoderRobustness, TheUnalteredStreamDecodes) {
  for (size_t i = 0; i < Stream().encoded.sections.size(); ++i) {
    EXPECT_EQ(DecodeWith(i, Stream().encoded.sections[i].bytes), MPK_OK) << i;
  }
}

TEST(DecoderRobustness, EveryPrefixOfEverySectionIsAnError) {
  const auto& secs = Stream().encoded.sections;
  for (size_t i = 0; i < secs.size(); ++i) {
    for (size_t cut = 0; cut < secs[i].bytes.size(); ++cut) {
      std::vector<uint8_t> prefix(secs[i].bytes.begin(), secs[i].bytes.begin() + std::ptrdiff_t(cut));
      EXPECT_NE(DecodeWith(i, prefix), MPK_OK) << "section " << i << " cut at " << cut;
    }
  }
}

TEST(DecoderRobustness, EveryPrefixBehindAValidCrcIsAnError) {
  // Cut the payload, then re-frame it with a correct CRC: the inner decoders must notice.
  const auto& secs = Stream().encoded.sections;
  for (size_t i = 0; i < secs.size(); ++i) {
    const auto& s = secs[i].bytes;
    for (size_t cut = 2; cut + 4 < s.size(); ++cut) {
      std::vector<uint8_t> payload(s.begin() + 2, s.begin() + std::ptrdiff_t(cut));
      auto framed = FrameSection(s[0], s[1], payload);
      EXPECT_NE(DecodeWith(i, framed), MPK_OK) << "section " << i << " payload cut at " << cut;
    }
  }
}

TEST(DecoderRobustness, EverySingleByteChangeIsDetected) {
  const auto& secs = Stream().encoded.sections;
  for (size_t i = 0; i < secs.size(); ++i) {
    for (size_t b = 0; b < secs[i].bytes.size(); ++b) {
      auto copy = secs[i].bytes;
      copy[b] ^= 0x5A;
      EXPECT_NE(DecodeWith(i, copy), MPK_OK) << "section " << i << " byte " << b;
    }
  }
}

TEST(DecoderRobustness, RandomCorruptionBehindAValidCrcNeverCrashes) {
  // Outcome may be an error or a (wrong) decode; what is tested is that nothing reads out
  // of bounds or hangs (the sanitizer build checks the memory side).
  const auto& secs = Stream().encoded.sections;
  std::mt19937 rng(11);
  int errors = 0, total = 0;
  for (size_t i = 1; i < secs.size(); ++i) {
    for (int trial = 0; trial < 150; ++trial) {
      auto copy = secs[i].bytes;
      std::uniform_int_distribution<size_t> pos(2, copy.size() - 5);
      int flips = 1 + trial % 4;
      for (int k = 0; k < flips; ++k) copy[pos(rng)] ^= uint8_t(1u << (rng() % 8));
      RefreshCrc(&copy);
      errors += DecodeWith(i, copy) != MPK_OK ? 1 : 0;
      ++total;
    }
  }
  std::printf("corruptions behind a valid CRC reported as errors: %d of %d\n", errors, total);
  EXPECT_GT(errors, total / 4);
}

TEST(DecoderRobustness, TrailingBytesInASectionAreRejected) {
  const auto& secs = Stream().encoded.sections;
  for (size_t i = 1; i < secs.size(); ++i) {
    std::vector<uint8_t> payload(secs[i].bytes.begin() + 2, secs[i].bytes.end() - 4);
    payload.push_back(0);
    EXPECT_EQ(DecodeWith(i, FrameSection(secs[i].bytes[0], secs[i].bytes[1], payload)), MPK_ERROR_TRAILING) << i;
  }
}

TEST(DecoderRobustness, SectionsOutOfOrderAreRejected) {
  const Fixture& f = Stream();
  const auto& secs = f.encoded.sections;
  mpk_decoder* d = nullptr;
  ASSERT_EQ(mpk_decoder_create(secs[0].bytes.data(), secs[0].bytes.size(), f.mesh.triangles.data(),
                               f.mesh.triangles.size(), &d),
            MPK_OK);
  std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
  EXPECT_EQ(mpk_decoder_add_section(d, secs[2].bytes.data(), secs[2].bytes.size()), MPK_ERROR_ORDER);
  EXPECT_NE(std::string(mpk_decoder_last_message(d)), "");
  EXPECT_EQ(mpk_decoder_get_positions(d, 0, nullptr, 3), MPK_ERROR_ORDER);
  ASSERT_EQ(mpk_decoder_add_section(d, secs[1].bytes.data(), secs[1].bytes.size()), MPK_OK);
  ASSERT_EQ(mpk_decoder_add_section(d, secs[2].bytes.data(), secs[2].bytes.size()), MPK_OK);
  ASSERT_EQ(mpk_decoder_add_section(d, secs[3].bytes.data(), secs[3].bytes.size()), MPK_OK);
  if (secs.size() > 5) {
    // LEVEL 1 before LEVEL n.
    EXPECT_EQ(mpk_decoder_add_section(d, secs.back().bytes.data(), secs.back().bytes.size()), MPK_ERROR_ORDER);
  }
}

TEST(DecoderRobustness, FutureVersionIsRejectedWithItsOwnCode) {
  auto h = Stream().encoded.sections[0].bytes;
  h[2 + 4] = 2;  // version_major after the type, index and magic bytes
  RefreshCrc(&h);
  EXPECT_EQ(DecodeWith(0, h), MPK_ERROR_VERSION);
  mpk_info info;
  EXPECT_EQ(mpk_read_header(h.data(), h.size(), &info), MPK_ERROR_VERSION);
}

TEST(DecoderRobustness, WrongTrianglesAndNullArgumentsAreErrors) {
  const Fixture& f = Stream();
  const auto& h = f.encoded.sections[0].bytes;
  mpk_decoder* d = nullptr;
  EXPECT_EQ(mpk_decoder_create(h.data(), h.size(), f.mesh.triangles.data(), f.mesh.triangles.size() - 3, &d),
            MPK_ERROR_TOPOLOGY);
  auto bad = f.mesh.triangles;
  bad[4] = f.mesh.vertex_count;
  EXPECT_EQ(mpk_decoder_create(h.data(), h.size(), bad.data(), bad.size(), &d), MPK_ERROR_TOPOLOGY);
  EXPECT_EQ(d, nullptr);
  EXPECT_EQ(mpk_decoder_create(nullptr, 0, nullptr, 0, &d), MPK_ERROR_ARGUMENT);
  EXPECT_EQ(mpk_decoder_create(h.data(), h.size(), f.mesh.triangles.data(), f.mesh.triangles.size(), nullptr),
            MPK_ERROR_ARGUMENT);
  EXPECT_EQ(mpk_decoder_add_section(nullptr, h.data(), h.size()), MPK_ERROR_ARGUMENT);
  EXPECT_EQ(mpk_read_header(h.data(), h.size(), nullptr), MPK_ERROR_ARGUMENT);
  EXPECT_STREQ(mpk_result_string(MPK_ERROR_CHECKSUM), "section checksum mismatch");
}

TEST(DecoderRobustness, ContainerCutAtAnyLengthIsAnError) {
  const Fixture& f = Stream();
  auto bytes = PackContainer(f.mesh, f.encoded);
  mpk_decoder* d = nullptr;
  ASSERT_EQ(mpk_decode_container(bytes.data(), bytes.size(), &d), MPK_OK);
  mpk_decoder_destroy(d);
  for (size_t cut = 0; cut < bytes.size(); cut += 1 + cut / 64) {
    EXPECT_NE(mpk_decode_container(bytes.data(), cut, &d), MPK_OK) << cut;
    EXPECT_EQ(d, nullptr);
  }
  bytes.push_back(0);
  EXPECT_EQ(mpk_decode_container(bytes.data(), bytes.size(), &d), MPK_ERROR_TRAILING);
}

TEST(DecoderRobustness, AFailedLevelSectionLeavesTheCoefficientsAsTheyWere) {
  // LEVEL sections decode in place and restore the rows they wrote when they fail (spec
  // A.8.4: a section that fails leaves the decoder as it was). For each LEVEL section: the
  // state after a corrupt copy (its payload cut behind a valid CRC) must equal the state
  // before it, and the genuine section must then give the clean decode's final values.
  const Fixture& f = Stream();
  const auto& secs = f.encoded.sections;
  const uint32_t V = f.mesh.vertex_count;
  auto quantized = [&](mpk_decoder* d) {
    mpk_info info;
    EXPECT_EQ(mpk_decoder_get_info(d, &info), MPK_OK);
    std::vector<int32_t> q(size_t(V) * info.basis_count);
    EXPECT_EQ(mpk_decoder_get_quantized(d, q.data(), q.size()), MPK_OK);
    return q;
  };
  auto open = [&]() {
    mpk_decoder* d = nullptr;
    EXPECT_EQ(mpk_decoder_create(secs[0].bytes.data(), secs[0].bytes.size(), f.mesh.triangles.data(),
                                 f.mesh.triangles.size(), &d),
              MPK_OK);
    return std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)>(d, mpk_decoder_destroy);
  };
  auto clean = open();
  for (size_t i = 1; i < secs.size(); ++i) {
    ASSERT_EQ(mpk_decoder_add_section(clean.get(), secs[i].bytes.data(), secs[i].bytes.size()), MPK_OK);
  }
  const std::vector<int32_t> expected = quantized(clean.get());
  size_t level_sections = 0;
  for (size_t which = 1; which < secs.size(); ++which) {
    if (secs[which].bytes[0] != kSectionLevel) continue;
    ++level_sections;
    auto d = open();
    for (size_t i = 1; i < which; ++i) {
      ASSERT_EQ(mpk_decoder_add_section(d.get(), secs[i].bytes.data(), secs[i].bytes.size()), MPK_OK);
    }
    const std::vector<int32_t> before = quantized(d.get());
    const auto& s = secs[which].bytes;
    // Cut late in the payload, so that most of the level's vertices are written first.
    std::vector<uint8_t> payload(s.begin() + 2, s.end() - 4 - std::ptrdiff_t((s.size() - 6) / 8));
    const auto cut = FrameSection(s[0], s[1], payload);
    ASSERT_NE(mpk_decoder_add_section(d.get(), cut.data(), cut.size()), MPK_OK) << "section " << which;
    EXPECT_EQ(quantized(d.get()), before) << "section " << which;
    for (size_t i = which; i < secs.size(); ++i) {
      ASSERT_EQ(mpk_decoder_add_section(d.get(), secs[i].bytes.data(), secs[i].bytes.size()), MPK_OK);
    }
    EXPECT_EQ(quantized(d.get()), expected) << "section " << which;
  }
  EXPECT_GE(level_sections, 1u);  // the fixture asks for up to 3 levels
}

// K = 0 is valid (spec A.1.1) and so is a LEVEL correction alpha = 1 .. 4 (A.8.3): with no
// coefficient there is nothing to correct. The curvature correction's Laplacian cache divided
// by K, so such a stream crashed the decoder (SIGFPE; found by the conformance vector k0).
TEST(DecoderRobustness, NoBasisVectorsAndACurvatureCorrectionDecode) {
  // The octahedron of spec A.6.3; step 1 removes vertex 0 (bit 1), keeps vertex 5 (bit 0).
  const std::vector<uint32_t> tri = {0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1, 5, 2, 1, 5, 3, 2, 5, 4, 3, 5, 1, 4};
  StreamHeader h;
  h.vertex_count = 6;
  h.triangle_count = 8;
  h.frame_count = 2;
  h.basis_count = 0;
  h.level_count = 1;
  h.step = 0.25f;
  h.level_vertex_counts = {1};
  std::vector<std::vector<uint8_t>> sections = {WriteHeaderSection(h)};
  ByteWriter basis;
  basis.F32(0.5f);
  basis.U8(0);
  {
    std::vector<uint8_t> values;
    RangeEncoder enc(&values);
    IntegerContext ctx;  // vector class 0, previous class 0: the mean's values, all 0 but one
    for (int i = 0; i < 6; ++i) EncodeInteger(&enc, &ctx, i == 3 ? 5 : 0);
    enc.Finish();
    basis.Append(values);
  }
  sections.push_back(FrameSection(kSectionBasis, 0, basis.bytes));
  {
    std::vector<uint8_t> bits;
    RangeEncoder enc(&bits);
    BitModel models[kGroupingContexts];
    enc.Encode(&models[GroupingContext(1, 4)], 1);
    enc.Encode(&models[GroupingContext(1, 4)], 0);
    enc.Finish();
    sections.push_back(FrameSection(kSectionGrouping, 0, bits));
  }
  std::vector<uint8_t> empty;
  {
    RangeEncoder enc(&empty);
    enc.Finish();
  }
  sections.push_back(FrameSection(kSectionCoarse, 0, empty));
  for (uint8_t alpha = 0; alpha <= 4; ++alpha) {
    SCOPED_TRACE(int(alpha));
    ByteWriter level;
    level.U8(alpha);
    level.Append(empty);
    mpk_decoder* d = nullptr;
    ASSERT_EQ(mpk_decoder_create(sections[0].data(), sections[0].size(), tri.data(), tri.size(), &d), MPK_OK);
    std::unique_ptr<mpk_decoder, void (*)(mpk_decoder*)> guard(d, mpk_decoder_destroy);
    for (size_t i = 1; i < sections.size(); ++i) {
      ASSERT_EQ(mpk_decoder_add_section(d, sections[i].data(), sections[i].size()), MPK_OK) << mpk_decoder_last_message(d);
    }
    const auto level_section = FrameSection(kSectionLevel, 1, level.bytes);
    ASSERT_EQ(mpk_decoder_add_section(d, level_section.data(), level_section.size()), MPK_OK) << mpk_decoder_last_message(d);
    EXPECT_EQ(mpk_decoder_levels_refined(d), 1u);
    // Every vertex follows the mean: x of frame 1 is 5 * 0.5.
    float xyz[18];
    ASSERT_EQ(mpk_decoder_get_positions(d, 1, xyz, 3), MPK_OK);
    for (int v = 0; v < 6; ++v) {
      EXPECT_EQ(xyz[3 * v], 0.0f);
      EXPECT_EQ(xyz[3 * v + 1], 2.5f);
    }
  }
}

TEST(DecoderApi, EveryResultHasItsEnumeratorNameAndADescription) {
  const std::pair<mpk_result, const char*> all[] = {
      {MPK_OK, "MPK_OK"}, {MPK_ERROR_ARGUMENT, "MPK_ERROR_ARGUMENT"}, {MPK_ERROR_TRUNCATED, "MPK_ERROR_TRUNCATED"},
      {MPK_ERROR_MAGIC, "MPK_ERROR_MAGIC"}, {MPK_ERROR_VERSION, "MPK_ERROR_VERSION"},
      {MPK_ERROR_CHECKSUM, "MPK_ERROR_CHECKSUM"}, {MPK_ERROR_CORRUPT, "MPK_ERROR_CORRUPT"},
      {MPK_ERROR_TOPOLOGY, "MPK_ERROR_TOPOLOGY"}, {MPK_ERROR_LIMIT, "MPK_ERROR_LIMIT"},
      {MPK_ERROR_TRAILING, "MPK_ERROR_TRAILING"}, {MPK_ERROR_ORDER, "MPK_ERROR_ORDER"},
      {MPK_ERROR_MEMORY, "MPK_ERROR_MEMORY"}};
  for (const auto& [code, name] : all) {
    EXPECT_STREQ(mpk_result_name(code), name);
    EXPECT_STRNE(mpk_result_string(code), "unknown result code") << name;
  }
  EXPECT_STREQ(mpk_result_name(static_cast<mpk_result>(-77)), "MPK_ERROR_UNKNOWN");
}
