// Encoder and decoder together (lib/src/encoder, lib/src/decoder): round trips on generated
// sequences, error bounds, determinism, progressive decoding, and the shared data's target.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

struct ShapeCase {
  const char* name;
  SampleShape shape;
};
const ShapeCase kShapes[] = {{"blob", SampleShape::kBlob},
                             {"sheet", SampleShape::kSheet},
                             {"components", SampleShape::kComponents},
                             {"nonmanifold", SampleShape::kNonManifold}};

EncodeResult MustEncode(const DynamicMesh& mesh, const EncoderOptions& o) {
  EncodeResult r;
  Status st = Encode(mesh, o, &r);
  EXPECT_TRUE(st.ok()) << st.message;
  return r;
}

DynamicMesh MustDecode(const EncodeResult& r, const DynamicMesh& mesh, int levels = -1) {
  DynamicMesh out;
  Status st = DecodeSections(r.sections, mesh.triangles, mesh.vertex_count, &out, levels);
  EXPECT_TRUE(st.ok()) << st.message;
  return out;
}

}  // namespace

class ShapeRoundTrip : public ::testing::TestWithParam<ShapeCase> {};

TEST_P(ShapeRoundTrip, DecodedErrorMeetsTheRequestedKGAndMatchesTheReportedOne) {
  DynamicMesh mesh = MakeSampleSequence(GetParam().shape, 14, 24);
  ASSERT_GT(mesh.vertex_count, 50u);
  for (double target : {0.3, 1.0}) {
    EncoderOptions o;
    o.target_kg = target;
    EncodeResult r = MustEncode(mesh, o);
    DynamicMesh d = MustDecode(r, mesh);
    ASSERT_EQ(d.vertex_count, mesh.vertex_count);
    ASSERT_EQ(d.frame_count, mesh.frame_count);
    EXPECT_EQ(d.triangles, mesh.triangles);
    double kg = KGError(mesh, d);
    // The target holds for the decoded positions themselves (spec A.12.8), and the reported
    // figure is the measured one.
    EXPECT_LE(kg, target) << GetParam().name;
    EXPECT_NEAR(kg, r.stats.kg_error, 1e-9 * target);
    EXPECT_GT(kg, target * 0.5) << "search stopped far below the target";
  }
}

TEST_P(ShapeRoundTrip, MaxErrorModeMeetsTheBound) {
  DynamicMesh mesh = MakeSampleSequence(GetParam().shape, 12, 16);
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kMaxError;
  o.max_error = 0.002;
  EncodeResult r = MustEncode(mesh, o);
  ErrorReport er;
  ASSERT_TRUE(CompareSequences(mesh, MustDecode(r, mesh), &er).ok());
  EXPECT_LE(er.max_error, 0.002);
  EXPECT_NEAR(er.max_error, r.stats.max_error, 1e-12);
}

// vertex_weights (spec A.12.8): the KG target holds for the weighted error, here the mesh
// with its first 40 vertices counted five times, as the glTF writer counts a welded vertex
// for each glTF vertex it stands for; bad weights are refused.
TEST(Codec, TheKGTargetHoldsForTheWeightedError) {
  const DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 12, 16);
  EncoderOptions o;
  o.target_kg = 0.3;
  o.vertex_weights.assign(mesh.vertex_count, 1.0);
  for (uint32_t v = 0; v < 40; ++v) o.vertex_weights[v] = 5.0;
  for (bool in_stream : {false, true}) {
    o.connectivity_in_stream = in_stream;
    EncodeResult r = MustEncode(mesh, o);
    // With the triangles in the stream the decoder returns the stream's vertex order.
    DynamicMesh d;
    ASSERT_TRUE(DecodeContainer(PackContainer(mesh, r), &d).ok());
    const bool renumbered = !r.vertex_order.empty();
    std::vector<uint32_t> old_of(mesh.vertex_count);
    for (uint32_t v = 0; v < mesh.vertex_count; ++v) old_of[renumbered ? r.vertex_order[v] : v] = v;
    // The weighted KG, written out: vertex v repeated weight[v] times.
    DynamicMesh a, b;
    a.frame_count = b.frame_count = mesh.frame_count;
    for (uint32_t f = 0; f < mesh.frame_count; ++f) {
      for (uint32_t u = 0; u < mesh.vertex_count; ++u) {
        const uint32_t v = old_of[u];  // u in the decoder's order is the input's vertex v
        for (int copy = 0; copy < int(o.vertex_weights[v]); ++copy) {
          a.positions.insert(a.positions.end(), mesh.frame(f) + 3 * v, mesh.frame(f) + 3 * v + 3);
          b.positions.insert(b.positions.end(), d.frame(f) + 3 * u, d.frame(f) + 3 * u + 3);
        }
      }
    }
    a.vertex_count = b.vertex_count = uint32_t(a.positions.size() / 3 / mesh.frame_count);
    EXPECT_LE(KGError(a, b), 0.3) << (in_stream ? "connectivity in the stream" : "plain");
    EXPECT_NEAR(KGError(a, b), r.stats.kg_error, 1e-9);
  }
  EncoderOptions bad = o;
  bad.vertex_weights.pop_back();
  EncodeResult r;
  EXPECT_EQ(Encode(mesh, bad, &r).code, StatusCode::kInvalidArgument);
  bad = o;
  bad.vertex_weights[3] = -1;
  EXPECT_EQ(Encode(mesh, bad, &r).code, StatusCode::kInvalidArgument);
}

// Meshes of ten vertices, where the binary32 evaluation of the decoder weighs most against
// the encoder's binary64 error model (fuzz/README.md, F6: KG 0.500002 for a target of 0.5).
// Every target must hold for the positions the decoder returns, with no tolerance.
TEST(Codec, TinyMeshesMeetTheirKGTargetInTheDecodedPositions) {
  uint64_t seed = 12345;
  auto next = [&seed]() {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return double(seed >> 11) / double(1ull << 53);
  };
  int checked = 0;
  for (int m = 0; m < 24; ++m) {
    DynamicMesh mesh;
    mesh.vertex_count = 10;
    mesh.frame_count = 2 + uint32_t(m % 5);
    // A strip of eight triangles over the ten vertices (two rows of five).
    for (uint32_t i = 0; i < 4; ++i) mesh.triangles.insert(mesh.triangles.end(), {i, i + 1, i + 5, i + 1, i + 6, i + 5});
    // Scales from 1e-3 to 1e3, and an offset up to 300 times the motion: far from the
    // origin, binary32 positions are coarse against the error budget.
    const double scale = std::pow(10.0, double(m % 7) - 3.0);
    const double offset = m % 3 == 0 ? 0.0 : (m % 3 == 1 ? 300.0 : 3000.0);
    for (uint32_t f = 0; f < mesh.frame_count; ++f) {
      for (uint32_t v = 0; v < 10; ++v) {
        mesh.positions.push_back(float(scale * (offset + double(v % 5) + 0.3 * next())));
        mesh.positions.push_back(float(scale * (offset + double(v / 5) + 0.3 * next())));
        mesh.positions.push_back(float(scale * (offset + 0.5 * next() + 0.1 * double(f))));
      }
    }
    for (double target : {0.05, 0.5, 2.0, 7.0}) {
      EncoderOptions o;
      o.target_kg = target;
      EncodeResult r;
      Status st = Encode(mesh, o, &r);
      if (!st.ok()) {
        // A target the PCA cannot reach with this few frames is refused, never missed.
        EXPECT_EQ(st.code, StatusCode::kUnsupported) << st.message;
        continue;
      }
      const double kg = KGError(mesh, MustDecode(r, mesh));
      EXPECT_LE(kg, target) << "mesh " << m << ", target " << target;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ShapeRoundTrip, ::testing::ValuesIn(kShapes),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Codec, SameInputGivesTheSameBytes) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 12, 20);
  EncoderOptions o;
  o.target_kg = 0.4;
  EncodeResult a = MustEncode(mesh, o), b = MustEncode(mesh, o);
  ASSERT_EQ(a.sections.size(), b.sections.size());
  for (size_t i = 0; i < a.sections.size(); ++i) EXPECT_EQ(a.sections[i].bytes, b.sections[i].bytes) << i;
}

TEST(Codec, FixedBasisAndStepAreHonoured) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kSheet, 12, 20);
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kFixed;
  o.basis_count = 6;
  o.step = 0.001;
  EncodeResult r = MustEncode(mesh, o);
  mpk_info info;
  ASSERT_EQ(mpk_read_header(r.sections[0].bytes.data(), r.sections[0].bytes.size(), &info), MPK_OK);
  EXPECT_EQ(info.basis_count, 6u);
  EXPECT_FLOAT_EQ(info.coefficient_step, 0.001f);
  EXPECT_EQ(info.level_count, r.stats.level_count);
  EXPECT_EQ(r.sections.size(), 4u + info.level_count);
}

TEST(Codec, LevelsZeroIsParallelogramOnlyAndStillRoundTrips) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 14, 20);
  EncoderOptions o;
  o.target_kg = 0.5;
  o.max_levels = 0;
  EncodeResult r = MustEncode(mesh, o);
  EXPECT_EQ(r.stats.level_count, 0u);
  EXPECT_EQ(r.sections.size(), 4u);
  EXPECT_LE(KGError(mesh, MustDecode(r, mesh)), 0.5 * 1.001);
}

TEST(Codec, EveryLevelPrefixDecodesAndRefinementNeverHurts) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 18, 20);
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kFixed;
  o.basis_count = 8;
  o.step = 0.002;
  o.max_levels = 4;
  EncodeResult r = MustEncode(mesh, o);
  ASSERT_GE(r.stats.level_count, 2u) << "the sample should decimate";
  double previous = 1e300;
  size_t previous_triangles = 0;
  for (int levels = 0; levels <= int(r.stats.level_count); ++levels) {
    DynamicMesh d = MustDecode(r, mesh, levels);
    double kg = KGError(mesh, d);
    EXPECT_LE(kg, previous * 1.0001) << "level " << levels;
    EXPECT_GT(d.triangles.size(), previous_triangles);
    previous = kg;
    previous_triangles = d.triangles.size();
  }
  EXPECT_EQ(previous_triangles, mesh.triangles.size());
  EXPECT_NEAR(previous, r.stats.kg_error, 1e-4 + 1e-3 * previous);
}

TEST(Codec, ContainerRoundTrip) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kComponents, 12, 12);
  EncoderOptions o;
  o.target_kg = 0.5;
  EncodeResult r = MustEncode(mesh, o);
  auto bytes = PackContainer(mesh, r);
  DynamicMesh d;
  Status st = DecodeContainer(bytes, &d);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(d.positions, MustDecode(r, mesh).positions);
}

TEST(Codec, BadInputIsAnErrorNotACrash) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kSheet, 8, 4);
  EncodeResult r;
  DynamicMesh nan = mesh;
  nan.positions[17] = std::nanf("");
  Status st = Encode(nan, EncoderOptions{}, &r);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("not finite"), std::string::npos) << st.message;
  DynamicMesh bad_index = mesh;
  bad_index.triangles[5] = mesh.vertex_count + 3;
  st = Encode(bad_index, EncoderOptions{}, &r);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message.find("triangle 1"), std::string::npos) << st.message;
  DynamicMesh empty;
  EXPECT_FALSE(Encode(empty, EncoderOptions{}, &r).ok());
  EncoderOptions negative;
  negative.target_kg = -1;
  EXPECT_FALSE(Encode(mesh, negative, &r).ok());
}

// The paper's Table 2 point for chickenCrossing, measured on the shared data.
TEST(SharedData, ChickenCrossingBeatsThePaperAtItsKG) {
  const std::string dir = std::string(MORPHPACK_SHARED_DATA) + "/chickenCrossing.tar.xz";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data not found: " << dir;
  const std::string tmp = (std::filesystem::temp_directory_path() / "morphpack-test-chicken").string();
  if (!std::filesystem::exists(tmp + "/chickenCrossing/400.obj")) {
    std::filesystem::create_directories(tmp);
    ASSERT_EQ(std::system(("tar -xJf '" + dir + "' -C '" + tmp + "'").c_str()), 0);
  }
  DynamicMesh mesh;
  Status st = ReadFrameSequence({tmp + "/chickenCrossing"}, &mesh, 0, 350);
  ASSERT_TRUE(st.ok()) << st.message;
  ASSERT_EQ(mesh.frame_count, 350u);
  EncoderOptions o;
  o.target_kg = 0.1428;
  EncodeResult r = MustEncode(mesh, o);
  DynamicMesh d = MustDecode(r, mesh);
  double kg = KGError(mesh, d);
  long conn = DracoConnectivityBytes(mesh.triangles, mesh.vertex_count);
  ASSERT_GT(conn, 0) << "Draco is needed to count connectivity as the paper does";
  double bpfv = 8.0 * double(r.stats.total_bytes() + size_t(conn)) / (350.0 * 3030.0);
  std::printf("chickenCrossing 0:350: %.4f bpfv (with %ld bytes of connectivity), KG %.5f\n", bpfv, conn, kg);
  EXPECT_LE(kg, 0.1428);
  EXPECT_LE(bpfv, 1.2455);
}

// A vertex shared by thousands of triangles (a cone's apex) is legal input and must not make
// decimation replay or traversal quadratic (spec A.6.1, A.7.1): this runs in well under a
// second; before the hub rules it took minutes at this size.
TEST(Codec, AHubVertexOfDegreeTwentyThousandRoundTrips) {
  const uint32_t ring = 20000;
  DynamicMesh mesh;
  mesh.vertex_count = ring + 2;
  mesh.frame_count = 3;
  for (uint32_t i = 0; i < ring; ++i) {
    uint32_t a = 1 + i, b = 1 + (i + 1) % ring;
    mesh.triangles.insert(mesh.triangles.end(), {0, a, b});            // top cone
    mesh.triangles.insert(mesh.triangles.end(), {ring + 1, b, a});     // bottom cone
  }
  for (uint32_t f = 0; f < 3; ++f) {
    for (uint32_t v = 0; v < mesh.vertex_count; ++v) {
      double t = v == 0 ? 0 : (v == ring + 1 ? 0 : 2 * M_PI * (v - 1) / ring);
      float z = v == 0 ? 1.0f : (v == ring + 1 ? -1.0f : 0.0f);
      float r = (v == 0 || v == ring + 1) ? 0.0f : 1.0f + 0.1f * f;
      mesh.positions.insert(mesh.positions.end(), {r * float(std::cos(t)), r * float(std::sin(t)), z * (1 + 0.2f * f)});
    }
  }
  EncoderOptions o;
  o.rate_control = EncoderOptions::RateControl::kFixed;
  o.basis_count = 2;
  o.step = 0.001;
  EncodeResult r = MustEncode(mesh, o);
  DynamicMesh d = MustDecode(r, mesh);
  EXPECT_LT(KGError(mesh, d), 5.0);
}

// The triangle list in the stream (spec A.15): for every sample shape, with and without
// levels, the decoder rebuilds the renumbered mesh exactly and the error equals that of the
// same encode on the input order.
TEST_P(ShapeRoundTrip, ConnectivityInTheStreamRoundTripsInTheStreamOrder) {
  DynamicMesh mesh = MakeSampleSequence(GetParam().shape, 14, 16);
  for (int levels : {0, 3}) {
    EncoderOptions o;
    o.rate_control = EncoderOptions::RateControl::kFixed;
    o.basis_count = 6;
    o.step = 0.003;
    o.max_levels = levels;
    o.connectivity_in_stream = true;
    EncodeResult r = MustEncode(mesh, o);
    ASSERT_GE(r.sections.size(), 5u);
    EXPECT_EQ(r.sections[1].kind, SectionKind::kConnectivity);
    EXPECT_EQ(r.stats.connectivity_bytes, r.sections[1].bytes.size());
    ASSERT_EQ(r.vertex_order.size(), mesh.vertex_count);
    // vertex_order is a permutation, and the triangles are the input's under it.
    std::vector<uint8_t> seen(mesh.vertex_count, 0);
    for (uint32_t v : r.vertex_order) {
      ASSERT_LT(v, mesh.vertex_count);
      EXPECT_EQ(seen[v]++, 0);
    }
    auto canonical = [](std::vector<uint32_t> t) {
      std::vector<std::array<uint32_t, 3>> tris;
      for (size_t i = 0; i + 2 < t.size(); i += 3) {
        std::array<uint32_t, 3> x = {t[i], t[i + 1], t[i + 2]};
        while (!(x[0] <= x[1] && x[0] <= x[2])) std::rotate(x.begin(), x.begin() + 1, x.end());
        tris.push_back(x);
      }
      std::sort(tris.begin(), tris.end());
      return tris;
    };
    std::vector<uint32_t> mapped;
    for (uint32_t i : mesh.triangles) mapped.push_back(r.vertex_order[i]);
    EXPECT_EQ(canonical(mapped), canonical(r.triangles)) << GetParam().name;
    // The decoder takes no triangles and gives r.triangles; positions in the stream order.
    DynamicMesh d;
    Status st = DecodeSections(r.sections, {}, mesh.vertex_count, &d);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(d.triangles, r.triangles);
    DynamicMesh back = d;
    for (uint32_t f = 0; f < mesh.frame_count; ++f)
      for (uint32_t v = 0; v < mesh.vertex_count; ++v)
        for (int a = 0; a < 3; ++a) back.frame(f)[3 * v + a] = d.frame(f)[3 * r.vertex_order[v] + a];
    back.triangles = mesh.triangles;
    EXPECT_NEAR(KGError(mesh, back), r.stats.kg_error, 1e-4 + 1e-3 * r.stats.kg_error) << GetParam().name;
    // StreamVertexOrder gives the same order without encoding.
    std::vector<uint32_t> order, tris;
    ASSERT_TRUE(StreamVertexOrder(mesh, &order, &tris).ok());
    EXPECT_EQ(order, r.vertex_order);
    EXPECT_EQ(tris, r.triangles);
    // Container version 2 holds no triangle list and decodes to the same result.
    auto bytes = PackContainer(mesh, r);
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(bytes[4], 2);
    DynamicMesh c;
    st = DecodeContainer(bytes, &c);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(c.positions, d.positions);
    EXPECT_EQ(c.triangles, d.triangles);
  }
}

TEST(Codec, ConnectivityStreamRefusesCarrierTrianglesAndMisplacedSections) {
  DynamicMesh mesh = MakeSampleSequence(SampleShape::kBlob, 10, 8);
  EncoderOptions o;
  o.target_kg = 0.5;
  o.connectivity_in_stream = true;
  EncodeResult r = MustEncode(mesh, o);
  const auto& h = r.sections[0].bytes;
  mpk_info info;
  ASSERT_EQ(mpk_read_header(h.data(), h.size(), &info), MPK_OK);
  EXPECT_EQ(info.has_connectivity, 1u);
  EXPECT_EQ(info.version_minor, 1u);
  mpk_decoder* d = nullptr;
  // Triangles from the carrier as well: refused (two sources of truth).
  EXPECT_EQ(mpk_decoder_create(h.data(), h.size(), mesh.triangles.data(), mesh.triangles.size(), &d), MPK_ERROR_ARGUMENT);
  EXPECT_EQ(d, nullptr);
  ASSERT_EQ(mpk_decoder_create(h.data(), h.size(), nullptr, 0, &d), MPK_OK);
  // BASIS where CONNECTIVITY is due: an order error, and the decoder stays usable.
  EXPECT_EQ(mpk_decoder_add_section(d, r.sections[2].bytes.data(), r.sections[2].bytes.size()), MPK_ERROR_ORDER);
  size_t count = 0;
  EXPECT_EQ(mpk_decoder_get_indices(d, nullptr, 0, &count), MPK_ERROR_ORDER);
  for (size_t i = 1; i < r.sections.size(); ++i)
    ASSERT_EQ(mpk_decoder_add_section(d, r.sections[i].bytes.data(), r.sections[i].bytes.size()), MPK_OK) << i;
  ASSERT_EQ(mpk_decoder_get_indices(d, nullptr, 0, &count), MPK_OK);
  EXPECT_EQ(count, mesh.triangle_count());
  mpk_decoder_destroy(d);
  // Every strict prefix of the CONNECTIVITY section is an error, never a crash.
  const auto& conn = r.sections[1].bytes;
  for (size_t n = 0; n < conn.size(); ++n) {
    ASSERT_EQ(mpk_decoder_create(h.data(), h.size(), nullptr, 0, &d), MPK_OK);
    EXPECT_NE(mpk_decoder_add_section(d, conn.data(), n), MPK_OK) << n;
    mpk_decoder_destroy(d);
  }
}
