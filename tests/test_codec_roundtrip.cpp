// Encoder and decoder together (lib/src/encoder, lib/src/decoder): round trips on generated
// sequences, error bounds, determinism, progressive decoding, and the shared data's target.
#include <gtest/gtest.h>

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
    EXPECT_LE(kg, target * 1.001) << GetParam().name;
    EXPECT_NEAR(kg, r.stats.kg_error, 1e-3 * target + 1e-4);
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
  EXPECT_LE(er.max_error, 0.002 * 1.001);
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

// The paper's Table 2 point for chickenCrossing, measured on the shared data (issue 2).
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
