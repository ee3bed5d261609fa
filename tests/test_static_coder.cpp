// Static-table residual coding (lib/src/entropy/static_*, spec A.16; bitstream 1.2):
// the coder alone, and whole streams written with EncoderOptions::static_tables.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "bitstream/crc32.h"
#include "bitstream/section_decoder.h"
#include "entropy/static_decoder.h"
#include "entropy/static_encoder.h"
#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

// Values of every token class (A.16.3): 0 .. 7, the classes 8 .. 1023, escapes to 2^28.
std::vector<StaticSymbol> MixedSymbols(size_t n, uint32_t contexts, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<StaticSymbol> out;
  for (size_t i = 0; i < n; ++i) {
    const uint32_t c = rng() % contexts;
    int32_t v = 0;
    switch (rng() % 8) {
      case 0: case 1: case 2: v = 0; break;
      case 3: case 4: v = int32_t(rng() % 8); break;
      case 5: v = int32_t(8 + rng() % 1016); break;
      case 6: v = int32_t(1024 + rng() % 5000); break;
      default: v = int32_t(rng() % (1u << 28)); break;
    }
    if (rng() & 1) v = -v;
    // Context 0 codes only zeros: it gets no table (A.16.2).
    out.push_back({c, c == 0 ? 0 : v});
  }
  return out;
}

// A section's last four bytes made its CRC-32 again (spec A.2.2), so that an altered byte
// reaches the decoder behind it.
void Reframe(std::vector<uint8_t>* section) {
  const uint32_t crc = Crc32(section->data(), section->size() - 4);
  for (int i = 0; i < 4; ++i) (*section)[section->size() - 4 + size_t(i)] = uint8_t(crc >> (8 * i));
}

int DecodeAll(const std::vector<uint8_t>& payload, uint32_t contexts, const std::vector<StaticSymbol>& symbols,
              std::vector<int32_t>* values, std::string* message) {
  StaticDecoder dec;
  int e = dec.Init(payload.data(), payload.size(), contexts, message);
  if (e != MPK_OK) return e;
  values->clear();
  for (const StaticSymbol& s : symbols) {
    int32_t v = 0;
    if (!dec.Decode(s.context, &v)) return dec.Error(message);
    values->push_back(v);
  }
  return dec.Finish(message);
}

}  // namespace

TEST(StaticCoder, RoundTripsEveryTokenClassAndEveryCount) {
  for (size_t n : {size_t(0), size_t(1), size_t(3), size_t(4), size_t(5), size_t(1000), size_t(20000)}) {
    const std::vector<StaticSymbol> symbols = MixedSymbols(n, 9, uint32_t(n) + 7);
    const std::vector<uint8_t> payload = EncodeStatic(symbols, 9);
    std::vector<int32_t> values;
    std::string msg;
    ASSERT_EQ(DecodeAll(payload, 9, symbols, &values, &msg), MPK_OK) << n << ": " << msg;
    ASSERT_EQ(values.size(), symbols.size());
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(values[i], symbols[i].value) << "value " << i << " of " << n;
  }
}

TEST(StaticCoder, ZerosOnlyContextsCostNoTableAndSkewedOnesFewBits) {
  // 10 000 zeros in one context: one presence bit per context, no table; four states and
  // no renormalisation word (a certain token moves no state).
  std::vector<StaticSymbol> zeros(10000, StaticSymbol{3, 0});
  std::vector<uint8_t> p = EncodeStatic(zeros, 4);
  EXPECT_EQ(p.size(), 8u + 1u + 16u);  // sizes, one byte of four presence bits, four states
  // 95 % zeros, 5 % +-1: about 0.29 bits of token per value (the entropy of the mix) plus
  // a sign bit per non-zero one.
  std::mt19937 rng(5);
  std::vector<StaticSymbol> skewed;
  for (int i = 0; i < 100000; ++i) skewed.push_back({0, rng() % 20 == 0 ? ((rng() & 1) ? 1 : -1) : 0});
  p = EncodeStatic(skewed, 1);
  const double bits = 8.0 * double(p.size()) / 100000.0;
  EXPECT_LT(bits, 0.29 + 0.05 + 0.01);
  EXPECT_GT(bits, 0.29 + 0.05 - 0.02);
}

TEST(StaticCoder, EveryTruncationAndAppendedByteIsRejected) {
  const std::vector<StaticSymbol> symbols = MixedSymbols(500, 5, 11);
  const std::vector<uint8_t> payload = EncodeStatic(symbols, 5);
  std::vector<int32_t> values;
  std::string msg;
  for (size_t cut = 0; cut < payload.size(); ++cut) {
    std::vector<uint8_t> p(payload.begin(), payload.begin() + std::ptrdiff_t(cut));
    EXPECT_NE(DecodeAll(p, 5, symbols, &values, &msg), MPK_OK) << "cut at " << cut;
  }
  std::vector<uint8_t> longer = payload;
  longer.push_back(0);
  EXPECT_EQ(DecodeAll(longer, 5, symbols, &values, &msg), MPK_ERROR_TRAILING);
}

TEST(StaticCoder, CorruptTablesAndStatesAreRejectedWithTheirCause) {
  std::vector<StaticSymbol> symbols = {{1, 3}, {1, -2}, {1, 0}, {1, 9}};
  const std::vector<uint8_t> good = EncodeStatic(symbols, 2);
  std::vector<int32_t> values;
  std::string msg;
  ASSERT_EQ(DecodeAll(good, 2, symbols, &values, &msg), MPK_OK) << msg;
  // Table sizes beyond the payload.
  std::vector<uint8_t> p = good;
  p[0] = 0xFF;
  EXPECT_EQ(DecodeAll(p, 2, symbols, &values, &msg), MPK_ERROR_TRUNCATED);
  // Context 1's table present with an empty token mask: bits 0 (context 0 absent), 1
  // (context 1 present), then 16 zero bits.
  uint32_t tsize = uint32_t(good[0]);
  p = good;
  for (uint32_t i = 0; i < tsize; ++i) p[8 + i] = 0;
  p[8] = 0x40;
  EXPECT_EQ(DecodeAll(p, 2, symbols, &values, &msg), MPK_ERROR_CORRUPT);
  EXPECT_NE(msg.find("no token"), std::string::npos) << msg;
  // A state below 2^16.
  p = good;
  const size_t rans = 8 + tsize;
  std::memset(&p[rans], 0, 4);
  EXPECT_EQ(DecodeAll(p, 2, symbols, &values, &msg), MPK_ERROR_CORRUPT);
  EXPECT_NE(msg.find("2^16"), std::string::npos) << msg;
  // Decoding one value fewer than were coded leaves the states away from 2^16.
  StaticDecoder dec;
  ASSERT_EQ(dec.Init(good.data(), good.size(), 2, &msg), MPK_OK);
  int32_t v;
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(dec.Decode(1, &v));
  EXPECT_NE(dec.Finish(&msg), MPK_OK);
}

// A stream with static tables holds the same quantized coefficients as the adaptive one for
// the same basis and step without levels (the encoder makes the same choices and only codes
// them differently), and decodes through the container path and the C API.
TEST(StaticStreams, HoldTheSameCoefficientsAsTheAdaptiveStream) {
  for (SampleShape shape : {SampleShape::kBlob, SampleShape::kSheet, SampleShape::kNonManifold}) {
    for (int levels : {0, 3}) {
      DynamicMesh mesh = MakeSampleSequence(shape, 12, 16);
      EncoderOptions o;
      o.rate_control = EncoderOptions::RateControl::kFixed;
      o.basis_count = 6;
      o.step = 0.002;
      o.max_levels = levels;
      o.connectivity_in_stream = true;
      EncodeResult adaptive, fast;
      ASSERT_TRUE(Encode(mesh, o, &adaptive).ok());
      o.static_tables = true;
      ASSERT_TRUE(Encode(mesh, o, &fast).ok());
      ASSERT_EQ(adaptive.sections.size(), fast.sections.size());
      // The HEADER says version 1.2 with flag bit 1; the GROUPING is the same bytes.
      StreamHeader h;
      std::string msg;
      ASSERT_EQ(ReadHeaderSection(fast.sections[0].bytes.data(), fast.sections[0].bytes.size(), &h, &msg), MPK_OK);
      EXPECT_EQ(h.version_minor, 2);
      EXPECT_TRUE(h.has_static_tables());
      EXPECT_TRUE(h.has_connectivity());
      EXPECT_EQ(adaptive.sections[3].bytes, fast.sections[3].bytes);
      auto quantized = [&](const EncodeResult& r) {
        std::vector<uint8_t> c = PackContainer(mesh, r);
        mpk_decoder* d = nullptr;
        EXPECT_EQ(mpk_decode_container(c.data(), c.size(), &d), MPK_OK);
        mpk_info info{};
        mpk_decoder_get_info(d, &info);
        std::vector<int32_t> q(size_t(info.vertex_count) * info.basis_count);
        EXPECT_EQ(mpk_decoder_get_quantized(d, q.data(), q.size()), MPK_OK);
        mpk_decoder_destroy(d);
        return q;
      };
      DynamicMesh decoded, decoded_adaptive;
      ASSERT_TRUE(DecodeContainer(PackContainer(mesh, fast), &decoded).ok());
      ASSERT_TRUE(DecodeContainer(PackContainer(mesh, adaptive), &decoded_adaptive).ok());
      const DynamicMesh renumbered = RenumberVertices(mesh, fast.vertex_order);
      if (levels == 0) {
        EXPECT_EQ(quantized(adaptive), quantized(fast));
        EXPECT_EQ(decoded.positions, decoded_adaptive.positions);
      } else {
        // Each LEVEL section keeps the curvature correction that makes it smallest (A.12.5),
        // which can differ between the two codings, and with it the later residuals.
        const double kg = KGError(renumbered, decoded), kg_adaptive = KGError(renumbered, decoded_adaptive);
        EXPECT_NEAR(kg, kg_adaptive, 0.05 * kg_adaptive) << "levels " << levels;
      }
    }
  }
}

TEST(StaticStreams, MeetTheirKGTargetAndAreRefusedByAnOlderFlagSet) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 14, 24);
  EncoderOptions o;
  o.target_kg = 0.3;
  o.static_tables = true;
  EncodeResult r;
  ASSERT_TRUE(Encode(mesh, o, &r).ok());
  DynamicMesh d;
  ASSERT_TRUE(DecodeSections(r.sections, mesh.triangles, mesh.vertex_count, &d).ok());
  EXPECT_LE(KGError(mesh, d), 0.3);
  // A reserved flag bit (2) is still refused.
  std::vector<uint8_t> header = r.sections[0].bytes;
  header[8] |= 4;
  Reframe(&header);
  mpk_decoder* dec = nullptr;
  EXPECT_EQ(mpk_decoder_create(header.data(), header.size(), mesh.triangles.data(), mesh.triangles.size(), &dec),
            MPK_ERROR_CORRUPT);
}

// Every section of a static stream cut short, or with a byte flipped behind a recomputed
// CRC, is refused or decodes within bounds: never a crash (ASan/UBSan builds run this).
TEST(StaticStreams, DamagedSectionsAreRefusedOrBounded) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kSheet, 10, 12);
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kFixed;
  o.basis_count = 5;
  o.step = 0.003;
  o.max_levels = 2;
  o.static_tables = true;
  EncodeResult r;
  ASSERT_TRUE(Encode(mesh, o, &r).ok());
  auto run = [&](size_t which, const std::vector<uint8_t>& bytes) {
    mpk_decoder* d = nullptr;
    mpk_result res = mpk_decoder_create(r.sections[0].bytes.data(), r.sections[0].bytes.size(), mesh.triangles.data(),
                                        mesh.triangles.size(), &d);
    EXPECT_EQ(res, MPK_OK);
    for (size_t i = 1; i < r.sections.size() && res == MPK_OK; ++i) {
      const std::vector<uint8_t>& b = i == which ? bytes : r.sections[i].bytes;
      res = mpk_decoder_add_section(d, b.data(), b.size());
    }
    mpk_decoder_destroy(d);
    return res;
  };
  std::mt19937 rng(3);
  size_t refused = 0, tried = 0;
  for (size_t which = 1; which < r.sections.size(); ++which) {
    const std::vector<uint8_t>& s = r.sections[which].bytes;
    if (s[0] == kSectionGrouping) continue;
    for (size_t cut = 6; cut < s.size(); cut += 1 + s.size() / 40) {
      std::vector<uint8_t> b(s.begin(), s.begin() + std::ptrdiff_t(cut));
      Reframe(&b);
      ++tried;
      refused += run(which, b) != MPK_OK;
    }
    for (int k = 0; k < 40; ++k) {
      std::vector<uint8_t> b = s;
      b[2 + rng() % (b.size() - 6)] ^= uint8_t(1u << (rng() % 8));
      Reframe(&b);
      run(which, b);
    }
  }
  // A section cut short is always refused: the exact-consumption rules of A.16.4.
  EXPECT_EQ(refused, tried);
}
