// Range coder and section framing (lib/src/entropy/range_*, lib/src/bitstream).
#include <gtest/gtest.h>

#include <random>

#include "bitstream/crc32.h"
#include "bitstream/section_decoder.h"
#include "bitstream/section_encoder.h"
#include "entropy/range_decoder.h"
#include "entropy/range_encoder.h"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

std::vector<int32_t> SampleValues(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::geometric_distribution<int> geo(0.6);
  std::uniform_int_distribution<int> sign(0, 1), rare(0, 200);
  std::vector<int32_t> v(n);
  for (auto& x : v) {
    int m = geo(rng);
    if (rare(rng) == 0) m = (1 << 20) + rare(rng);  // exercise the Exp-Golomb escape
    x = sign(rng) ? -m : m;
  }
  v.push_back(kMaxQuantized * 3);
  v.push_back(-kMaxQuantized * 3);
  return v;
}

std::vector<uint8_t> EncodeAll(const std::vector<int32_t>& values) {
  std::vector<uint8_t> out;
  RangeEncoder enc(&out);
  IntegerContext ctx[4];
  for (size_t i = 0; i < values.size(); ++i) EncodeInteger(&enc, &ctx[i % 4], values[i]);
  enc.Finish();
  return out;
}

}  // namespace

TEST(RangeCoder, IntegersRoundTripAndConsumeExactlyTheBytesWritten) {
  auto values = SampleValues(20000, 1);
  auto bytes = EncodeAll(values);
  RangeDecoder dec(bytes.data(), bytes.size());
  IntegerContext ctx[4];
  for (size_t i = 0; i < values.size(); ++i) {
    int32_t v;
    ASSERT_TRUE(DecodeInteger(&dec, &ctx[i % 4], &v)) << i;
    ASSERT_EQ(v, values[i]) << i;
  }
  EXPECT_TRUE(dec.AtExactEnd());
}

TEST(RangeCoder, SkewedBitsCostCloseToTheirEntropy) {
  std::mt19937 rng(7);
  std::bernoulli_distribution b(0.05);
  std::vector<int> bits(100000);
  for (auto& x : bits) x = b(rng);
  std::vector<uint8_t> out;
  RangeEncoder enc(&out);
  BitModel m;
  for (int x : bits) enc.Encode(&m, x);
  enc.Finish();
  const double entropy = -(0.05 * std::log2(0.05) + 0.95 * std::log2(0.95)) * double(bits.size()) / 8.0;
  EXPECT_LT(double(out.size()), entropy * 1.04);
  RangeDecoder dec(out.data(), out.size());
  BitModel d;
  for (int x : bits) ASSERT_EQ(dec.Decode(&d), x);
  EXPECT_TRUE(dec.AtExactEnd());
}

TEST(RangeCoder, EveryTruncationIsDetected) {
  auto values = SampleValues(500, 2);
  auto bytes = EncodeAll(values);
  for (size_t cut = 0; cut < bytes.size(); ++cut) {
    std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + std::ptrdiff_t(cut));
    RangeDecoder dec(prefix.data(), prefix.size());
    IntegerContext ctx[4];
    bool ok = true;
    for (size_t i = 0; i < values.size() && ok; ++i) {
      int32_t v;
      ok = DecodeInteger(&dec, &ctx[i % 4], &v);
    }
    EXPECT_FALSE(ok && dec.AtExactEnd()) << "prefix of " << cut << " bytes decoded as complete";
  }
}

TEST(RangeCoder, TrailingBytesAreDetected) {
  auto values = SampleValues(100, 3);
  auto bytes = EncodeAll(values);
  bytes.push_back(0);
  RangeDecoder dec(bytes.data(), bytes.size());
  IntegerContext ctx[4];
  for (size_t i = 0; i < values.size(); ++i) {
    int32_t v;
    ASSERT_TRUE(DecodeInteger(&dec, &ctx[i % 4], &v));
  }
  EXPECT_FALSE(dec.AtExactEnd());
  EXPECT_FALSE(dec.Failed());
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(Crc32(reinterpret_cast<const uint8_t*>(s), 9), 0xCBF43926u);
}

// Crc32 folds eight bytes at a time; the bitwise definition of spec A.2.2, one bit at a
// time, must agree on every length and alignment (the tail loop, the 8-byte blocks, both).
TEST(Crc32, AgreesWithTheBitwiseDefinitionOnEveryLengthAndOffset) {
  std::vector<uint8_t> bytes(300);
  uint32_t x = 1;
  for (uint8_t& b : bytes) {
    x = x * 1103515245u + 12345u;
    b = uint8_t(x >> 16);
  }
  auto bitwise = [](const uint8_t* p, size_t n) {
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; ++i) {
      c ^= p[i];
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
  };
  for (size_t offset = 0; offset < 8; ++offset) {
    for (size_t n = 0; offset + n <= bytes.size(); n += (n < 40 ? 1 : 37)) {
      ASSERT_EQ(Crc32(bytes.data() + offset, n), bitwise(bytes.data() + offset, n)) << "offset " << offset << ", length " << n;
    }
  }
}

TEST(Sections, FramingDetectsAnyAlteredByte) {
  std::vector<uint8_t> payload = {1, 2, 3, 4, 5, 6, 7, 8};
  auto framed = FrameSection(kSectionCoarse, 0, payload);
  SectionView view;
  std::string msg;
  ASSERT_EQ(ParseSection(framed.data(), framed.size(), &view, &msg), MPK_OK);
  EXPECT_EQ(view.payload_size, payload.size());
  for (size_t i = 0; i < framed.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto copy = framed;
      copy[i] ^= uint8_t(1u << bit);
      EXPECT_NE(ParseSection(copy.data(), copy.size(), &view, &msg), MPK_OK) << "byte " << i << " bit " << bit;
    }
  }
}

TEST(Sections, HeaderRoundTripsAndRejectsAFutureVersion) {
  StreamHeader h;
  h.vertex_count = 100;
  h.triangle_count = 196;
  h.frame_count = 10;
  h.basis_count = 8;
  h.level_count = 2;
  h.step = 0.125f;
  h.level_vertex_counts = {30, 10};
  auto bytes = WriteHeaderSection(h);
  StreamHeader back;
  std::string msg;
  ASSERT_EQ(ReadHeaderSection(bytes.data(), bytes.size(), &back, &msg), MPK_OK) << msg;
  EXPECT_EQ(back.vertex_count, 100u);
  EXPECT_EQ(back.level_vertex_counts, h.level_vertex_counts);
  h.version_major = 2;
  auto future = WriteHeaderSection(h);
  EXPECT_EQ(ReadHeaderSection(future.data(), future.size(), &back, &msg), MPK_ERROR_VERSION);
  EXPECT_NE(msg.find("version 2"), std::string::npos) << msg;
}

TEST(Sections, HeaderDeclaringHugeCountsIsRejectedBeforeAllocation) {
  StreamHeader h;
  h.vertex_count = 1000000000u;
  h.triangle_count = 1;
  h.frame_count = 10;
  h.basis_count = 8;
  h.step = 1.0f;
  auto bytes = WriteHeaderSection(h);
  StreamHeader back;
  std::string msg;
  EXPECT_EQ(ReadHeaderSection(bytes.data(), bytes.size(), &back, &msg), MPK_ERROR_LIMIT);
  h.vertex_count = 100;
  h.basis_count = 1000;  // more than 3F
  bytes = WriteHeaderSection(h);
  EXPECT_EQ(ReadHeaderSection(bytes.data(), bytes.size(), &back, &msg), MPK_ERROR_LIMIT);
}
