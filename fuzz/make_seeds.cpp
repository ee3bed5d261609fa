// make_fuzz_seeds OUTDIR: writes the seed corpora of every fuzz target under OUTDIR/<target>/,
// made from the project's own generated samples (MakeSampleSequence + Encode + PackContainer;
// never from committed data files). Deterministic: the same build writes the same files.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "connectivity_seeds.h"
#include "seed_streams.h"

namespace fs = std::filesystem;
using morphpack::DynamicMesh;
using morphpack::EncoderOptions;
using morphpack::SampleShape;

namespace {

void WriteFile(const fs::path& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_fuzz_seeds: cannot write %s\n", path.string().c_str());
    std::exit(1);
  }
}

std::vector<uint8_t> ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

const char* ShapeName(int i) {
  static const char* kNames[] = {"blob", "sheet", "components", "nonmanifold"};
  return kNames[i];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds OUTDIR\n");
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* t : {"fuzz_container", "fuzz_sections", "fuzz_obj_off", "fuzz_roundtrip", "fuzz_connectivity"}) {
    fs::create_directories(out / t);
  }
  static const SampleShape kShapes[] = {SampleShape::kBlob, SampleShape::kSheet, SampleShape::kComponents,
                                        SampleShape::kNonManifold};

  // fuzz_sections: selector byte (section i, seed stream s, bit 6: the variant with a
  // CONNECTIVITY section) + the section's payload; fuzz_container: the same streams packed
  // (container version 1, or version 2 without a triangle list).
  // Bit 7 of the selector (and the _static suffix): static-table coding (spec A.16).
  for (int variant = 0; variant < 4; ++variant) {
    const int conn = variant & 1, st = variant >> 1;
    const std::string suffix = std::string(conn ? "_conn" : "") + (st ? "_static" : "");
    for (int s = 0; s < morphpack_fuzz::kSeedStreamCount; ++s) {
      morphpack_fuzz::SeedStream seed = morphpack_fuzz::MakeSeedStream(s, conn != 0, st != 0);
      const auto& secs = seed.encoded.sections;
      for (size_t i = 0; i < secs.size() && i < 8; ++i) {
        std::vector<uint8_t> b{uint8_t((st << 7) | (conn << 6) | (s << 3) | int(i))};
        b.insert(b.end(), secs[i].bytes.begin() + 2, secs[i].bytes.end() - 4);
        WriteFile(out / "fuzz_sections" / (std::string(ShapeName(s)) + suffix + "_section" + std::to_string(i)), b);
      }
      WriteFile(out / "fuzz_container" / (std::string(ShapeName(s)) + suffix + "_seed.mpk"),
                morphpack::PackContainer(seed.mesh, seed.encoded));
      if (conn) {
        // The real CONNECTIVITY payload as a fuzz_connectivity decode input (V, T, payload).
        const uint32_t V = seed.mesh.vertex_count, T = seed.mesh.triangle_count();
        if (V <= 4096 && T <= 8192) {
          std::vector<uint8_t> b{0, uint8_t(V), uint8_t(V >> 8), uint8_t(T), uint8_t(T >> 8)};
          b.insert(b.end(), secs[1].bytes.begin() + 2, secs[1].bytes.end() - 4);
          WriteFile(out / "fuzz_connectivity" / ("decode_stream_" + std::string(ShapeName(s))), b);
        }
      }
    }
  }
  for (const auto& cs : morphpack_fuzz::MakeConnectivitySeeds()) {
    WriteFile(out / "fuzz_connectivity" / cs.name, cs.bytes);
  }

  // fuzz_container: more containers, from other sizes and rate controls, with the triangle
  // list in the container (version 1) and in the stream (version 2).
  for (int i = 0; i < 8; ++i) {
    const int s = i % 4;
    const bool conn = i >= 4;
    const std::string name = std::string(ShapeName(s)) + (conn ? "_conn" : "");
    DynamicMesh m = morphpack::MakeSampleSequence(kShapes[s], 3, 4);
    EncoderOptions o;
    o.connectivity_in_stream = conn;
    o.rate_control = EncoderOptions::RateControl::kTargetKG;
    o.target_kg = 2.0;
    morphpack::EncodeResult r;
    if (morphpack::Encode(m, o, &r).ok()) {
      WriteFile(out / "fuzz_container" / (name + "_kg.mpk"), morphpack::PackContainer(m, r));
    }
    o.rate_control = EncoderOptions::RateControl::kFixed;
    o.basis_count = 1;
    o.max_levels = 0;
    if (morphpack::Encode(m, o, &r).ok()) {
      WriteFile(out / "fuzz_container" / (name + "_k1_nolevels.mpk"),
                morphpack::PackContainer(m, r));
    }
  }

  // fuzz_obj_off: frame 0 of each sample, written by the project's own writers.
  const fs::path tmp = fs::temp_directory_path() / "morphpack_make_seeds";
  fs::create_directories(tmp);
  for (int s = 0; s < 4; ++s) {
    DynamicMesh m = morphpack::MakeSampleSequence(kShapes[s], 3, 1);
    for (const char* ext : {".obj", ".off"}) {
      const fs::path p = tmp / (std::string(ShapeName(s)) + ext);
      morphpack::Status st = morphpack::WriteMeshFile(p.string(), m, 0);
      if (!st.ok()) {
        std::fprintf(stderr, "make_fuzz_seeds: %s\n", st.message.c_str());
        return 1;
      }
      WriteFile(out / "fuzz_obj_off" / (std::string(ShapeName(s)) + ext), ReadFile(p));
    }
  }
  fs::remove_all(tmp);
  // A few hand-written statements the writers never use.
  auto text = [](const std::string& s) { return std::vector<uint8_t>(s.begin(), s.end()); };
  WriteFile(out / "fuzz_obj_off" / "quad_slashes.obj",
            text("# quad\nv 0 0 0\nv 1 0 0 1\nv 1 1 0 0.5 0.5 0.5\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
                 "g quad\nf 1/1/1 2//1 3/1 -1\n"));
  WriteFile(out / "fuzz_obj_off" / "colour_counts.off",
            text("COFF 4 2 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n1 1 0 0 0 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n3 0 2 3 255 0 0\n"));

  // fuzz_roundtrip: grid and free-triangle meshes with each option byte pattern.
  const uint8_t kOptions[] = {0x00, 0x25, 0x4a, 0x6f, 0x13, 0x39};
  int n = 0;
  for (uint8_t opt : kOptions) {
    std::vector<uint8_t> grid{0x80, 3, 0x0f, opt};
    for (int i = 0; i < 200; ++i) grid.push_back(uint8_t((i * 37 + 11) ^ (i >> 3)));
    WriteFile(out / "fuzz_roundtrip" / ("grid_" + std::to_string(n)), grid);
    std::vector<uint8_t> tris{9, 2, 11, opt, 0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 1, 2, 6, 7, 8, 9};
    for (int i = 0; i < 120; ++i) tris.push_back(uint8_t(i * 53 + 7));
    WriteFile(out / "fuzz_roundtrip" / ("triangles_" + std::to_string(n)), tris);
    ++n;
  }
  std::printf("make_fuzz_seeds: wrote %s/{fuzz_container,fuzz_sections,fuzz_obj_off,fuzz_roundtrip,fuzz_connectivity}\n",
              out.string().c_str());
  return 0;
}
