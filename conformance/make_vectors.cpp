// make_vectors: writes the decoder conformance vectors of conformance/vectors/ (spec A.13).
//
// For each case: NAME.mpk, a standalone container (spec A.10) made from a generated sample;
// NAME.q.bin, the quantized coefficients after the full decode (int32 little-endian, V x K,
// vertex-major); NAME.pos.bin, the positions of the first and last frame after the full
// decode (float32 little-endian, V x 3 each); NAME.json, the FNV-1a 64 hash of the quantized
// coefficients after every prefix of levels, and the tolerance positions must meet.
//
//   make_vectors OUT_DIR
//
// The vectors pin bitstream versions 1.0, 1.1 and 1.2: regenerate them only with a version
// change (an existing vector must come out byte for byte the same).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "conformance/vectors.hpp"
#include "morphpack/encoder.hpp"
#include "morphpack/io.hpp"
#include "morphpack/metrics.hpp"
#include "morphpack/morphpack.h"

using namespace morphpack;

namespace {

struct Case {
  const char* name;
  SampleShape shape;
  uint32_t resolution, frames, basis;
  double step;
  int levels;
  const char* what;
  bool connectivity = false;  // bitstream 1.1: the triangles in a CONNECTIVITY section (A.15)
  bool static_tables = false; // bitstream 1.2: static-table coding (A.16)
};

const Case kCases[] = {
    {"blob-3-levels", SampleShape::kBlob, 12, 16, 6, 0.002, 3, "closed surface, three decimation levels"},
    {"sheet-2-levels", SampleShape::kSheet, 12, 12, 5, 0.003, 2, "open sheet with a boundary, two levels"},
    {"components-0-levels", SampleShape::kComponents, 10, 10, 6, 0.002, 0,
     "three components, parallelogram prediction only"},
    {"nonmanifold-4-levels", SampleShape::kNonManifold, 10, 12, 4, 0.004, 4,
     "shared vertex and a three-triangle edge, four levels"},
    {"blob-3-levels-connectivity", SampleShape::kBlob, 12, 16, 6, 0.002, 3,
     "version 1.1: closed surface, three levels, triangles in the CONNECTIVITY section", true},
    {"nonmanifold-4-levels-connectivity", SampleShape::kNonManifold, 10, 12, 4, 0.004, 4,
     "version 1.1: shared vertex and a three-triangle edge, four levels, CONNECTIVITY section", true},
    {"blob-3-levels-static", SampleShape::kBlob, 12, 16, 6, 0.002, 3,
     "version 1.2: closed surface, three levels, CONNECTIVITY section, static-table coding", true, true},
    {"components-0-levels-static", SampleShape::kComponents, 10, 10, 6, 0.002, 0,
     "version 1.2: three components, no levels, static-table coding, triangles in the container", false, true},
};

bool WriteFile(const std::string& path, const void* data, size_t size) {
  std::ofstream f(path, std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(size));
  return bool(f);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_vectors OUT_DIR\n");
    return 2;
  }
  const std::string out = argv[1];
  std::filesystem::create_directories(out);
  for (const Case& c : kCases) {
    DynamicMesh mesh = MakeSampleSequence(c.shape, c.resolution, c.frames);
    EncoderOptions o;
    o.rate_control = EncoderOptions::RateControl::kFixed;
    o.basis_count = c.basis;
    o.step = c.step;
    o.max_levels = c.levels;
    o.connectivity_in_stream = c.connectivity;
    o.static_tables = c.static_tables;
    // The committed vectors were made with the dead-zone quantizer; keep them reproducible.
    o.rdo_lambda = 0.0;
    EncodeResult r;
    Status st = Encode(mesh, o, &r);
    if (!st.ok()) {
      std::fprintf(stderr, "make_vectors: %s: %s\n", c.name, st.message.c_str());
      return 1;
    }
    std::vector<uint8_t> container = PackContainer(mesh, r);
    VectorExpectation e;
    st = ComputeExpectation(container, &e);
    if (!st.ok()) {
      std::fprintf(stderr, "make_vectors: %s: %s\n", c.name, st.message.c_str());
      return 1;
    }
    const std::string base = out + "/" + c.name;
    bool ok = WriteFile(base + ".mpk", container.data(), container.size()) &&
              WriteFile(base + ".q.bin", e.quantized.data(), e.quantized.size() * 4) &&
              WriteFile(base + ".pos.bin", e.positions.data(), e.positions.size() * 4);
    std::ofstream j(base + ".json");
    j << "{\n  \"description\": \"" << c.what << "\",\n  \"stream\": \"" << c.name << ".mpk\",\n"
      << "  \"vertexCount\": " << e.vertex_count << ",\n  \"frameCount\": " << e.frame_count
      << ",\n  \"basisCount\": " << e.basis_count << ",\n  \"levelCount\": " << e.level_count << ",\n"
      << "  \"quantizedHashFnv1a64\": [";
    for (size_t i = 0; i < e.prefix_hashes.size(); ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "\"%016llx\"", static_cast<unsigned long long>(e.prefix_hashes[i]));
      j << (i ? ", " : "") << buf;
    }
    j << "],\n  \"quantized\": \"" << c.name << ".q.bin\",\n  \"positions\": \"" << c.name << ".pos.bin\",\n"
      << "  \"positionFrames\": [0, " << e.frame_count - 1 << "],\n"
      << "  \"positionTolerance\": " << e.position_tolerance;
    if (c.connectivity) {
      // The decoded CONNECTIVITY triangle list, so that a decoder can check that part alone.
      char buf[32];
      std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(Fnv1a64(e.triangles)));
      j << ",\n  \"triangleCount\": " << e.triangles.size() / 3 << ",\n  \"trianglesHashFnv1a64\": \"" << buf << "\"";
    }
    j << "\n}\n";
    if (!ok || !j) {
      std::fprintf(stderr, "make_vectors: cannot write %s.*\n", base.c_str());
      return 1;
    }
    std::printf("%s: %zu bytes, V=%u K=%u levels=%u\n", c.name, container.size(), e.vertex_count, e.basis_count,
                e.level_count);
  }
  return 0;
}
